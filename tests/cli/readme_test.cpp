// Every command the README shows is run here, in the README's order, as a user would type it from the
// project root: so the README cannot go stale.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "support/test_files.h"

namespace finforge {
namespace {

using testing_support::capture_stdout;
using testing_support::CommandResult;
using testing_support::read_text;
using testing_support::scratch_dir;

// The documents whose indented commands are run, in this order (the README first, then the manual):
// scripts/output_digest.sh reads the same list.
const std::vector<std::string> kDocs = {"README.md", "docs/commands.md", "docs/cluster.md", "docs/results.md",
                                        "docs/voxel-fins.md"};

std::vector<std::string> commands_in(const std::string& doc, const std::string& prefix) {
  std::istringstream in(read_text(std::filesystem::path(FINFORGE_SOURCE_DIR) / doc));
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("    " + prefix, 0) == 0) out.push_back(line.substr(4));
  return out;
}

std::vector<std::string> readme_commands(const std::string& prefix) {
  std::vector<std::string> out;
  for (const auto& doc : kDocs)
    for (auto& c : commands_in(doc, prefix)) out.push_back(std::move(c));
  return out;
}

// A doc outside the list may not show a command: it would go untested.
TEST(Readme, NoDocShowsACommandThatIsNotRun) {
  for (const auto& entry : std::filesystem::directory_iterator(FINFORGE_SOURCE_DIR "/docs")) {
    const std::string doc = "docs/" + entry.path().filename().string();
    if (entry.path().extension() != ".md" || std::find(kDocs.begin(), kDocs.end(), doc) != kDocs.end())
      continue;
    EXPECT_TRUE(commands_in(doc, "./build/finforge ").empty()) << doc;
  }
}

// The README is a front door, not the manual.
TEST(Readme, StaysAFrontDoor) {
  const std::string text = read_text(FINFORGE_SOURCE_DIR "/README.md");
  EXPECT_LE(std::count(text.begin(), text.end(), '\n'), 200);
  for (const auto& doc : kDocs)
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(FINFORGE_SOURCE_DIR) / doc));
}

TEST(Readme, SetUpCommandsAreTheMainJobAndWhatCiRuns) {
  const auto setup = commands_in("README.md", "bash scripts/setup.sh");
  ASSERT_EQ(setup.size(), 2u);
  EXPECT_NE(setup[0].find("./build/finforge run"), std::string::npos);
  EXPECT_NE(read_text(FINFORGE_SOURCE_DIR "/.ci/run").find(setup[1]), std::string::npos);
}

// Every SVG and HTML page under `root` parses as XML / closes what it opens (tests/support/wellformed.py),
// and there are at least `min_pages` of them.
void expect_well_formed_pages(const std::filesystem::path& root, int min_pages) {
  const CommandResult r =
      capture_stdout("/usr/bin/python3 " FINFORGE_SOURCE_DIR "/tests/support/wellformed.py " + root.string() +
                     " " + std::to_string(min_pages));
  EXPECT_EQ(r.status, 0) << r.out;
}

// Every chart under `root` keeps its legend off the data and labels its axes with units
// (tests/support/figure_check.py), and there are at least `min_charts` of them.
void expect_readable_charts(const std::filesystem::path& root, int min_charts) {
  const CommandResult r =
      capture_stdout("/usr/bin/python3 " FINFORGE_SOURCE_DIR "/tests/support/figure_check.py " +
                     root.string() + " " + std::to_string(min_charts));
  EXPECT_EQ(r.status, 0) << r.out;
}

TEST(Readme, TheFigureCheckFindsALegendOnTheDataAndAnAxisWithoutAUnit) {
  const auto root = scratch_dir("figure_check");
  std::ofstream(root / "chart.svg")
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"640\" height=\"400\">"
         "<rect x=\"70\" y=\"40\" width=\"550\" height=\"305\" fill=\"none\" stroke=\"#333\"/>"
         "<polyline fill=\"none\" stroke=\"#d62728\" points=\"70,345 620,40 \"/>"
         "<rect x=\"500\" y=\"44\" width=\"100\" height=\"40\" fill=\"white\" fill-opacity=\"0.85\" "
         "class=\"legend\"/>"
         "<text x=\"345\" y=\"388\" text-anchor=\"middle\">youngs_modulus_gpa</text>"
         "<text transform=\"translate(16,192) rotate(-90)\" text-anchor=\"middle\">speed, cm/s</text></svg>";
  const CommandResult r = capture_stdout(
      "/usr/bin/python3 " FINFORGE_SOURCE_DIR "/tests/support/figure_check.py " + root.string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("the legend touches 1 plotted mark"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the x axis label 'youngs_modulus_gpa' has no unit"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("the y axis"), std::string::npos) << r.out;
}

TEST(Readme, TheWellFormedCheckFindsABrokenPage) {
  const auto root = scratch_dir("wellformed");
  std::ofstream(root / "figure.svg") << "<svg><text>a \x01 b</text></svg>";
  std::ofstream(root / "report.html") << "<html><body><p>a <b>b</p></body></html>";
  const CommandResult r =
      capture_stdout("/usr/bin/python3 " FINFORGE_SOURCE_DIR "/tests/support/wellformed.py " + root.string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("figure.svg: not well-formed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("</p> closes <b>"), std::string::npos) << r.out;
}

// Runs each command in a scratch folder laid out as the repository root (build/finforge, examples/,
// and `module_dir` as build/python when given); each must exit 0, every page they write must be
// well-formed, and every chart readable.
void run_in_scratch(const std::string& name, const std::vector<std::string>& commands, int min_pages,
                    int min_charts, const std::filesystem::path& module_dir = {}) {
  const auto root = scratch_dir(name);
  std::filesystem::create_directories(root / "build");
  std::filesystem::create_directories(root / "out");
  std::filesystem::create_symlink(FINFORGE_BINARY, root / "build" / "finforge");
  if (!module_dir.empty()) std::filesystem::create_directory_symlink(module_dir, root / "build" / "python");
  std::filesystem::create_directory_symlink(FINFORGE_SOURCE_DIR "/examples", root / "examples");
  std::filesystem::create_directory_symlink(FINFORGE_SOURCE_DIR "/materials",
                                            root / "materials");  // printers
  for (const auto& command : commands) {
    const std::string shell = "cd " + root.string() + " && " + command + " > /dev/null 2> out/last_error.txt";
    const int raw = std::system(shell.c_str());
    EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << command << "\n"
                                                         << read_text(root / "out" / "last_error.txt");
  }
  expect_well_formed_pages(root, min_pages);
  if (min_charts > 0) expect_readable_charts(root, min_charts);
}

TEST(Readme, EveryCommandShownRunsAndSucceeds) {
  const auto commands = readme_commands("./build/finforge ");
  ASSERT_GE(commands.size(), 15u);
  run_in_scratch("readme", commands, 50, 45);  // 53 pages and 49 charts today
}

// The "From Python" section's commands, against the module built beside the binary (absent from the
// sanitizer builds, which skip this).
TEST(Readme, EveryPythonCommandShownRunsAndSucceeds) {
  const std::filesystem::path module_dir = std::filesystem::path(FINFORGE_BINARY).parent_path() / "python";
  if (!std::filesystem::exists(module_dir / "finforge")) GTEST_SKIP() << "no Python module in this build";
  const auto commands = readme_commands("PYTHONPATH=$PWD/build/python /usr/bin/python3 ");
  ASSERT_GE(commands.size(), 3u);
  run_in_scratch("readme_python", commands, 1, 0, module_dir);
}

}  // namespace
}  // namespace finforge
