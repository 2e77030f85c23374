// Multi-fidelity evolution (docs/shaped-fins.md, "Converged speeds"): the population is evaluated on the
// experiment's coarse chain; at the end, the most promising designs of every run are simulated again on
// finer chains, with distributed forces, until the fitness stops changing with the resolution, and only
// those converged figures are reported.
//
// Experiment file: "refine": {"top": 3, "tolerance": 0.005, "max_segments": 48}
//   top           designs per run re-simulated (the run's best coarse fitnesses, distinct genomes; NSGA-II:
//                 members of the run's first front, best first objective first); 0: off
//   tolerance     converged when two doublings of the segments in a row each move the fitness (NSGA-II:
//                 every objective) by at most this fraction
//   max_segments  the finest chain tried (<= 50); a design not converged there is reported there, flagged
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "optim/optimizer.h"

namespace finforge {

struct ExperimentDef;

struct RefinementDef {
  int top = 0;  // 0: no refinement (the coarse figures are reported, as before)
  double tolerance = 0.005;
  int max_segments = 48;
  bool enabled() const { return top > 0; }
};

struct RefinedRung {
  int segments = 0;
  Evaluation evaluation;
};

struct RefinedCandidate {
  int run = 0;                      // the experiment's run index
  int coarse_rank = 0;              // 0: the run's best on the coarse chain
  Individual coarse;                // as the evolution evaluated it
  std::vector<RefinedRung> ladder;  // the design's own segments, then doubled up to max_segments
  bool converged = false;
  int segments = 0;    // the last rung's
  Evaluation refined;  // at the last rung
  // NSGA-II: no other refined candidate of the run dominates it (a coarse front member can fall behind).
  bool on_refined_front = true;
};

// The experiment as simulated on `segments` segments with distributed forces: what a refined figure is.
ExperimentDef at_resolution(const ExperimentDef& experiment, int segments);

// The chains a design of `segments` segments climbs: segments, 2 segments, ... (the last capped at
// max_segments).
std::vector<int> refinement_ladder(int segments, int max_segments);

// Re-simulates the top designs of each run's final population (populations[i] is run run_ids[i]), rung by
// rung, each rung one parallel batch of the designs not converged yet. Deterministic whatever `threads`.
// `simulations` grows by the simulations run.
std::vector<RefinedCandidate> refine_candidates(const ExperimentDef& experiment,
                                                const std::vector<const Population*>& populations,
                                                const std::vector<int>& run_ids, int threads,
                                                long& simulations);

// The candidate of run `run` with the best refined fitness; nullptr when the run has none.
const RefinedCandidate* best_refined(const std::vector<RefinedCandidate>& candidates, int run);

// Pairs of one run's candidates whose order differs between the coarse and the refined figures.
int ranking_flips(const std::vector<RefinedCandidate>& candidates);

// results.json's "refinement": the settings, every candidate's ladder, the flips.
nlohmann::json refinement_to_json(const ExperimentDef& experiment,
                                  const std::vector<RefinedCandidate>& candidates);

}  // namespace finforge
