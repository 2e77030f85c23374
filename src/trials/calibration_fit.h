// Calibrating the simulator to a tank's measured fin means, with the fitted coefficients' uncertainty.
//
// Data: each fin's mean steady speed y_i over n_i trials. Model: y_i = f_i(theta) + e_i with
// Var(e_i) = sigma^2 / n_i, theta the natural logs of the fitted coefficients (all positive, acting
// multiplicatively). Fit: Nelder-Mead on the n-weighted rms (as before). Uncertainty: the least-squares
// covariance at the optimum, Cov = s^2 (J^T N J)^-1 with J the central-difference Jacobian of f in theta,
// N = diag(n_i) and s^2 = sum n_i r_i^2 / (m - p) over the m fins: the scatter of the fin means about the
// fit, so a model gap between fins widens it as trial noise does. Intervals use t(m - p).
// Which coefficients: the surge drag alone, the drag and the fin force scale (--fit-thrust), or "auto":
// the one of those with the smaller AICc (Hurvich & Tsai 1989; k = p + 1 counting sigma), with at least
// three fins a coefficient. (The body's yaw damping is calibratable in a file but no candidate: speed
// trials cannot identify it; docs/lab-loop.md.)
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sim/fin_design.h"
#include "trials/trial_plan.h"

namespace finforge {

struct FittedCoefficient {
  std::string key;  // design-file key, e.g. "surge_drag_coefficient"
  double before = 0, after = 0;
  double log_sd = 0;                   // sd of ln(after)
  double ci95_low = 0, ci95_high = 0;  // exp(ln(after) -+ t sd)
};

struct ModelCandidate {
  std::vector<std::string> keys;
  double weighted_rss = 0;  // sum n_i (y_i - f_i)^2, (cm/s)^2
  double aicc = 0;          // NaN where m - p - 2 < 1
  std::vector<double> x;    // fitted logs
};

struct Calibration {
  bool done = false;
  std::string skipped_because;
  double drag_before = 0.0, drag_after = 0.0;          // body.surge_drag_coefficient
  double thrust_before = 1.0, thrust_after = 1.0;      // water.fin_added_mass_coefficient
  double rms_before_cm_s = 0.0, rms_after_cm_s = 0.0;  // over the fins' mean speeds
  std::vector<double> calibrated_cm_s;                 // per fin, in plan order
  FinDesign calibrated_design;  // the best measured fin with the fitted coefficients and their uncertainty
  // The uncertainty (see above):
  std::vector<FittedCoefficient> coefficients;
  std::vector<double> log_covariance;   // p x p
  double correlation = 0;               // of the most correlated pair of logs (p >= 2)
  std::vector<std::string> correlated;  // that pair
  int residual_dof = 0;
  double model_gap_fraction = 0;  // a fin's true speed about the fit beyond trial noise, / speed
  std::string selection;          // "fixed" or "AICc"
  std::vector<ModelCandidate> candidates;
  std::vector<std::string> warnings;  // e.g. two coefficients the fins cannot separate
};

struct FinMeans {
  std::vector<double> mean_cm_s, sd_cm_s;
  std::vector<int> n;
};

// `model`: "drag", "drag+thrust" or "auto"; anything else is an InputError naming `field`.
void check_calibration_model(const std::string& model, const std::string& field);
// `interrupt`, when set, is every fit simulation's SimulationOptions::interrupt (Python's Ctrl-C).
// `progress`, when set, is called after each candidate's fit with the fits done and their count (a fit
// is seconds of simulation: a progress line's unit).
using FitProgress = std::function<void(std::size_t done, std::size_t total)>;
void calibrate(const TrialPlan& plan, const FinMeans& data, const std::string& model, int threads,
               Calibration& calibration, const std::function<void()>* interrupt = nullptr,
               const FitProgress* progress = nullptr);

// The design-file form of a calibration's uncertainty (sim/calibration.h), and `design` with the fitted
// coefficients and that uncertainty.
CalibrationDef uncertainty_of(const Calibration& calibration);
FinDesign calibrated(FinDesign design, const Calibration& calibration);

// AICc of a fit of p coefficients to m fin means with weighted residual sum `weighted_rss`.
double aicc(double weighted_rss, int m, int p);

// The least-squares covariance s^2 (J^T N J)^-1 (p x p, row-major) from the m x p Jacobian (row-major),
// the weights n_i and s^2; empty if J^T N J is singular.
std::vector<double> least_squares_covariance(const std::vector<double>& jacobian, int m, int p,
                                             const std::vector<int>& n, double s2);

}  // namespace finforge
