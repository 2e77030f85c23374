// The whole pipeline as a user runs it, and its report in a real headless browser (Debian's chromium,
// installed by scripts/setup.sh; without it the browser check fails loudly, or skips with
// FINFORGE_SKIP_BROWSER=1).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_support.h"

namespace finforge {
namespace {

using testing_support::read_text;
using testing_support::run_finforge;
using testing_support::run_shell;
using testing_support::scratch_dir;

// The flags a root, offline, GPU-less machine needs (the environment's notes); WebGL on SwiftShader, the
// CPU renderer Chromium ships, asked for by name (its silent fallback logs a deprecation to the console).
std::string chromium(const std::filesystem::path& profile) {
  return "timeout 120 chromium --headless --no-sandbox --use-gl=angle --use-angle=swiftshader "
         "--enable-unsafe-swiftshader --disable-quic --no-first-run "
         "--disable-background-networking --disable-component-update --disable-sync --user-data-dir=" +
         profile.string() + " ";
}

void expect_report_loads_in_a_browser(const std::filesystem::path& dir) {
  if (run_shell("command -v chromium").status != 0) {
    if (std::getenv("FINFORGE_SKIP_BROWSER") != nullptr) GTEST_SKIP() << "CHROMIUM NOT INSTALLED";
    FAIL() << "chromium is not installed: run scripts/setup.sh (or FINFORGE_SKIP_BROWSER=1 to skip)";
  }
  const std::string url = "file://" + std::filesystem::absolute(dir / "report.html").string();
  const auto dom = run_shell(chromium(dir.parent_path() / "chromium_dom") +
                             "--enable-logging=stderr --v=0 --virtual-time-budget=5000 --dump-dom " + url);
  ASSERT_EQ(dom.status, 0) << dom.out;
  const auto at = dom.out.find("data-images-decoded=\"");
  ASSERT_NE(at, std::string::npos) << "the page's load handler did not run";
  const std::string counts = dom.out.substr(at + 21, dom.out.find('"', at + 21) - at - 21);
  const auto slash = counts.find('/');
  EXPECT_EQ(counts.substr(0, slash), counts.substr(slash + 1)) << "images decoded: " << counts;
  EXPECT_GE(std::stoi(counts.substr(slash + 1)), 4) << counts;
  // The 3D view's script ran: WebGL (SwiftShader here) with the part's bodies, or the static picture.
  const auto viewer = dom.out.find("data-viewer=\"");
  ASSERT_NE(viewer, std::string::npos) << "the 3D view's script did not run";
  const std::string mode = dom.out.substr(viewer + 13, dom.out.find('"', viewer + 13) - viewer - 13);
  EXPECT_TRUE(mode == "webgl" || mode.rfind("static: ", 0) == 0) << mode;
  if (mode == "webgl") {
    EXPECT_NE(dom.out.find("data-viewer-bodies=\"2\""), std::string::npos);  // blade, tab
  }
  // Without WebGL the static picture stays, and the page still says so.
  const auto plain = run_shell(chromium(dir.parent_path() / "chromium_nogl") +
                               "--disable-webgl --virtual-time-budget=5000 --dump-dom " + url);
  EXPECT_NE(plain.out.find("data-viewer=\"static: no WebGL\""), std::string::npos);
  // Console messages come out as ":CONSOLE" log lines; the page logs nothing, so any one is a failure.
  for (const char* bad : {"Uncaught", ":CONSOLE", "Failed to load resource"})
    EXPECT_EQ(dom.out.find(bad), std::string::npos) << bad << "\n" << dom.out;
  const auto png = dir.parent_path() / "report.png";
  const auto shot = run_shell(chromium(dir.parent_path() / "chromium_shot") +
                              "--window-size=1100,4000 --screenshot=" + png.string() + " " + url);
  ASSERT_EQ(shot.status, 0) << shot.out;
  ASSERT_TRUE(std::filesystem::exists(png)) << shot.out;
  EXPECT_GT(std::filesystem::file_size(png), 50000u);
}

TEST(CliRun, DefaultRunEndsWithConsistentOutputsAndAReportThatLoadsInABrowser) {
  const auto root = scratch_dir("run_default");
  const auto dir = root / "run";
  const auto r = run_finforge("run --out " + dir.string() + " --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f :
       {"evolve/best_design.json", "evolve/convergence.svg", "match/matches.json",
        "match/printable_design.json", "export/fin.stl", "export/fin.3mf", "export/trial_set.3mf",
        "trials/plan.json", "trials/plan.csv", "trials/sheet.html", "report.html"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  int plate_stls = 0;  // the trial plate as one STL per fin and material: a blade and a tab each
  for (const auto& e : std::filesystem::directory_iterator(dir / "export"))
    plate_stls += e.path().filename().string().rfind("trial_set_", 0) == 0 && e.path().extension() == ".stl";
  EXPECT_EQ(plate_stls, 4);
  const auto printable = nlohmann::json::parse(read_text(dir / "match" / "printable_design.json"));
  const auto matches = nlohmann::json::parse(read_text(dir / "match" / "matches.json"));
  const std::string material = printable["fin"]["material"];
  EXPECT_EQ(material, matches["chosen"]);
  // The plan names the printable design's material and the reference fin's.
  const auto plan = nlohmann::json::parse(read_text(dir / "trials" / "plan.json"));
  ASSERT_EQ(plan["fins"].size(), 2u);
  EXPECT_EQ(plan["fins"][0]["material"], material);
  EXPECT_EQ(plan["trials"].size(), 10u);
  // The exported STL has the printable design's size: the blade plus the 10 mm tab.
  const auto info = run_shell("prusa-slicer --info " + (dir / "export" / "fin.stl").string());
  const double length_mm = printable["fin"]["length_cm"].get<double>() * 10 + 10;
  const double height_mm = printable["fin"]["height_cm"].get<double>() * 10;
  auto value = [&](const std::string& key) {
    const auto at = info.out.find(key + " = ");
    return at == std::string::npos ? -1.0 : std::stod(info.out.substr(at + key.size() + 3));
  };
  EXPECT_NEAR(value("size_x"), length_mm, 1e-3) << info.out;
  EXPECT_NEAR(value("size_y"), height_mm, 1e-3) << info.out;
  const std::string report = read_text(dir / "report.html");
  EXPECT_NE(report.find(material), std::string::npos);
  // What printing costs (evolved against printable speed) and what the clamp must survive.
  EXPECT_NE(report.find("What printing costs: the evolved fin is predicted to swim"), std::string::npos);
  // ... and what the design's own thickness gives: the paper's 0.3 mm does not print on a Connex.
  const auto& own = matches.at("at_design_thickness");
  EXPECT_EQ(own.at("thickness_mm"),
            nlohmann::json::parse(read_text(dir / "evolve" / "best_design.json"))["fin"]["thickness_mm"]);
  EXPECT_EQ(own.value("why_not", ""), "thinner than the printer's minimum feature, 0.6 mm") << own.dump();
  EXPECT_FALSE(own.at("prints").get<bool>());
  EXPECT_NE(report.find("Kept at the design's own thickness, 0.3 mm, the fin does not print: it is thinner"),
            std::string::npos);
  EXPECT_NE(report.find("Predicted peak bending strain at the clamp"), std::string::npos);
  EXPECT_NE(report.find("% elongation (the data sheet)"), std::string::npos);
  // The loaded FLX930 + RGD835 (examples/pipeline_default.json) jet the blade, the tab and the reference.
  const auto reference = nlohmann::json::parse(read_text(dir / "export" / "reference_design.json"));
  for (const std::string& code : {material, reference["fin"]["material"].get<std::string>()})
    EXPECT_TRUE(code.rfind("FLX98", 0) == 0 || code.rfind("RGD84", 0) == 0 || code.rfind("RGD85", 0) == 0 ||
                code == "RGD835" || code == "FLX930")
        << code;
  EXPECT_EQ(report.find("RGD525"), std::string::npos);
  EXPECT_EQ(report.find("http://"), report.find("http://www.w3.org"));  // nothing fetched but SVG namespaces
  expect_report_loads_in_a_browser(dir);
  // The README's headline picture shows this run: scripts/headline_picture.sh recorded what it shows.
  const auto shown = nlohmann::json::parse(read_text(FINFORGE_SOURCE_DIR "/docs/report.json"));
  const auto results = nlohmann::json::parse(read_text(dir / "evolve" / "results.json"));
  const std::string stale = " (docs/report.png is stale: run scripts/headline_picture.sh)";
  EXPECT_EQ(shown["chosen_material"], material) << stale;
  EXPECT_NEAR(shown["printed_thickness_mm"].get<double>(), printable["fin"]["thickness_mm"].get<double>(),
              1e-3)
      << stale;
  EXPECT_NEAR(shown["evolved_best_cm_s"].get<double>(), results["best"]["fitness_cm_s"].get<double>(), 1e-3)
      << stale;
}

TEST(CliRun, AFailedMiddleStageKeepsEarlierOutputsAndResumeFinishes) {
  const auto dir = scratch_dir("run_resume");
  auto pipeline = nlohmann::json{{"experiment_file", FINFORGE_SOURCE_DIR "/examples/quick.json"},
                                 {"export", {{"tab_thickness_mm", 250}}},
                                 {"trials", {{"replicates", 2}}}};
  const auto file = (dir / "pipeline.json").string();
  std::ofstream(file) << pipeline.dump();
  const auto out = (dir / "run").string();
  // A bad setting of a later stage is refused before the evolution runs.
  const auto refused = run_finforge("run " + file + " --out " + out + " --quiet");
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_NE(refused.err.find("export.tab_thickness_mm: 250"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "evolve"));
  // A fault in the middle: the export folder's name is taken by a file.
  pipeline["export"]["tab_thickness_mm"] = 3;
  std::ofstream(file) << pipeline.dump();
  std::filesystem::create_directories(dir / "run");
  std::ofstream(dir / "run" / ".finforge.lock");  // finforge's folder, as an earlier run leaves it
  std::ofstream(dir / "run" / "export") << "in the way";
  const auto failed = run_finforge("run " + file + " --out " + out + " --quiet");
  EXPECT_EQ(failed.status, 1) << failed.err;
  EXPECT_NE(failed.err.find("stage export:"), std::string::npos) << failed.err;
  EXPECT_EQ(read_text(dir / "run" / "export"), "in the way");  // a file finforge did not write is kept
  std::filesystem::remove(dir / "run" / "export");             // the user moves it away
  // A file named like a script in the folder never becomes a link of the report.
  std::ofstream(dir / "run" / "javascript:alert(1)") << "x";
  const std::string best = read_text(dir / "run" / "evolve" / "best_design.json");
  EXPECT_FALSE(best.empty());
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "match" / "printable_design.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "export" / "fin.stl"));
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / "report.html"));
  const auto again = run_finforge("run " + file + " --out " + out + " --quiet");
  EXPECT_EQ(again.status, 2) << "a second run into a used folder needs --resume";
  const auto resumed = run_finforge("run " + file + " --out " + out + " --resume --quiet");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("[1/5] evolve: done earlier, skipped"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.err.find("[2/5] match: done earlier, skipped"), std::string::npos) << resumed.err;
  EXPECT_EQ(read_text(dir / "run" / "evolve" / "best_design.json"), best);
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "report.html"));
  EXPECT_EQ(read_text(dir / "run" / "report.html").find("javascript:"), std::string::npos);
}

}  // namespace
}  // namespace finforge
