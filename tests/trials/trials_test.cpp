#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/json_reader.h"
#include "core/svg_plot.h"
#include "materials/material_match.h"
#include "optim/optimizer.h"
#include "sim/design_io.h"
#include "sim/simulation.h"
#include "support/test_files.h"
#include "support/trial_sheets.h"
#include "trials/next_fins.h"
#include "trials/trial_analysis.h"
#include "trials/trial_statistics.h"

namespace finforge {
namespace {

using testing_support::filled_sheet;
using testing_support::read_text;
using testing_support::scratch_dir;
using testing_support::three_fins;

TEST(TrialStatistics, StudentQuantilesMatchTables) {
  EXPECT_NEAR(t_quantile(0.975, 1), 12.7062, 2e-3);
  EXPECT_NEAR(t_quantile(0.975, 4), 2.776445, 1e-5);
  EXPECT_NEAR(t_quantile(0.975, 9), 2.262157, 1e-5);
  EXPECT_NEAR(t_quantile(0.95, 30), 1.697261, 1e-5);
  EXPECT_NEAR(t_quantile(0.025, 4), -2.776445, 1e-5);
}

TEST(TrialStatistics, SummaryMatchesHandComputedValues) {
  const Summary s = summarize({1, 2, 3, 4, 5});
  EXPECT_EQ(s.n, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_NEAR(s.sd, std::sqrt(2.5), 1e-12);
  EXPECT_NEAR(s.ci95_half, 2.776445 * std::sqrt(2.5) / std::sqrt(5.0), 1e-5);
  const Summary one = summarize({4.2});
  EXPECT_EQ(one.sd, 0.0);
  EXPECT_EQ(one.ci95_half, 0.0);
}

TEST(TrialStatistics, SpearmanOnKnownOrderings) {
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0);
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3}, {1, 100, 1000}), 1.0);  // ranks, not values
  // Ties take their average rank: ranks (1, 2, 3.5, 5, 3.5); rho = 8 / sqrt(10 x 9.5).
  EXPECT_NEAR(spearman({1, 2, 3, 4, 5}, {5, 6, 7, 8, 7}), 8.0 / std::sqrt(95.0), 1e-12);
  EXPECT_TRUE(std::isnan(spearman({1}, {2})));
}

TEST(TrialStatistics, PowerOfTheTwoSampleTTestMatchesPublishedTables) {
  // Cohen's d = 1: 17 per group reach 0.80 (0.807), 16 do not (0.781).
  EXPECT_NEAR(two_sample_power(1.0, 1.0, 17), 0.807, 2e-3);
  EXPECT_NEAR(two_sample_power(1.0, 1.0, 16), 0.781, 2e-3);
  EXPECT_EQ(replicates_for_power(1.0, 1.0), 17);
  EXPECT_EQ(replicates_for_power(0.5, 0.3), 7);
  EXPECT_NEAR(two_sample_power(0.0, 1.0, 10), 0.05, 1e-3);  // no difference: the test's size
}

TEST(TrialPlan, EveryBlockSwimsEveryFinOnceAndTheSeedFixesTheOrder) {
  const auto orders = block_orders(6, 5, 42);
  ASSERT_EQ(orders.size(), 5u);
  for (const auto& block : orders) {
    EXPECT_EQ(std::set<int>(block.begin(), block.end()).size(), 6u);
    EXPECT_EQ(block.size(), 6u);
  }
  EXPECT_EQ(block_orders(6, 5, 42), orders);
  EXPECT_NE(block_orders(6, 5, 43), orders);
  bool shuffled = false;  // not every block in the same order
  for (const auto& block : orders) shuffled = shuffled || block != orders.front();
  EXPECT_TRUE(shuffled);
}

