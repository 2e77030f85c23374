#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_support.h"

namespace finforge {
namespace {

using testing_support::read_text;
using testing_support::run_finforge;
using testing_support::scratch_dir;

const std::string kSixFins = FINFORGE_SOURCE_DIR "/examples/trials/paper_six_fins/";

TEST(CliTrials, PowerAnswersTheIssuesExample) {
  const auto r = run_finforge("trials power --difference 0.5cm/s --sd 0.3cm/s");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("7 trials per fin", 0), 0u) << r.out;
}

TEST(CliTrials, PlanWritesTheSheetsAndWarnsAboutFinsTooCloseToTell) {
  const auto dir = scratch_dir("cli_plan");
  const auto r = run_finforge("trials plan " + kSixFins + "5_rgd8530dm.json " + kSixFins +
                              "6_rgd835.json --replicates 3 --seed 4 --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning: fins 5_rgd8530dm and 6_rgd835 are predicted only"), std::string::npos)
      << r.err;
  for (const char* f : {"plan.json", "plan.csv", "sheet.html"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const auto plan = nlohmann::json::parse(read_text(dir / "plan.json"));
  EXPECT_EQ(plan["trials"].size(), 6u);
  EXPECT_EQ(plan["seed"], 4);
}

TEST(CliTrials, AnalyzeOnAnUnfilledSheetSaysWhatIsMissing) {
  const auto dir = scratch_dir("cli_analyze_empty");
  const auto r = run_finforge("trials analyze " + kSixFins + "plan/plan.json " + kSixFins +
                              "plan/plan.csv --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("30 planned trials not filled in"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("calibration skipped: no fin has a measured trial"), std::string::npos) << r.out;
}

TEST(CliTrials, TwoDaysAreAnalysedTogetherWithTheSessionAsAFactor) {
  const auto dir = scratch_dir("cli_analyze_two_days");
  const std::string plan = kSixFins + "plan/plan.json ";
  const auto r = run_finforge("trials analyze " + plan + kSixFins + "plan/measured.csv " + plan + kSixFins +
                              "plan/measured_day2.csv --no-calibration --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("3_flx9885dm             10  3.47"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("session: F(1, 45)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pairwise (Holm): 15 of 15 pairs differ"), std::string::npos) << r.out;
  // Day 2 alone has the water temperature and battery columns (and two tracked trials): fitted there.
  const auto day2 = run_finforge("trials analyze " + plan + kSixFins +
                                 "plan/measured_day2.csv --no-calibration --out " + (dir / "day2").string());
  ASSERT_EQ(day2.status, 0) << day2.err;
  EXPECT_NE(day2.out.find("water_temperature_c: "), std::string::npos) << day2.out;
  const auto j = nlohmann::json::parse(read_text(dir / "day2" / "analysis.json"));
  EXPECT_EQ(j["model"]["covariates"], nlohmann::json({"water_temperature_c", "battery_v"}));
  EXPECT_EQ(j["fins"][2]["n"], 5);
}

TEST(CliTrials, ImportTrackMeasuresTheExampleTrack) {
  const auto r = run_finforge("trials import-track " + kSixFins +
                              "plan/tracks/trial01.csv --length-unit cm --settle 20s");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("(Tracker, 1489 tracked points): 3.618 +- "), std::string::npos) << r.out;
}

struct BadTrials {
  std::string args;
  std::string names;
};

void PrintTo(const BadTrials& b, std::ostream* os) {
  *os << b.args;
}

class CliTrialsBadInput : public testing::TestWithParam<BadTrials> {};

TEST_P(CliTrialsBadInput, OneLineErrorExitTwoNothingWritten) {
  const auto dir = scratch_dir("cli_trials_bad");
  std::ofstream(dir / "bad.csv")
      << "trial,block,fin,measured_time_s,measured_distance_m,notes\n1,1,x,abc,1,\n";
  std::string args = GetParam().args;
  for (std::size_t at; (at = args.find("DIR")) != std::string::npos;) args.replace(at, 3, dir.string());
  const auto r = run_finforge(args);
  EXPECT_ONE_LINE_ERROR(r, GetParam().names);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

INSTANTIATE_TEST_SUITE_P(
    EveryKind, CliTrialsBadInput,
    testing::Values(BadTrials{"trials power --difference 0.5cm", "--difference: '0.5cm' is not a speed"},
                    BadTrials{"trials power --difference 0.5cm/s --sd -1cm/s", "--sd"},
                    BadTrials{"trials plan " + kSixFins + "1_flx980.json --replicates 0 --out DIR/out",
                              "--replicates: 0"},
                    BadTrials{"trials plan " + kSixFins + "1_flx980.json --distance 1s --out DIR/out",
                              "--distance"},
                    BadTrials{"trials analyze " + kSixFins + "plan/plan.json DIR/bad.csv --out DIR/out",
                              "bad.csv: line 2, column fin: 'x' but trial 1"},
                    BadTrials{"trials analyze " + kSixFins + "1_flx980.json DIR/bad.csv --out DIR/out",
                              "is not a trial plan"},
                    BadTrials{"trials analyze " + kSixFins + "plan/plan.json DIR/bad.csv " + kSixFins +
                                  "plan/plan.json --out DIR/out",
                              "analyze: 3 files (expected pairs"},
                    BadTrials{"trials import-track " + kSixFins + "plan/tracks/trial01.csv --out DIR/out",
                              "column x: no unit"},
                    BadTrials{"trials import-track " + kSixFins +
                                  "plan/tracks/trial01.csv --length-unit inch --out DIR/out",
                              "--length-unit: unit 'inch' is not known"},
                    BadTrials{"trials import-track " + kSixFins +
                                  "plan/tracks/trial01.csv --length-unit cm --settle 60s --out DIR/out",
                              "within the settle of 60 s"},
                    BadTrials{"trials next " FINFORGE_SOURCE_DIR
                              "/examples/trials/calibrated_lab.json --criterion best --out DIR/out",
                              "--criterion: 'best' is not known (expected prediction or d-optimal)"},
                    BadTrials{"trials next " FINFORGE_SOURCE_DIR
                              "/examples/trials/calibrated_lab.json --frequencies 0.9Hz,30Hz --out DIR/out",
                              "--frequencies: 30 Hz is out of range"},
                    BadTrials{"trials next " FINFORGE_SOURCE_DIR "/examples/trials/calibrated_lab.json "
                              "--candidates " FINFORGE_SOURCE_DIR
                              "/examples/trials/paper_six_fins/1_flx980.json --measured " FINFORGE_SOURCE_DIR
                              "/examples/trials/paper_six_fins/plan/plan.json --out DIR/out",
                              "--measured: all 1 candidates were swum already"},
                    // Refused before the lab's first round (minutes of simulation), not after it.
                    BadTrials{"trials lab --thicknesses 0.3mm,1mm --out DIR/out",
                              "--thicknesses: 0.3 mm does not print"}));

}  // namespace
}  // namespace finforge
