// A predicted steady speed with its 95 % interval: what a tank trial of the printed fin should show.
// Three sources of spread, combined as independent variances (the delta method, one simulation pair per
// input):
//   - the calibrated coefficients (design.calibration: their log covariance, a t quantile on its dof),
//   - the materials' modulus ranges (a uniform spread of the print's true modulus over each): a bound
//     material's; a banded fin's, one source per grade; a voxel blend's resins and blend law's, each alone,
//   - the printer's thickness error (uniform over printed minus nominal),
// plus the calibration's model gap (a fin's true speed about the calibrated model, as a fraction). The
// half-width: sqrt(t^2 (coefficients^2 + gap^2) + z^2 (modulus^2 + thickness^2)), t on the calibration's dof.
// An uncalibrated design without a material has a zero-width interval.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/thread_pool.h"
#include "materials/material_database.h"
#include "sim/batch.h"
#include "sim/fin_design.h"

namespace finforge {

struct SpeedInterval {
  bool valid = true;  // false: a variant diverged (the interval is then not to be trusted)
  double nominal_cm_s = 0, low_cm_s = 0, high_cm_s = 0, sd_cm_s = 0;
  double coefficients_sd_cm_s = 0, modulus_sd_cm_s = 0, thickness_sd_cm_s = 0, model_gap_sd_cm_s = 0;
  std::vector<double> gradient_cm_s;  // d speed / d ln(coefficient), one per calibration coefficient
  // A banded or voxel fin's modulus spread by source (a grade's code, a resin's, the blend law's two
  // parameters); modulus_sd_cm_s is their root sum of squares.
  bool per_source = false;
  std::vector<std::pair<std::string, double>> modulus_sources_sd_cm_s;
  double quantile = 1.96;  // t(0.975, dof) on the calibration's parts (the normal's on the print's spreads)
  int simulations = 0;
};

// log step of the coefficients' central differences (5 %: well above the simulator's noise floor).
constexpr double kCoefficientLogStep = 0.05;

// `interrupt`: every simulation's SimulationOptions::interrupt (Python's Ctrl-C); nullptr, none.
std::vector<SpeedInterval> predict_speed_intervals(const MaterialDatabase& db,
                                                   std::span<const FinDesign> designs, ThreadPool& pool,
                                                   const std::function<void()>* interrupt = nullptr,
                                                   const BatchProgress* progress = nullptr);
SpeedInterval predict_speed_interval(const MaterialDatabase& db, const FinDesign& design, ThreadPool& pool);
// The same, simulated on this thread (inside a job that is already one of many in parallel).
SpeedInterval predict_speed_interval(const MaterialDatabase& db, const FinDesign& design);

// Whether the fin is printed from the database's materials: a bound fin, a band with a code, or a voxel
// blend of two resins. Such a print has the printer's thickness error; a trial plan gives it a range.
bool printed_from_database(const MaterialDatabase& db, const FinDesign& design);

// {"nominal", "low", "high", "sd", "sd_coefficients", "sd_modulus", "sd_thickness", "sd_model_gap"} in
// cm/s, "quantile", "valid", "simulations"; for a banded or voxel fin "sd_modulus_sources" too
// ({source: sd}).
nlohmann::json speed_interval_to_json(const SpeedInterval& interval);

// t(0.975, dof) for dof >= 1, the normal's 1.95996 for dof 0 (Boost.Math).
double two_sided_95_quantile(int dof);

}  // namespace finforge