TEST(TrialPlan, PlansEveryFinWithItsPredictionAndWritesTheThreeFiles) {
  const auto dir = scratch_dir("plan");
  TrialPlanDef def;
  def.replicates = 4;
  def.blind = false;  // the open sheet, for pilots
  const TrialPlan plan = make_trial_plan(three_fins(dir), def, default_material_database());
  ASSERT_EQ(plan.trials.size(), 12u);
  for (const auto& f : plan.fins) {
    EXPECT_GT(f.predicted_cm_s, 0.3) << f.id;
    EXPECT_LE(f.predicted_min_cm_s, f.predicted_cm_s + 1e-12);
    EXPECT_GE(f.predicted_max_cm_s, f.predicted_cm_s - 1e-12);
    EXPECT_NEAR(f.expected_time_s, 100.0 / f.predicted_cm_s, 1e-9);
  }
  write_trial_plan(plan, (dir / "out").string());
  const std::string csv = read_text(dir / "out" / "plan.csv");
  EXPECT_EQ(
      csv.substr(0, csv.find('\n')),
      "trial,block,fin,material,length_cm,height_cm,thickness_mm,frequency_hz,amplitude_deg,bias_deg,settle_"
      "s,"
      "distance_m,predicted_speed_cm_s,predicted_min_cm_s,predicted_max_cm_s,expected_time_s,measured_time_s,"
      "measured_distance_m,notes");
  EXPECT_NE(read_text(dir / "out" / "sheet.html").find("Water temperature"), std::string::npos);
  const TrialPlan back = plan_from_json(parse_json_text(read_text(dir / "out" / "plan.json"), "plan"), "plan",
                                        &default_material_database());
  ASSERT_EQ(back.trials.size(), plan.trials.size());
  for (std::size_t i = 0; i < plan.trials.size(); ++i) EXPECT_EQ(back.trials[i].fin, plan.trials[i].fin);
  for (std::size_t i = 0; i < plan.fins.size(); ++i) {
    EXPECT_EQ(back.fins[i].id, plan.fins[i].id);
    EXPECT_DOUBLE_EQ(back.fins[i].predicted_cm_s, plan.fins[i].predicted_cm_s);
    EXPECT_NEAR(back.fins[i].design.fin.material.youngs_modulus_pa /
                    plan.fins[i].design.fin.material.youngs_modulus_pa,
                1.0, 1e-12);
  }
}

TEST(TrialPlan, BlindSheetShowsCodesOnlyAndTheKeyAndAnalysisDecodeThem) {
  const auto dir = scratch_dir("blind");
  TrialPlanDef def;
  def.replicates = 2;
  const TrialPlan plan = make_trial_plan(three_fins(dir), def, default_material_database());
  write_trial_plan(plan, (dir / "out").string());
  std::set<std::string> codes;
  for (const auto& f : plan.fins) codes.insert(f.code);
  EXPECT_EQ(codes, (std::set<std::string>{"A", "B", "C"}));
  const std::string csv = read_text(dir / "out" / "plan.csv"), sheet = read_text(dir / "out" / "sheet.html");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "trial,block,fin,frequency_hz,amplitude_deg,bias_deg,settle_s,distance_m,measured_time_s,"
            "measured_distance_m,notes");
  for (const auto& f : plan.fins) {
    // Neither the operator's CSV nor the sheet names a fin, its material or a prediction.
    for (const std::string& text : {csv, sheet}) {
      EXPECT_EQ(text.find(f.id), std::string::npos) << f.id;
      EXPECT_EQ(text.find(f.design.fin.material.code), std::string::npos) << f.design.fin.material.code;
    }
    EXPECT_NE(read_text(dir / "out" / "key.html").find(f.id), std::string::npos);
  }
  EXPECT_EQ(sheet.find("predicted"), std::string::npos);
  EXPECT_EQ(sheet.find("expected"), std::string::npos);
  const TrialPlan back = plan_from_json(parse_json_text(read_text(dir / "out" / "plan.json"), "plan"), "plan",
                                        &default_material_database());
  ASSERT_TRUE(back.def.blind);
  const auto trials =
      read_filled_sheet(filled_sheet(back, [](const PlannedFin&) { return 2.0; }), "sheet", back);
  ASSERT_EQ(trials.size(), 6u);
  for (const auto& t : trials)
    EXPECT_TRUE(std::any_of(plan.fins.begin(), plan.fins.end(), [&](auto& f) { return f.id == t.fin; }));
  // A fin's id where its code belongs is refused, naming the line and what the plan expects.
  std::string wrong = filled_sheet(back, [](const PlannedFin&) { return 2.0; });
  const auto first = back.trials.front();
  wrong.replace(wrong.find("\n1,1,") + 5, 1, first.fin);
  EXPECT_THROW(read_filled_sheet(wrong, "sheet", back), InputError);
}

