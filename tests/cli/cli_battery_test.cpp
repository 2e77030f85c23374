// The outside battery's ten classes, each as a user (or an attacker) would meet it: refused with one line,
// exit 2, and nothing of the user's touched.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_support.h"

namespace finforge {
namespace {

namespace fs = std::filesystem;
using testing_support::read_text;
using testing_support::run_finforge;
using testing_support::scratch_dir;

const std::string kExamples = FINFORGE_SOURCE_DIR "/examples";

std::string bound_fin(const fs::path& dir, const std::string& name) {
  auto d = nlohmann::json::parse(read_text(kExamples + "/printed_fin.json"));
  d["fin"].erase("youngs_modulus_gpa");
  d["fin"]["material"] = "FLX9895-DM";
  const auto path = (dir / name).string();
  std::ofstream(path) << d.dump(2);
  return path;
}

// 1. A user's folder is never written into, and never emptied.
TEST(Battery, RunAndEvolveLeaveAUsersFolderAlone) {
  const auto dir = scratch_dir("battery_folder");
  fs::create_directories(dir / "mine" / "trials");
  std::ofstream(dir / "mine" / "report.html") << "my report";
  std::ofstream(dir / "mine" / "trials" / "plan.csv") << "my sheet";
  std::ofstream(dir / "mine" / "history.csv") << "my history";
  const auto run = run_finforge("run --quiet --out " + (dir / "mine").string());
  EXPECT_ONE_LINE_ERROR(run, "holds files finforge did not write");
  const auto evolve =
      run_finforge("evolve " + kExamples + "/quick.json --quiet --out " + (dir / "mine").string());
  EXPECT_ONE_LINE_ERROR(evolve, "holds files finforge did not write");
  // trials lab takes its folder before the labs run (minutes), not after them: one line, no progress.
  const auto lab = run_finforge("trials lab --labs 1 --rounds 0 --out " + (dir / "mine").string());
  EXPECT_ONE_LINE_ERROR(lab, "holds files finforge did not write");
  EXPECT_EQ(read_text(dir / "mine" / "report.html"), "my report");
  EXPECT_EQ(read_text(dir / "mine" / "trials" / "plan.csv"), "my sheet");
  EXPECT_EQ(read_text(dir / "mine" / "history.csv"), "my history");
  EXPECT_FALSE(fs::exists(dir / "mine" / ".finforge.lock"));
}

// 1. A re-run asks for --overwrite; with it, the run starts again.
TEST(Battery, ARerunAsksForOverwrite) {
  const auto dir = scratch_dir("battery_rerun");
  const std::string evolve =
      "evolve " + kExamples + "/quick.json --quiet --generations 1 --out " + (dir / "e").string();
  ASSERT_EQ(run_finforge(evolve).status, 0);
  EXPECT_ONE_LINE_ERROR(run_finforge(evolve), "--overwrite");
  const auto again = run_finforge(evolve + " --overwrite");
  EXPECT_EQ(again.status, 0) << again.err;
}

// 2. A full disk: the export fails with one line, the earlier STL stays, no temporary is left.
TEST(Battery, AFullDiskKeepsTheEarlierStl) {
  const auto dir = scratch_dir("battery_disk");
  const auto design = bound_fin(dir, "fin.json");
  fs::create_directory(dir / "disk");
  if (::mount("tmpfs", (dir / "disk").c_str(), "tmpfs", 0, "size=40k") != 0) GTEST_SKIP() << "no tmpfs here";
  const auto stl = (dir / "disk" / "fin.stl").string();
  const auto first = run_finforge("export " + design + " --format stl --no-tab --out " + stl);
  const std::string before = read_text(stl);
  const auto material_stl = dir / "disk" / "fin_FLX9895-DM.stl";  // the blade's own file, beside it
  const std::string material_before = read_text(material_stl);
  // With its drilled tab the fin is over a thousand triangles: more than the 40 kB disk holds.
  const auto full = run_finforge("export " + design + " --format stl --holes 2x2mm@10mm --out " + stl);
  const std::string after = read_text(stl), material_after = read_text(material_stl);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir / "disk")) left.push_back(e.path().filename().string());
  ::umount((dir / "disk").c_str());
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_EQ(full.status, 1) << full.err;
  EXPECT_NE(full.err.find("No space left on device"), std::string::npos) << full.err;
  EXPECT_EQ(full.out.find("wrote"), std::string::npos) << full.out;
  EXPECT_EQ(after, before);
  EXPECT_EQ(material_after, material_before);
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"fin.stl", "fin_FLX9895-DM.stl"}));  // no temporary
}

