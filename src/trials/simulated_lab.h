// A simulated lab: the whole loop of print, swim, calibrate and choose, against a hidden "true" robot,
// so that the loop's claims can be measured where the truth is known.
//
// The truth is the simulator with a different body and coefficients (LabTruth) and trial noise. Each
// printed fin is one print: its modulus drawn uniformly over its material's range and its thickness off
// by a uniform draw over the printer's error. Round 0 prints the paper's six-material set; each later
// round calibrates on every fin measured so far ("auto": AICc), asks trials next for K fins not swum yet
// (or K at random) from the Tango + VeroWhitePlus candidates, and prints and swims them. After each
// calibration the predicted best candidate's speed and 95 % interval are compared with the true speed of a
// print of it, and (last round) every candidate's interval with a fresh print's true speed (the coverage).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "materials/material_database.h"
#include "sim/fin_design.h"
#include "trials/next_fins.h"

namespace finforge {

struct LabTruth {
  double surge_drag_coefficient = 0.20;  // the simulator's default: 0.30
  double fin_force_scale = 1.25;         // x water.fin_added_mass_coefficient (default 1)
  double yaw_drag_scale = 2.0;           // x body.yaw_drag_coefficient_n_m_s2: not calibrated
  double body_mass_scale = 1.1;          // x body mass and yaw inertia (a heavier robot): not calibrated
  double trial_noise = 0.04;             // relative sd of one timed trial
  // A truth that differs from finforge in structure, not only in coefficients: the fin as 12 segments
  // with distributed forces (finforge's lab model: the paper's 3 lumped), the body's added-mass coupling
  // (Munk; finforge: off), and joint damping and moduli off the data sheet's (damping_scale,
  // modulus_factor below). false: the in-family truth of before.
  bool out_of_family = false;
  int segments = 12;
  double damping_scale = 2.5;   // x every joint's retardation time
  double modulus_factor = 0.8;  // x every modulus
  // What the lab measures on each print before it swims (LabOptions::measured_prints): its thickness
  // with calipers (sd in metres) and its static bending modulus by a cantilever tip-deflection test
  // (relative sd; the test's deflection and the thickness it divides by, cubed).
  double caliper_sd_m = 0.01e-3;
  double cantilever_modulus_sd = 0.05;
};

struct LabOptions {
  LabTruth truth;
  int rounds = 2;          // trials next rounds after the six fins, 0 .. 5
  int fins_per_round = 3;  // 1 .. 10
  int replicates = 5;      // trials per fin
  bool random = false;     // choose at random instead of trials next's criterion
  std::uint64_t seed = 1;  // the lab's draws (prints, noise, random picks)
  int threads = 0;
  std::string coefficients = "auto";  // what each round's calibration may fit (calibration_fit.h)
  bool converged = false;  // the model predicts every fin on its converged chain (tank_resolution.h)
  // Each print's thickness and static modulus measured (LabTruth's errors) and the calibration simulating
  // the print as measured, not the design as planned: a print's own modulus (uniform over its grade's
  // range) and thickness error move a soft fin's speed by about 10 %, more than the trials' noise.
  bool measured_prints = false;
  NextCriterion criterion = NextCriterion::kPrediction;  // trials next's (next_fins.h)
  std::vector<double> frequencies_hz;  // trials next's candidates' gaits; empty: the paper's 0.9 Hz only
  std::vector<double> thicknesses_m;   // trials next's candidates' thicknesses; empty: 1, 1.5 and 2 mm
  // Called after each round with the round (0 ..) and the true robot's runs so far: a lab takes a minute or
  // more, and says how far it is. Not owned; nullptr: silent.
  const std::function<void(int round, long simulations)>* on_round = nullptr;
};

struct LabRound {
  int fins_measured = 0;
  std::vector<std::string> coefficients;  // fitted
  std::string best;                       // the predicted best candidate
  double predicted_cm_s = 0, low_cm_s = 0, high_cm_s = 0;
  double true_cm_s = 0;        // the true robot with the design as drawn (nominal modulus and thickness)
  double true_print_cm_s = 0;  // ... with one print of it (what the interval is for)
  double error_fraction() const { return std::abs(predicted_cm_s - true_cm_s) / true_cm_s; }
  bool covers() const { return low_cm_s <= true_print_cm_s && true_print_cm_s <= high_cm_s; }
  std::vector<std::string> picked;  // the fins chosen to print next (none after the last round)
  // Two fins no round prints and no candidate is (kHeldOutFins), the model's nominal prediction against
  // the truth as drawn: how far the calibration transfers to fins it never saw.
  struct HeldOut {
    std::string name;
    double predicted_cm_s = 0, true_cm_s = 0;
    double error_fraction() const { return std::abs(predicted_cm_s - true_cm_s) / true_cm_s; }
  };
  std::vector<HeldOut> held_out;
  double held_out_error() const {  // the worst of them
    double worst = 0.0;
    for (const HeldOut& h : held_out) worst = std::max(worst, h.error_fraction());
    return worst;
  }
};

struct LabResult {
  std::vector<LabRound> rounds;    // 0: after the six fins
  int intervals = 0, covered = 0;  // last round: every candidate against a fresh print
  struct Checked {
    std::string name;
    double low_cm_s, nominal_cm_s, high_cm_s, true_print_cm_s;
  };
  std::vector<Checked> checked;  // those intervals, one by one
  long simulations = 0;
  FinDesign final_model;  // the last calibration: the paper fin with its coefficients and uncertainty
};

LabResult run_simulated_lab(const LabOptions& options, const MaterialDatabase& db);
// The options' InputErrors, naming the flag, before any simulation (run_simulated_lab() calls it too).
// Returns the names trials next's candidates will have (a table's column is as wide as the longest).
std::vector<std::string> check_lab_options(const LabOptions& options, const MaterialDatabase& db);
nlohmann::json lab_to_json(const LabOptions& options, const LabResult& result);

}  // namespace finforge