// A flared, tapered fin of three bands, written and read back so that the database fills each band.
std::string graded_fin(const std::filesystem::path& dir, double frequency_hz = 0.9) {
  FinDesign d;
  d.fin.length_m = 0.1;
  d.fin.height_m = 0.03;
  d.fin.span_profile = {{0.0, 0.03}, {1.0, 0.045}};
  d.fin.thickness_m = 2e-3;
  d.fin.tip_thickness_m = 1e-3;
  d.fin.material.code = "RGD835";
  d.fin.material.youngs_modulus_pa = default_material_database().at("RGD835").nominal_modulus_pa();
  const char* codes[3] = {"RGD835", "FLX9895-DM", "FLX9860-DM"};
  const double ends[3] = {0.4, 0.75, 1.0};
  for (int i = 0; i < 3; ++i) {
    FinBand b;
    b.end_fraction = ends[i];
    b.material.code = codes[i];
    b.material.youngs_modulus_pa = default_material_database().at(codes[i]).nominal_modulus_pa();
    d.fin.bands.push_back(b);
  }
  d.gait.frequency_hz = frequency_hz;
  d.simulation.duration_s = 6.0;
  const std::string file =
      (dir / ("graded_" + std::to_string(static_cast<int>(frequency_hz * 10)) + ".json")).string();
  write_design_file(file, d);
  return file;
}

TEST(TrialPlan, TheKeyDescribesAGradedPartAndItsIntervalCarriesTheBandsRanges) {
  const auto dir = scratch_dir("graded_key");
  TrialPlanDef def;
  def.replicates = 2;
  const TrialPlan plan =
      make_trial_plan({graded_fin(dir), graded_fin(dir, 1.5)}, def, default_material_database());
  const PlannedFin& f = plan.fins[0];
  EXPECT_EQ(f.part, "RGD835 0-40 %, FLX9895-DM 40-75 %, FLX9860-DM 75-100 %; 10 x 3 -> 4.5 cm; 2 -> 1 mm");
  EXPECT_EQ(f.resins, (std::vector<std::string>{"FLX930", "RGD835"}));  // the embedded printer's loaded pair
  // The bands' modulus ranges and the thickness error: a range of several per cent, not zero.
  EXPECT_GT(f.predicted_max_cm_s - f.predicted_min_cm_s, 0.03 * f.predicted_cm_s);
  EXPECT_LE(f.predicted_min_cm_s, f.predicted_cm_s);
  EXPECT_GE(f.predicted_max_cm_s, f.predicted_cm_s);
  write_trial_plan(plan, (dir / "out").string());
  const std::string key = read_text(dir / "out" / "key.html"), sheet = read_text(dir / "out" / "sheet.html");
  EXPECT_NE(key.find(xml_escape(f.part)), std::string::npos) << key;
  EXPECT_NE(key.find("FLX930 + RGD835"), std::string::npos);
  // Two gaits: the operator's sheet says where the servo is set again, and shows each trial's setting.
  EXPECT_NE(sheet.find("2 servo settings in this plan"), std::string::npos);
  EXPECT_NE(sheet.find("<b>set servo</b> 1.5 Hz +-15 deg"), std::string::npos);
  EXPECT_EQ(sheet.find("FLX9895-DM"), std::string::npos);
}