// 3. A 30 000-character hole pattern is refused, not recursed into (std::regex overflowed the stack).
TEST(Battery, AHugeHolePatternIsOneShortLine) {
  const auto dir = scratch_dir("battery_holes");
  const auto r = run_finforge("export " + bound_fin(dir, "fin.json") + " --format 3mf --holes " +
                              std::string(30000, '2') + "x2mm@10mm --out " + (dir / "f.3mf").string());
  EXPECT_ONE_LINE_ERROR(r, "--holes");
  EXPECT_LT(r.err.size(), 400u);
}

// 10. A huge value anywhere in a file (an array where a number goes, a long code, a long key) is quoted
// in a short message, never echoed whole (a 200 000-element array made a 1.3 MB message).
TEST(Battery, AHugeValueInAFileMakesAShortMessage) {
  const auto dir = scratch_dir("battery_huge");
  nlohmann::json segments = nlohmann::json::array();
  for (int i = 0; i < 200000; ++i) segments.push_back(i);
  const std::vector<std::pair<std::string, nlohmann::json>> cases = {
      {"fin.segments", {{"fin", {{"segments", segments}}}}},
      {"fin.material", {{"fin", {{"material", std::string(300000, 'x')}}}}},
      {"unknown key", {{"fin", {{std::string(200000, 'k'), 1}}}}}};
  for (const auto& [names, doc] : cases) {
    const auto path = (dir / "huge.json").string();
    std::ofstream(path) << doc.dump();
    const auto r = run_finforge("simulate " + path);
    EXPECT_ONE_LINE_ERROR(r, names);
    EXPECT_LT(r.err.size(), 2100u) << names;
  }
}

// 5. A checkpoint no run could have written is refused.
TEST(Battery, ATamperedCheckpointIsRefused) {
  const auto dir = scratch_dir("battery_checkpoint");
  const auto out = (dir / "e").string();
  ASSERT_EQ(run_finforge("evolve " + kExamples + "/quick.json --quiet --generations 3 --out " + out).status,
            0);
  const auto original = nlohmann::json::parse(read_text(dir / "e" / "checkpoint.json"));
  const auto tamper = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json cp = original;
    edit(cp);
    std::ofstream(dir / "e" / "checkpoint.json") << cp.dump();
    return run_finforge("evolve " + kExamples + "/quick.json --quiet --generations 3 --resume --out " + out);
  };
  EXPECT_ONE_LINE_ERROR(tamper([](nlohmann::json& cp) { cp["generation"] = 99; }), "generation 99");
  EXPECT_ONE_LINE_ERROR(tamper([](nlohmann::json& cp) { cp["evaluations"] = 123456789; }),
                        "123456789 evaluations");
  EXPECT_ONE_LINE_ERROR(tamper([](nlohmann::json& cp) {
                          for (auto& run : cp["runs"])
                            for (auto& m : run["population"]["members"]) m["fitness"] = 1e300;
                        }),
                        "a fitness of");
}

// 6. A name from the user is a name, never a path; an output is never its own input.
TEST(Battery, NamesAreNotPathsAndOutputsAreNotInputs) {
  const auto dir = scratch_dir("battery_names");
  const auto design = bound_fin(dir, "fin.json");
  const std::string original = read_text(design);
  EXPECT_ONE_LINE_ERROR(run_finforge("export " + design + " --format stl --out " + design),
                        "is also an input");
  EXPECT_ONE_LINE_ERROR(run_finforge("simulate " + design + " --trajectory " + design), "is also an input");
  EXPECT_EQ(read_text(design), original);
  const auto control = bound_fin(dir, "tab\x01name.json");
  EXPECT_ONE_LINE_ERROR(run_finforge("trials plan '" + control + "' --out " + (dir / "t").string()),
                        "not a plain name");
}

