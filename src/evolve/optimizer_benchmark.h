// The optimiser benchmark: how many simulations each algorithm needs to come within a tolerance of
// the best known fitness, on the paper's problems, over several seeds. Counts, not seconds, so the
// figures do not depend on the machine.
//
// Protocol, per problem (an experiment file: its genes, design and GA settings):
// - the best known fitness is the best of reference CMA-ES runs (IPOP, 2 restarts, 3 seeds, spread
//   tolerance 1e-6 of each range, the GA's budget each); the table also shows the best any benchmark
//   run found, which a run stopped at the target cannot exceed by much;
// - each algorithm runs `seeds` independent runs with the GA's evaluation budget; a run stops at the
//   first generation whose best is within `tolerance` of the reference (or at the budget);
// - the simulations of a run are its distinct simulations (a per-run cache, as in an evolution), whole
//   generations counted, since a lock-step run spends them;
// - the GA uses the file's settings; the hill climber the genes' mutation variances as its step
//   variances; CMA-ES its defaults (population 4 + 3 ln n, sigma0 0.3 of the range) with up to 4 IPOP
//   restarts.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "evolve/experiment.h"

namespace finforge {

struct BenchmarkProblem {
  std::string name;  // "paper modulus (1-D)"
  ExperimentDef experiment;
};

struct BenchmarkRow {
  std::string problem, algorithm;
  double best_known_cm_s = 0;
  double best_found_cm_s = 0;     // the best of this algorithm's runs (they stop at the target)
  long budget = 0;                // simulations allowed per run
  int seeds = 0, reached = 0;     // runs, and runs that came within the tolerance
  long median_simulations = -1;   // over all runs (a run that did not reach counts as above the budget);
                                  // -1 when half or more did not reach
  std::vector<long> simulations;  // per run; -1: not reached
};

struct BenchmarkOptions {
  int seeds = 10;
  double tolerance = 0.005;  // relative to the best known fitness
  int threads = 0;           // runs in parallel; 0: all cores
  std::function<void(const std::string&)> on_progress;
};

// The three problems of docs/results.md's table, read from `examples_dir`: paper_ga.json,
// paper_morphology.json and printable_ga.json.
std::vector<BenchmarkProblem> standard_benchmark_problems(const std::string& examples_dir,
                                                          std::shared_ptr<const MaterialDatabase> database);

std::vector<BenchmarkRow> run_optimizer_benchmark(const std::vector<BenchmarkProblem>& problems,
                                                  const BenchmarkOptions& options);

// A Markdown table of the rows.
std::string benchmark_table(const std::vector<BenchmarkRow>& rows, double tolerance);

}  // namespace finforge