TEST(TrialPlan, ABandedFinWithoutAFinCodeAndAVoxelFinGetARangeAndTheirPart) {
  // Only the bands name materials (as examples/shaped_graded_fin.json): still a printed part, with the
  // bands' ranges; a voxel blade names its two resins and fractions, and its range spans the blend's.
  const auto dir = scratch_dir("unbound_parts");
  FinDesign banded = read_design_file(graded_fin(dir), &default_material_database());
  banded.fin.material = FinMaterial{};
  const std::string banded_file = (dir / "banded.json").string();
  write_design_file(banded_file, banded);
  TrialPlanDef def;
  def.replicates = 2;
  const TrialPlan a = make_trial_plan({banded_file}, def, default_material_database());
  EXPECT_GT(a.fins[0].predicted_max_cm_s - a.fins[0].predicted_min_cm_s, 0.03 * a.fins[0].predicted_cm_s);
  for (const std::string& w : a.warnings) EXPECT_EQ(w.find("names no material"), std::string::npos) << w;

  const MaterialDatabase j850 =
      read_material_database("", FINFORGE_SOURCE_DIR "/materials/j850_printer.json");
  FinDesign voxel = read_design_file(FINFORGE_SOURCE_DIR "/examples/voxel_graded_fin.json", &j850);
  voxel.simulation.duration_s = 6.0;
  const std::string voxel_file = (dir / "voxel.json").string();
  write_design_file(voxel_file, voxel);
  const TrialPlan v = make_trial_plan({voxel_file}, def, j850);
  const PlannedFin& f = v.fins[0];
  EXPECT_EQ(
      f.part,
      "FLX2040 + RGD835 voxels, rigid fraction 0.9 at 0 %, 0.6 at 50 %, 0.3 at 100 %; 8 x 2.5 cm; 0.6 mm");
  EXPECT_EQ(f.resins, (std::vector<std::string>{"FLX2040", "RGD835"}));
  // The blend at the ends of its range everywhere: wider than the thickness error alone gives.
  FinDesign thick = timed_as_in_the_tank(voxel, def);  // as the plan simulates it
  thick.fin.thickness_m += j850.printer().thickness_error_max_m;
  const double thickness_only = simulate(make_model(thick)).steady_speed_m_s * 100.0 - f.predicted_cm_s;
  EXPECT_GT(f.predicted_max_cm_s - f.predicted_min_cm_s, 2.0 * std::abs(thickness_only));
}

TEST(TrialPlan, AFinIsPredictedOverTheStopwatchsWindowAfterTheSettle) {
  // The tank times from the settle on; a soft fin is still speeding up at 10 s, so the plan simulates
  // to the first cycle boundary after the settle and 10 s more, and predicts the mean over those cycles.
  FinDesign soft = with_material(FinDesign{}, default_material_database().at("FLX980"));
  TrialPlanDef def;  // settle 20 s
  const FinDesign timed = timed_as_in_the_tank(soft, def);
  EXPECT_EQ(timed.simulation.steady_cycles, 9);  // 10 s at 0.9 Hz
  EXPECT_NEAR(timed.simulation.duration_s, 30.0, 1e-12);
  def.settle_s = 20.5;  // not on a cycle boundary: the window starts at the next one
  const FinDesign later = timed_as_in_the_tank(soft, def);
  EXPECT_NEAR(later.simulation.duration_s - 9 / 0.9, 19 / 0.9, 1e-12);
  EXPECT_GE(later.simulation.duration_s - 9 / 0.9, 20.5);
  const double at_10_s = simulate(make_model(soft)).steady_speed_m_s;
  const double over_window = simulate(make_model(timed)).steady_speed_m_s;
  FinDesign minute = timed;
  minute.simulation.duration_s = 60.0;
  const double settled = simulate(make_model(minute)).steady_speed_m_s;
  EXPECT_GT(over_window, 1.2 * at_10_s);               // the 10 s figure was a fin still speeding up
  EXPECT_NEAR(over_window, settled, 0.015 * settled);  // the window's mean is the settled speed
  // The plan predicts exactly that, and its designs carry the window for the analysis.
  const auto dir = scratch_dir("timed_plan");
  const std::string file = (dir / "soft.json").string();
  write_design_file(file, soft);
  const TrialPlan plan = make_trial_plan({file}, TrialPlanDef{}, default_material_database());
  // To rounding: the plan reads the design back from its file, and not every modulus in Pa has a GPa
  // value that multiplies back to it exactly (core/units.cpp: in_file_units).
  EXPECT_NEAR(plan.fins[0].predicted_cm_s, over_window * 100.0, 1e-12 * over_window * 100.0);
  EXPECT_EQ(plan.fins[0].design.simulation.steady_cycles, 9);
  TrialPlanDef long_settle;
  long_settle.settle_s = 601;
  EXPECT_THROW(validate(long_settle), InputError);
}

