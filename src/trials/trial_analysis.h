// The analysis of a filled-in trial sheet against the plan's predictions: per-fin statistics, the
// rank agreement, the reality gap, a Figure-6-style chart, and a calibration of the simulator's body
// drag (and optionally a thrust scale) to the measured speeds.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "trials/block_model.h"
#include "trials/calibration_fit.h"
#include "trials/trial_plan.h"

namespace finforge {

// A filled sheet is a few kB a hundred trials; past this it is not a sheet (a device, a runaway file).
constexpr std::size_t kMaxSheetBytes = std::size_t{4} << 20;

struct MeasuredTrial {
  int trial = 0;
  std::string fin;
  double time_s = 0.0;
  double distance_m = 0.0;
  std::string notes;
  int line = 0;     // in the CSV, 1 = the header
  int block = 0;    // from the plan
  int session = 0;  // 0 ..: which plan + sheet pair (trials analyze takes several)
  // A trial measured from a tracked video (the sheet's track_file column): its speed and standard error.
  std::optional<double> tracked_speed_cm_s, tracked_se_cm_s;
  std::vector<double> covariates;  // per kCovariateColumns entry; NaN where the sheet has none
  // The print as measured on the bench (the sheet's print_thickness_mm and print_modulus_mpa columns): its
  // thickness by calipers, its static modulus by a cantilever test; 0 where not measured.
  double print_thickness_m = 0.0, print_modulus_pa = 0.0;
  double speed_cm_s() const { return tracked_speed_cm_s ? *tracked_speed_cm_s : distance_m / time_s * 100.0; }
};

// Optional per-trial columns of a filled sheet, fitted as covariates when every trial has them.
const std::vector<std::string>& covariate_columns();

// Reads the filled sheet against the plan. Rows with neither time nor distance are unfilled (not an
// error); every other fault is an InputError naming the line and the column. Optional columns:
// water_temperature_c and battery_v (covariates), track_file (a tracked video's CSV, relative to the
// sheet's folder, in place of the stopwatch; trials/track.h) and track_length_unit (m, cm or mm, for a
// track whose header states none), print_thickness_mm and print_modulus_mpa (the print as measured: the
// calibration simulates each fin at the mean of its rows' values; a uniform fin's only).
std::vector<MeasuredTrial> read_filled_sheet(const std::string& csv_text, const std::string& source,
                                             const TrialPlan& plan);

struct FinResult {
  std::string fin;
  int n = 0;
  double mean_cm_s = 0.0, sd_cm_s = 0.0, ci95_cm_s = 0.0;  // ci95: the half-width
  double predicted_cm_s = 0.0, predicted_min_cm_s = 0.0, predicted_max_cm_s = 0.0;
  double ratio = 0.0;  // measured / predicted (the reality gap); 0 without data
};

struct AnalysisOptions {
  bool calibrate = true;
  bool fit_thrust = false;  // also fit the fin's added-mass coefficient, which scales every fin force
  // "drag", "drag+thrust" (what fit_thrust asks for) or "auto" (chosen by AICc; calibration_fit.h)
  std::string coefficients = "drag";
  int threads = 0;
  const std::function<void()>* interrupt = nullptr;  // every fit's simulations (Python's Ctrl-C)
  // After each of the calibration's fits (calibration_fit.h); not owned.
  const std::function<void(std::size_t done, std::size_t total)>* progress = nullptr;
};

// One print of a design in one session (the same design printed again stays a separate print).
struct FinPrint {
  int session = 0;
  std::string fin;    // its id in that session's plan
  std::string label;  // its code on that session's sheet
  int n = 0;
  double mean_cm_s = 0.0;
};

struct TrialAnalysis {
  std::vector<FinResult> fins;                              // plan order
  std::vector<int> missing_trials;                          // planned, not filled in (one session)
  std::vector<std::pair<int, int>> missing_session_trials;  // (session, trial), several sessions
  int sessions = 1;
  std::vector<std::vector<FinPrint>> prints;  // per fin, several sessions only
  std::vector<std::string> covariates;        // those fitted
  BlockModel model;                           // fin + block (+ covariates); drift; pairwise (Holm)
  std::vector<std::string> warnings;          // covariates left out, ...
  double spearman = 0.0;                      // predicted vs measured means over fins with data; NaN if < 2
  double overall_ratio = 0.0;                 // geometric mean of the fins' ratios
  Calibration calibration;
};

TrialAnalysis analyze_trials(const TrialPlan& plan, const std::vector<MeasuredTrial>& trials,
                             const AnalysisOptions& options);

// Several plans and their filled sheets (rounds, days), analysed together (trial_sessions.cpp): one fin
// per distinct design, the session a factor, each print listed.
struct TrialSession {
  TrialPlan plan;
  std::vector<MeasuredTrial> trials;
};
TrialAnalysis analyze_sessions(const std::vector<TrialSession>& sessions, const AnalysisOptions& options);

// The block model's part of analysis.json, and the model fitted to a pooled set (trial_sessions.cpp).
nlohmann::json block_model_json(const TrialAnalysis& analysis);
void fit_model(const std::vector<MeasuredTrial>& trials, const TrialPlan& plan, TrialAnalysis& analysis);

nlohmann::json analysis_to_json(const TrialAnalysis& analysis);
std::string analysis_figure_svg(const TrialAnalysis& analysis);

// Writes DIR/analysis.json, DIR/figure6.svg and (if calibrated) DIR/calibrated.json.
void write_trial_analysis(const TrialAnalysis& analysis, const std::string& dir);

// The steady speed of `design` with the given body drag and fin force scale, cm/s.
double steady_speed_cm_s(const FinDesign& design, double surge_drag, double fin_force_scale);

}  // namespace finforge