// 7 and 9. A sheet cell that a spreadsheet would run is neutralised; a decimal comma is refused.
TEST(Battery, SheetsNeutraliseFormulasAndRefuseDecimalCommas) {
  const auto dir = scratch_dir("battery_sheet");
  const auto a = bound_fin(dir, "=HYPERLINK.json"), b = bound_fin(dir, "b.json");
  const auto plan =
      run_finforge("trials plan '" + a + "' " + b + " --open --replicates 2 --out " + (dir / "t").string());
  ASSERT_EQ(plan.status, 0) << plan.err;
  std::string csv = read_text(dir / "t" / "plan.csv");
  EXPECT_NE(csv.find(",'=HYPERLINK,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find(",=HYPERLINK"), std::string::npos);
  // Filled in: every row's time and distance (the last three cells: time, distance, notes).
  std::istringstream in(csv);
  std::string header, line, filled, comma;
  std::getline(in, header);
  filled = comma = header + "\n";
  for (int k = 0; std::getline(in, line); ++k) {
    const std::string row = line.substr(0, line.size() - 3);
    filled += row + ",30.5,1,\n";
    comma += row + (k == 0 ? ",101,99,1,\n" : ",30.5,1,\n");
  }
  std::ofstream(dir / "filled.csv") << filled;
  std::ofstream(dir / "comma.csv") << comma;
  const auto ok = run_finforge("trials analyze " + (dir / "t" / "plan.json").string() + " " +
                               (dir / "filled.csv").string() + " --out " + (dir / "a").string());
  EXPECT_EQ(ok.status, 0) << ok.err;
  const auto bad = run_finforge("trials analyze " + (dir / "t" / "plan.json").string() + " " +
                                (dir / "comma.csv").string() + " --out " + (dir / "c").string());
  EXPECT_ONE_LINE_ERROR(bad, "decimal comma");
  EXPECT_FALSE(fs::exists(dir / "c" / "analysis.json"));
}

// 7. One measured trial has no spread: no calibration is written from it.
TEST(Battery, OneMeasuredTrialWritesNoCalibration) {
  const auto dir = scratch_dir("battery_one_trial");
  ASSERT_EQ(run_finforge("trials plan " + bound_fin(dir, "a.json") + " " + bound_fin(dir, "b.json") +
                         " --replicates 2 --out " + (dir / "t").string())
                .status,
            0);
  std::istringstream in(read_text(dir / "t" / "plan.csv"));
  std::string header, line, sheet;
  std::getline(in, header);
  sheet = header + "\n";
  for (int k = 0; std::getline(in, line); ++k)
    sheet += (k == 0 ? line.substr(0, line.size() - 3) + ",30,1,\n" : line + "\n");
  std::ofstream(dir / "one.csv") << sheet;
  const auto r = run_finforge("trials analyze " + (dir / "t" / "plan.json").string() + " " +
                              (dir / "one.csv").string() + " --out " + (dir / "a").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "a" / "calibrated.json"));
}

// 8 and 10. Unbounded work and silent flags: each refused at once, naming the flag.
TEST(Battery, UnboundedWorkAndEmptyFlagsAreRefusedNamingTheFlag) {
  const auto dir = scratch_dir("battery_bounds");
  ASSERT_EQ(::mkfifo((dir / "fifo.json").c_str(), 0600), 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"sweep --sweep-modulus 1GPa:2GPa:1e-300Pa", "--sweep-modulus"},
      {"sweep --sweep-modulus 1e300GPa:1e301GPa:1GPa", "--sweep-modulus"},
      {"bench --seconds inf", "--seconds"},
      {"evolve " + kExamples + "/quick.json --threads 100000 --out " + (dir / "e").string(), "threads"},
      {"simulate " + (dir / "fifo.json").string(), "not a regular file"},
      {"simulate --modulus 2000GPa", "--modulus: 2000"},
      {"simulate --thickness ''", "--thickness"},
      {"simulate --duration 3600s --dt 0.01ms", "--duration, --dt"},
  };
  for (const auto& [args, names] : cases) {
    const auto start = std::chrono::steady_clock::now();
    const auto r = run_finforge(args);
    EXPECT_ONE_LINE_ERROR(r, names);
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20)) << args;
  }
}

// 10. A corrupt state file of a run is one clean line, not a raw exception.
TEST(Battery, ACorruptPipelineStateIsOneLine) {
  const auto dir = scratch_dir("battery_state");
  fs::create_directory(dir / "r");
  std::ofstream(dir / "r" / ".finforge.lock");
  std::ofstream(dir / "r" / "pipeline_state.json") << R"({"completed": 5})";
  EXPECT_ONE_LINE_ERROR(run_finforge("run --quiet --resume --out " + (dir / "r").string()),
                        "not a finforge pipeline state");
  std::ofstream(dir / "d.json") << R"({"fin": {"segments": 3, "segments": 40}})";
  EXPECT_ONE_LINE_ERROR(run_finforge("simulate " + (dir / "d.json").string()), "appears twice");
}

}  // namespace
}  // namespace finforge