TEST(TrialPlan, ATankTooShortForAFinIsRefusedNamingItAndALongerOnePasses) {
  const auto dir = scratch_dir("tank");
  TrialPlanDef def;
  def.replicates = 2;
  const auto files = three_fins(dir);
  def.tank_length_m = 3.0;
  const TrialPlan fits = make_trial_plan(files, def, default_material_database());
  double most = 0.0;
  std::string longest;
  for (const auto& f : fits.fins) {
    EXPECT_NEAR(f.tank_needed_m, 20.0 * f.predicted_max_cm_s / 100 + 1.0 + 0.14, 1e-12) << f.id;
    if (f.tank_needed_m > most) most = f.tank_needed_m, longest = f.id;
  }
  def.tank_length_m = most - 0.01;
  try {
    make_trial_plan(files, def, default_material_database());
    ADD_FAILURE() << "a tank shorter than a fin needs was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--tank-length: "), std::string::npos) << m;
    EXPECT_NE(m.find("is shorter than fin " + longest + " needs"), std::string::npos) << m;
    EXPECT_NE(m.find("or --settle "), std::string::npos) << m;
  }
}

TEST(TrialNext, EachRoundsRandomDrawDiffersFromOneSeed) {
  const FinDesign round1 = read_design_file(FINFORGE_SOURCE_DIR "/examples/trials/calibrated_lab.json",
                                            &default_material_database());
  FinDesign round2 = round1;
  round2.body.surge_drag_coefficient *= 1.01;  // calibrated again after more trials
  EXPECT_EQ(round_seed(1, round1), round_seed(1, round1));
  EXPECT_NE(round_seed(1, round1), round_seed(1, round2));
  EXPECT_NE(round_seed(1, round1), round_seed(2, round1));
  // The permutation the picks are drawn from moves with it.
  const auto picks = [](std::uint64_t seed) {
    SeededEngine engine(seed);
    std::vector<std::size_t> order(12);
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    for (std::size_t i = order.size() - 1; i > 0; --i) std::swap(order[i], order[engine.index(i + 1)]);
    return std::vector<std::size_t>(order.begin(), order.begin() + 3);
  };
  EXPECT_NE(picks(round_seed(1, round1)), picks(round_seed(1, round2)));
}

TEST(TrialPlan, TheSixFinExampleIsCurrent) {
  const auto here = std::filesystem::current_path();
  std::filesystem::current_path(FINFORGE_SOURCE_DIR);
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator("examples/trials/paper_six_fins"))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  const TrialPlan plan = make_trial_plan(files, TrialPlanDef{}, default_material_database());
  const auto committed = parse_json_text(read_text("examples/trials/paper_six_fins/plan/plan.json"), "plan");
  std::filesystem::current_path(here);
  ASSERT_EQ(plan.fins.size(), 6u);
  auto fresh = plan_to_json(plan);
  EXPECT_EQ(fresh["trials"], committed["trials"]);
  for (std::size_t i = 0; i < 6; ++i)
    for (const char* key :
         {"predicted_speed_cm_s", "predicted_min_cm_s", "predicted_max_cm_s", "tank_needed_m"})
      EXPECT_NEAR(fresh["fins"][i][key].get<double>(), committed["fins"][i][key].get<double>(), 1e-9) << key;
}

}  // namespace
}  // namespace finforge
