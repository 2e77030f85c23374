// trials analyze: reading a filled sheet, the calibration it runs, and the prints as measured.
#include "trials/trial_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/json_reader.h"
#include "materials/material_match.h"
#include "sim/design_io.h"
#include "sim/simulation.h"
#include "support/test_files.h"
#include "support/trial_sheets.h"
#include "trials/next_fins.h"
#include "trials/trial_statistics.h"

namespace finforge {
namespace {

using testing_support::filled_sheet;
using testing_support::read_text;
using testing_support::scratch_dir;
using testing_support::three_fins;

TEST(TrialAnalysis, CalibrationRecoversTheDragThatMadeTheMeasurements) {
  const auto dir = scratch_dir("calibrate");
  TrialPlanDef def;
  def.replicates = 2;
  const TrialPlan plan = make_trial_plan(three_fins(dir), def, default_material_database());
  const double true_drag = 0.6;
  std::map<std::string, double> truth;
  for (const auto& f : plan.fins) truth[f.id] = steady_speed_cm_s(f.design, true_drag, 1.0);
  const std::string csv = filled_sheet(plan, [&](const PlannedFin& f) { return truth[f.id]; });
  const TrialAnalysis a = analyze_trials(plan, read_filled_sheet(csv, "sheet", plan), AnalysisOptions{});
  ASSERT_TRUE(a.calibration.done) << a.calibration.skipped_because;
  EXPECT_NEAR(a.calibration.drag_after / true_drag, 1.0, 0.02);
  EXPECT_LT(a.calibration.rms_after_cm_s, 0.1 * a.calibration.rms_before_cm_s);
  for (const auto& f : a.fins) {
    EXPECT_EQ(f.n, 2);
    EXPECT_NEAR(f.mean_cm_s, truth[f.fin], 1e-9);
    EXPECT_NEAR(f.sd_cm_s, 0.0, 1e-9);
    EXPECT_LT(f.ratio, 1.0);  // more drag than the default: slower than predicted
  }
  EXPECT_DOUBLE_EQ(a.spearman, 1.0);  // same model, same order
  EXPECT_TRUE(a.missing_trials.empty());
  write_trial_analysis(a, (dir / "analysis").string());
  const FinDesign calibrated =
      read_design_file((dir / "analysis" / "calibrated.json").string(), &default_material_database());
  EXPECT_NEAR(calibrated.body.surge_drag_coefficient, a.calibration.drag_after, 1e-9);
  const auto json = parse_json_text(read_text(dir / "analysis" / "analysis.json"), "analysis");
  for (const char* key : {"fin", "n", "mean_speed_cm_s", "sd_cm_s", "ci95_cm_s", "predicted_speed_cm_s"})
    EXPECT_TRUE(json["fins"][0].contains(key)) << key;
  EXPECT_TRUE(json.contains("spearman"));
}

// Two prints off their designs (a grade's modulus anywhere in its range, the printer's thickness error):
// measured on the bench and written on the sheet, the calibration simulates the prints, and recovers the
// drag that made the measurements, which the designs as planned do not.
TEST(TrialAnalysis, ThePrintsAsMeasuredAreWhatTheCalibrationSimulates) {
  const auto dir = scratch_dir("as_printed");
  TrialPlanDef def;
  def.replicates = 2;
  const TrialPlan plan = make_trial_plan(three_fins(dir), def, default_material_database());
  const double true_drag = 0.6;
  // id -> {thickness mm, modulus MPa} of its print.
  std::map<std::string, std::pair<double, double>> print;
  std::map<std::string, double> truth;
  for (const auto& f : plan.fins) {
    const double e = f.design.fin.material.youngs_modulus_pa;
    const bool soft = e < 1e8;
    print[f.id] = {soft ? (f.id.find("9860") != std::string::npos ? 1.15 : 0.88) : 1.0,
                   (soft ? (f.id.find("9860") != std::string::npos ? 1.6 : 0.6) : 1.0) * e * 1e-6};
    FinDesign p = f.design;
    p.fin.thickness_m = print[f.id].first * 1e-3;
    p.fin.material.youngs_modulus_pa = print[f.id].second * 1e6;
    truth[f.id] = steady_speed_cm_s(p, true_drag, 1.0);
  }
  const std::string plain = filled_sheet(plan, [&](const PlannedFin& f) { return truth[f.id]; });
  std::istringstream in(plain);
  std::string line, measured;
  std::getline(in, line);
  measured = line + ",print_thickness_mm,print_modulus_mpa\n";
  for (const auto& t : plan.trials) {
    std::getline(in, line);
    std::ostringstream row;
    row.precision(12);
    row << line << ',' << print[t.fin].first << ',' << print[t.fin].second << '\n';
    measured += row.str();
  }
  AnalysisOptions options;
  options.coefficients = "drag";
  const TrialAnalysis as_planned = analyze_trials(plan, read_filled_sheet(plain, "sheet", plan), options);
  const TrialAnalysis as_printed = analyze_trials(plan, read_filled_sheet(measured, "sheet", plan), options);
  ASSERT_TRUE(as_planned.calibration.done && as_printed.calibration.done);
  EXPECT_NEAR(as_printed.calibration.drag_after / true_drag, 1.0, 0.02);
  EXPECT_LT(as_printed.calibration.rms_after_cm_s, 0.3 * as_planned.calibration.rms_after_cm_s);
  // Each fin's calibrated speed is its print's (the soft prints 12-15 % off in thickness), and the
  // calibrated design is the design (every fin here is 1 mm as planned), not its print.
  for (std::size_t i = 0; i < plan.fins.size(); ++i)
    EXPECT_NEAR(as_printed.calibration.calibrated_cm_s[i] / truth[plan.fins[i].id], 1.0, 0.02)
        << plan.fins[i].id;
  EXPECT_EQ(as_printed.calibration.calibrated_design.fin.thickness_m, 1e-3);
  // A bad value names its line and column.
  const auto refused = [&](const std::string& sheet, const std::string& message) {
    try {
      read_filled_sheet(sheet, "sheet.csv", plan);
      ADD_FAILURE() << "read: " << message;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  std::string bad = measured;
  bad.replace(bad.rfind(",1,"), 3, ",-1,");
  refused(bad, "column print_thickness_mm: -1 is not positive");
  bad.replace(bad.rfind(",-1,"), 4, ",900,");  // 90 cm: outside the design field's range
  refused(bad, "column print_thickness_mm: 900 is out of range (expected 0.001 .. 50)");
}

TEST(TrialAnalysis, PartlyFilledSheetIsAnalysedOnItsFilledRowsAndNamesTheMissingOnes) {
  const auto dir = scratch_dir("partial");
  TrialPlanDef def;
  def.replicates = 2;
  const TrialPlan plan = make_trial_plan(three_fins(dir), def, default_material_database());
  std::string csv = filled_sheet(plan, [](const PlannedFin& f) { return f.predicted_cm_s; });
  // Blank out trial 4's measurements.
  std::istringstream in(csv);
  std::string line, edited;
  while (std::getline(in, line)) {
    if (line.rfind("4,", 0) == 0) line = line.substr(0, line.find(',', line.find(',', 2) + 1)) + ",,,";
    edited += line + "\n";
  }
  AnalysisOptions options;
  options.calibrate = false;
  const TrialAnalysis a = analyze_trials(plan, read_filled_sheet(edited, "sheet", plan), options);
  EXPECT_EQ(a.missing_trials, std::vector<int>{4});
  int total = 0;
  for (const auto& f : a.fins) total += f.n;
  EXPECT_EQ(total, 5);
}

TEST(TrialAnalysis, SheetsAsSpreadsheetsSaveThemReadTheSame) {
  const auto dir = scratch_dir("spreadsheet");
  TrialPlanDef def;
  def.replicates = 2;
  const TrialPlan plan = make_trial_plan(three_fins(dir), def, default_material_database());
  const std::string lf = filled_sheet(plan, [](const PlannedFin& f) { return f.predicted_cm_s; });
  std::string crlf, cr;
  for (const char c : lf) {
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    cr += c == '\n' ? '\r' : c;
  }
  const auto reference = read_filled_sheet(lf, "lf.csv", plan);
  ASSERT_EQ(reference.size(), 6u);
  for (const std::string& variant : {"\xEF\xBB\xBF" + lf, crlf, "\xEF\xBB\xBF" + crlf, cr}) {
    const auto read = read_filled_sheet(variant, "saved.csv", plan);
    ASSERT_EQ(read.size(), reference.size());
    for (std::size_t i = 0; i < read.size(); ++i) {
      EXPECT_EQ(read[i].trial, reference[i].trial);
      EXPECT_EQ(read[i].time_s, reference[i].time_s);
    }
  }
}

TEST(TrialAnalysis, EveryBadRowIsNamedByLineAndColumn) {
  const auto dir = scratch_dir("bad_sheet");
  TrialPlanDef def;
  def.replicates = 1;
  def.blind = false;  // fin names on the sheet (a blind sheet's codes are tested above)
  const TrialPlan plan = make_trial_plan(three_fins(dir), def, default_material_database());
  const std::string header = "trial,block,fin,measured_time_s,measured_distance_m,notes\n";
  const std::string fin1 = plan.trials[0].fin, fin2 = plan.trials[1].fin;
  auto error_of = [&](const std::string& body) {
    try {
      read_filled_sheet(header + body, "sheet.csv", plan);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(
      error_of("1,1," + fin1 + ",abc,1.0,\n").find("line 2, column measured_time_s: 'abc' is not a number"),
      std::string::npos);
  EXPECT_NE(error_of("1,1," + fin1 + ",30,,\n").find("line 2, column measured_distance_m: empty"),
            std::string::npos);
  EXPECT_NE(error_of("1,1," + fin1 + ",-3,1,\n").find("is not positive"), std::string::npos);
  EXPECT_NE(error_of("9,1," + fin1 + ",30,1,\n").find("line 2, column trial: 9 is not a trial of the plan"),
            std::string::npos);
  EXPECT_NE(error_of("1,1," + fin1 + ",30,1,\n1,1," + fin1 + ",31,1,\n")
                .find("line 3, column trial: 1 appears again"),
            std::string::npos);
  EXPECT_NE(error_of("1,1," + fin2 + ",30,1,\n").find("does not match the plan"), std::string::npos);
  EXPECT_NE(error_of("1,1," + fin1 + ",0x11,1,\n").find("'0x11' is not a number"), std::string::npos);
  EXPECT_NE(error_of("1,1," + fin1 + ",inf,1,\n").find("'inf' is not a number"), std::string::npos);
  EXPECT_NE(error_of("1,1," + fin1 + ",30,1,\"left open\n").find("line 2: a quote is not closed"),
            std::string::npos);
  try {
    read_filled_sheet("trial,fin,notes\n", "sheet.csv", plan);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 1: column measured_time_s is missing"), std::string::npos);
  }
}

}  // namespace
}  // namespace finforge
