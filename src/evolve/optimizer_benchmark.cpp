#include "evolve/optimizer_benchmark.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <sstream>

#include "core/thread_pool.h"
#include "optim/batch_evaluator.h"
#include "optim/cmaes.h"
#include "optim/lockstep.h"

namespace finforge {
namespace {

// A run of one algorithm until it reaches `target` or spends `budget` simulations; returns the
// simulations spent when it first reached the target (-1: never), and its best fitness.
std::pair<long, double> run_until(const ExperimentDef& e, double target, long budget) {
  const FinProblem problem(e);
  const std::vector<GeneBounds> bounds = problem.bounds();
  BatchEvaluator evaluator(problem, 1);
  const std::unique_ptr<Algorithm> algorithm = make_algorithm(e, 0);
  std::vector<LockstepRun> runs{{algorithm.get(), {}}};
  double best = -1e300;
  for (int gen = 0; gen <= algorithm->total_generations() && evaluator.simulations() < budget; ++gen) {
    if (step_generation(runs, gen, bounds, evaluator) == 0) break;  // CMA-ES finished early
    const Evaluation& b = runs[0].population.members[runs[0].population.best_index()].evaluation;
    if (b.valid) best = std::max(best, b.fitness);
    if (best >= target) return {evaluator.simulations(), best};
  }
  return {-1, best};
}

ExperimentDef as_cmaes(ExperimentDef e, int restarts, double tolerance_x) {
  CmaesParams p;
  p.population = default_cmaes_population(static_cast<int>(e.genes.size()));
  p.initial_step = 0.3;
  p.max_restarts = restarts;
  p.tolerance_x = tolerance_x;
  p.generations = 100000;  // the budget stops it
  e.algorithm = p;
  return e;
}

ExperimentDef as_hill_climber(ExperimentDef e, long budget) {
  HillClimberParams p;
  p.evaluations = static_cast<int>(budget);
  e.algorithm = p;
  return e;
}

ExperimentDef with_seed(ExperimentDef e, int seed) {
  e.runs = 1;
  e.seed = static_cast<std::uint64_t>(seed);
  return e;
}

}  // namespace

std::vector<BenchmarkProblem> standard_benchmark_problems(const std::string& dir,
                                                          std::shared_ptr<const MaterialDatabase> db) {
  const std::filesystem::path d(dir);
  return {{"paper modulus (1-D)", read_experiment_file((d / "paper_ga.json").string(), db)},
          {"paper morphology (2-D)", read_experiment_file((d / "paper_morphology.json").string(), db)},
          {"printable genome (material, thickness)",
           read_experiment_file((d / "printable_ga.json").string(), db)}};
}

std::vector<BenchmarkRow> run_optimizer_benchmark(const std::vector<BenchmarkProblem>& problems,
                                                  const BenchmarkOptions& options) {
  ThreadPool pool(resolve_thread_count(options.threads));
  std::vector<BenchmarkRow> rows;
  for (const BenchmarkProblem& problem : problems) {
    ExperimentDef ga = problem.experiment;
    ga.runs = 1;
    const long budget = planned_evaluations(ga);
    // The reference: converged CMA-ES runs with restarts, to the whole budget each.
    std::vector<double> reference(3);
    pool.parallel_for(reference.size(), [&](std::size_t k) {
      reference[k] =
          run_until(with_seed(as_cmaes(ga, 2, 1e-6), 1000 + static_cast<int>(k)), 1e300, budget).second;
    });
    const double best_known = *std::max_element(reference.begin(), reference.end());
    const double target = best_known * (1.0 - options.tolerance);
    if (options.on_progress) options.on_progress(problem.name + ": best known " + std::to_string(best_known));

    const std::vector<std::pair<std::string, ExperimentDef>> algorithms = {
        {"genetic (paper)", ga},
        {"hill climber", as_hill_climber(ga, budget)},
        {"CMA-ES", as_cmaes(ga, 4, 1e-11)}};
    for (const auto& [name, experiment] : algorithms) {
      BenchmarkRow row{problem.name,
                       name,
                       best_known,
                       0,
                       budget,
                       options.seeds,
                       0,
                       -1,
                       std::vector<long>(options.seeds, -1)};
      std::vector<double> bests(options.seeds);
      pool.parallel_for(static_cast<std::size_t>(options.seeds), [&](std::size_t s) {
        const auto [sims, best] = run_until(with_seed(experiment, static_cast<int>(s) + 1), target, budget);
        row.simulations[s] = sims;
        bests[s] = best;
      });
      row.best_found_cm_s = *std::max_element(bests.begin(), bests.end());
      std::vector<long> sorted;
      for (const long s : row.simulations) {
        sorted.push_back(s < 0 ? budget + 1 : s);
        row.reached += s >= 0 ? 1 : 0;
      }
      std::sort(sorted.begin(), sorted.end());
      const long median = sorted.size() % 2 == 1
                              ? sorted[sorted.size() / 2]
                              : (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]) / 2;
      row.median_simulations = median > budget ? -1 : median;
      rows.push_back(row);
      if (options.on_progress)
        options.on_progress("  " + name + ": median " + std::to_string(row.median_simulations));
    }
  }
  return rows;
}

std::string benchmark_table(const std::vector<BenchmarkRow>& rows, double tolerance) {
  std::ostringstream out;
  out << "| problem | best known, cm/s | algorithm | median simulations to within " << tolerance * 100
      << " % | runs that reached it | best of its runs, cm/s | budget per run "
         "|\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    out << "| " << r.problem << " | " << std::fixed;
    out.precision(4);
    out << r.best_known_cm_s << " | " << r.algorithm << " | ";
    if (r.median_simulations >= 0)
      out << r.median_simulations;
    else
      out << "not reached by half";
    out << " | " << r.reached << "/" << r.seeds << " | " << r.best_found_cm_s << " | " << r.budget << " |\n";
  }
  return out.str();
}

}  // namespace finforge
