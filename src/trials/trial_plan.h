// Test-tank trial plans: a randomised complete block design over the printed fins, with the
// simulator's predictions, written as plan.json (everything), plan.csv (the data-entry sheet) and
// sheet.html (print-ready, to take to the tank).
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "materials/material_database.h"
#include "sim/fin_design.h"

namespace finforge {

struct TrialPlanDef {
  int replicates = 5;       // blocks; every block swims every fin once (paper: 5 trials a fin), 1 .. 100
  std::uint64_t seed = 1;   // shuffles the order within each block
  double distance_m = 1.0;  // timed distance in the tank, m; > 0
  double settle_s = 20.0;   // swimming before the timing starts, s; 0 .. 600 (the paper: "steady speed")
  double assumed_sd_m_s = 0.003;  // trial-to-trial spread for the power check, m/s; > 0 (an assumption)
  int threads = 0;
  // Blind (the default): the operator's sheet (sheet.html, plan.csv) names fins by code (A, B, ...) and
  // shows no prediction, so the stopwatch cannot favour one; key.html and plan.json hold the key and the
  // predictions; `trials analyze` decodes. false: the open sheet of before, for pilots.
  bool blind = true;
  // The tank's length, m; 0: not given. Each fin's settling swim, timed distance and body must fit
  // (trial_part.h: check_tank).
  double tank_length_m = 0.0;
  // The tab the fins are printed with ("10 x 3 mm, RGD835, holes 2x2mm@10mm"), when the planner knows it
  // (the pipeline does); shown in the key.
  std::string tab;
  // Each fin predicted on its converged chain (tank_resolution.h: distributed forces, the chain step,
  // N doubled until the speed settles within 1 %) instead of as its design file says. Saved in plan.json
  // ("converged": true) only when set.
  bool converged = false;
  // Passed to every simulation (SimulationOptions::interrupt): Python's Ctrl-C. Not owned, not saved.
  const std::function<void()>* interrupt = nullptr;
  // Called after each fin's predictions (nine simulations, more on a converged chain) with the fins done
  // and their count: a progress line. Not owned, not saved.
  const std::function<void(std::size_t done, std::size_t total)>* progress = nullptr;
};

struct PlannedFin {
  std::string id;  // unique, from the design file's name
  std::string design_file;
  FinDesign design;
  std::string material_name;        // "" if the design names no material
  double predicted_cm_s = 0.0;      // over the timed window (timed_as_in_the_tank), nominal modulus
  double predicted_min_cm_s = 0.0;  // over every band's modulus range and the printer's thickness error
  double predicted_max_cm_s = 0.0;
  std::string part;  // the part on the table: bands, planform, thicknesses (trial_part.h: part_text)
  std::vector<std::string> resins;  // the resins its blade needs loaded
  double tank_needed_m = 0.0;       // settling swim + timed distance + body (trial_part.h)
  double expected_time_s = 0.0;     // distance / nominal speed
  std::string code;                 // blind plans: the label on the fin and the sheet ("A", "B", ...)
  // A calibrated design (design.calibration): the 95 % interval of its steady speed
  // (materials/speed_interval.h); 0, 0 otherwise.
  double predicted_low_95_cm_s = 0.0, predicted_high_95_cm_s = 0.0;
};

struct PlannedTrial {
  int trial = 0;  // 1..
  int block = 0;  // 1..
  std::string fin;
};

struct TrialPlan {
  TrialPlanDef def;
  std::vector<PlannedFin> fins;
  std::vector<PlannedTrial> trials;
  std::vector<std::string> warnings;
};

// The block order: in each block a permutation of 0..fins-1 drawn from the seed and the block number.
std::vector<std::vector<int>> block_orders(int fins, int replicates, std::uint64_t seed);

// The blind codes of `fins` fins planned with `seed`, in design order ("C", "A", "B"): a seeded shuffle,
// so that the first design file is not always "A". The pipeline names the trial plate's objects by them.
std::vector<std::string> blind_codes(std::size_t fins, std::uint64_t seed);

// An InputError naming the flag for a setting out of its range (replicates 1 .. 100, distance > 0, ...).
void validate(const TrialPlanDef& def);

// The stopwatch's window, for the simulator. The tank times a fin from `settle_s` on (20 s by default),
// so a plan predicts the mean speed over whole tail-beat cycles from the first cycle boundary after the
// settle, for kTimedWindowS: duration_s and steady_cycles are set to that, whatever the design file
// said (a soft fin is still speeding up at 10 s: FLX980 0.61 cm/s there, 0.82 over this window and 0.83
// by a minute). Past 10 s of timing a settled fin's mean moves by less than 1 %; a whole timed distance
// (often 60-160 s) would cost 5-15 times as much to simulate.
inline constexpr double kTimedWindowS = 10.0;
FinDesign timed_as_in_the_tank(FinDesign design, const TrialPlanDef& def);

// Simulates every design (steady speed, nominal and over its material's range) and lays out the trials.
TrialPlan make_trial_plan(const std::vector<std::string>& design_files, const TrialPlanDef& def,
                          const MaterialDatabase& db);

nlohmann::json plan_to_json(const TrialPlan& plan);
// The fins' designs are read with `catalogue`'s materials (the database the plan was made with).
TrialPlan plan_from_json(const nlohmann::json& document, const std::string& source,
                         const MaterialCatalogue* catalogue);

// The CSV columns, in order; the last three are for the operator to fill in. Blind: no material,
// geometry or prediction.
const std::vector<std::string>& plan_csv_columns(bool blind = false);
std::string plan_to_csv(const TrialPlan& plan);
std::string plan_to_html(const TrialPlan& plan);

// Blind plans: the operator's sheet (codes, no predictions) and the key sheet (trial_sheets.cpp).
std::string blind_sheet_html(const TrialPlan& plan);
std::string key_sheet_html(const TrialPlan& plan);
// The fin's label on the sheet: its code in a blind plan, else its id.
const std::string& sheet_label(const TrialPlan& plan, const PlannedFin& fin);

// Writes DIR/plan.json, DIR/plan.csv and DIR/sheet.html (and DIR/key.html when blind), each atomically.
void write_trial_plan(const TrialPlan& plan, const std::string& dir);

}  // namespace finforge
