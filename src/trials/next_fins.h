// Which fins to print next: from printable candidates, the ones whose tank trials would most reduce the
// calibrated model's uncertainty where it matters.
//
// Candidates: the calibrated design's geometry in every material of one resin pair (what one Connex job
// can print) at each printable thickness and each gait frequency, or given designs. Each gets its
// predicted speed, its 95 % interval and its sensitivity g to the calibrated log coefficients
// (materials/speed_interval.h). A candidate already swum (`measured`, trial_part.h: same_trial) is not
// picked again unless `replicate`. Criterion, stated: first the predicted optimum (only its own trials
// remove its model gap and confirm it), then greedy picks (optim/experiment_design.h), each fin observed
// with v = sd_trial^2 / replicates + its modulus, thickness and model-gap variances:
// - `prediction` (the default): the fin that most lowers the sum over every candidate of its relative
//   prediction variance g Cov g^T / speed^2, Cov updated pick by pick: the model learnt where the lab
//   will choose materials, not only at its optimum;
// - `d-optimal`: the fin that most increases log det of the information Cov^-1 + sum g g^T / v, the one
//   that most shrinks the coefficients' joint uncertainty.
// `random`: the same number of distinct candidates, at random (the baseline the simulated lab compares
// with).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "materials/material_database.h"
#include "materials/speed_interval.h"
#include "sim/batch.h"
#include "sim/fin_design.h"
#include "trials/trial_plan.h"

namespace finforge {

enum class NextCriterion { kPrediction, kDOptimal };

// "prediction" or "d-optimal"; an InputError naming `field` otherwise.
NextCriterion parse_next_criterion(const std::string& text, const std::string& field);

struct NextOptions {
  int fins = 3;                     // how many to pick, 1 .. 50
  std::vector<std::string> resins;  // the resin pair; empty: the calibrated fin's and the printer's tab resin
  std::vector<double> thicknesses_m;  // empty: 1, 1.5 and 2 mm (those the printer can make)
  // Each candidate at each of these servo frequencies (damping and stiffness separate with frequency);
  // empty: the calibrated design's gait only. In a design's range (gait.frequency_hz).
  std::vector<double> frequencies_hz;
  NextCriterion criterion = NextCriterion::kPrediction;
  std::vector<FinDesign> measured;  // designs swum already (the plans analysed): not picked again
  bool replicate = false;           // ... unless replication is the point
  int replicates = 5;               // trials per picked fin
  double trial_sd_cm_s = 0.3;       // assumed trial-to-trial sd
  bool random = false;
  std::uint64_t seed = 1;  // random picks only
  int threads = 0;
  // The tank's settle, s: every candidate is predicted over the stopwatch's window (trial_plan.h:
  // timed_as_in_the_tank), as the plan written for the picks will be.
  double settle_s = TrialPlanDef{}.settle_s;
  bool converged = false;  // each candidate on its converged chain (tank_resolution.h), as a converged plan

  const std::function<void()>* interrupt = nullptr;  // every simulation's (Python's Ctrl-C); not owned
  const BatchProgress* progress = nullptr;           // after each of the candidates' simulations; not owned
};

// The designs of the plans swum already (trials plan's or trials next's plan.json files): NextOptions'
// `measured`.
std::vector<FinDesign> swum_designs(const std::vector<std::string>& plan_files, const MaterialDatabase& db);

// The seed of a round's random picks: the given seed mixed with the calibrated design (its coefficients
// and their covariance), so that each round of a lab, calibrated anew, draws other fins from one seed.
std::uint64_t round_seed(std::uint64_t seed, const FinDesign& calibrated);

struct NextCandidate {
  std::string name;
  FinDesign design;
  SpeedInterval interval;
};

struct NextChoice {
  std::vector<NextCandidate> candidates;
  std::size_t optimum = 0;         // the highest predicted speed
  std::vector<std::size_t> picks;  // into candidates, in the order chosen
  std::vector<double> gain;        // per pick, the criterion's (0 for random picks)
  std::string gain_key;            // next.json's name for it: "log_det_gain", "prediction_variance_gain"
  std::vector<bool> measured;      // per candidate: swum already (not picked unless replicating)
  std::string criterion;
};

// The calibrated design in every material of the resin pair at each printable thickness (and frequency),
// named "<CODE>_<thickness>mm" (and "_<frequency>Hz" when frequencies are given); an InputError naming
// the option when the pair or a thickness cannot print or a frequency is out of range.
std::vector<NextCandidate> printable_candidates(const MaterialDatabase& db, const FinDesign& calibrated,
                                                const NextOptions& options);
// Given designs get the calibration's coefficients and uncertainty (they are predicted on its model).
std::vector<NextCandidate> given_candidates(const FinDesign& calibrated,
                                            const std::vector<FinDesign>& designs,
                                            const std::vector<std::string>& names);

// DIR/designs/<name>.json for each pick, DIR/next.json (every candidate: prediction, interval,
// sensitivity, whether and in which order it was picked, the criterion), and the picks' trial plan in DIR
// (trial_plan.h). Returns the plan.
TrialPlan write_next_fins(const NextChoice& choice, const TrialPlanDef& plan, const MaterialDatabase& db,
                          const std::string& dir);

NextChoice choose_next_fins(const MaterialDatabase& db, const FinDesign& calibrated,
                            std::vector<NextCandidate> candidates, const NextOptions& options);

}  // namespace finforge
