// What an NSGA-II evolution writes besides the history: every generation's first front and its
// hypervolume, appended as the run goes (and cut back on --resume like the history), and at the end
// the final front as JSON and as a figure.
//
// DIR/fronts.csv       generation,run,member,<genes>,<objective columns>: each generation's first front
// DIR/hypervolume.csv  generation,run,hypervolume,archive_hypervolume: against the reference point in
//                      results.json, of the population's first front (NSGA-II's truncation by crowding
//                      may lose a little of it) and of every non-dominated design evaluated so far (never
//                      less than the generation before)
// DIR/front.json       the final non-dominated front over all runs (refined experiments: the refined
//                      candidates' front on their converged chains, and the coarse one as "coarse_front")
// DIR/front.svg        the first objective against the second, coloured by material or modulus (refined:
//                      over the coarse front in grey)
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "evolve/experiment.h"
#include "evolve/refinement.h"
#include "optim/lockstep.h"

namespace finforge {

class ParetoLog {
 public:
  ParetoLog(const ExperimentDef& experiment, const std::filesystem::path& dir);
  void start();                                   // a new run: the headers
  void resume(const nlohmann::json& checkpoint);  // back to the checkpoint's sizes and reference
  void add_evaluated(int run, const std::vector<Individual>& evaluated);  // before after_generation
  void after_generation(int generation, const std::vector<LockstepRun>& runs);
  nlohmann::json checkpoint() const;
  // front.json and front.svg; the front, the reference and each run's last hypervolume into `results`.
  // A refined experiment reports the refined candidates' front (their figures on a converged chain)
  // and keeps the coarse one as "coarse_front".
  void finish(const std::vector<LockstepRun>& runs, const std::vector<RefinedCandidate>& refined,
              nlohmann::json& results) const;
  // The reference point in objective units (resolved after generation 0).
  std::vector<double> reference_in_units() const;

 private:
  const ExperimentDef& e_;
  std::filesystem::path fronts_path_, hypervolume_path_, dir_;
  std::vector<double> reference_;                 // maximised form; empty until generation 0 is done
  std::vector<std::vector<Individual>> archive_;  // per run: every non-dominated design evaluated so far
};

// Hypervolume-check helper shared with the tests: the front's hypervolume against `reference`
// (maximised form).
double front_hypervolume(const Population& population, const std::vector<double>& reference);

}  // namespace finforge
