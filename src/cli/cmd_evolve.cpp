#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/cli_common.h"
#include "cli/cluster_link.h"
#include "cli/commands.h"
#include "core/error.h"
#include "core/thread_pool.h"
#include "evolve/evolution_runner.h"
#include "evolve/experiment_algorithms.h"
#include "evolve/run_merge.h"
#include "sim/design_io.h"

namespace finforge::cli {
namespace {

struct EvolveArgs {
  std::string experiment_file, out_dir, design_file;
  std::optional<int> runs, generations, population, evaluations;
  int threads = 0;
  int array_task = 0, array_tasks = 1;
  std::string seed;
  bool resume = false, quiet = false, overwrite = false;
  DatabaseFlags database;
};

void print_progress(const EvolutionProgress& p, bool terminal) {
  const double rate = p.elapsed_s > 0 ? p.evaluations_done / p.elapsed_s : 0.0;
  const double left = rate > 0 ? (p.evaluations_total - p.evaluations_done) / rate : 0.0;
  if (terminal) {
    const int width = 30;
    const int filled = static_cast<int>(width * p.evaluations_done / std::max(1L, p.evaluations_total));
    std::fprintf(stderr, "\r[%s%s] %ld/%ld evaluations  %.0f eval/s  %.0f s left  best %.3f cm/s ",
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(),
                 p.evaluations_done, p.evaluations_total, rate, left, p.best_fitness_cm_s);
    if (p.generation == p.generations_total) std::fprintf(stderr, "\n");
  } else {
    std::fprintf(stderr, "generation %d/%d: %ld/%ld evaluations, %.0f eval/s, %.0f s left, best %.4f cm/s\n",
                 p.generation, p.generations_total, p.evaluations_done, p.evaluations_total, rate, left,
                 p.best_fitness_cm_s);
  }
}

// "2 threads", or "3 MPI ranks" under mpirun.
std::string where(int threads) {
  return cluster_ranks() > 1 ? std::to_string(cluster_ranks()) + " MPI ranks"
                             : std::to_string(threads) + " threads";
}

// What the converged chains changed: the best's coarse and converged figures, designs that did not
// converge, and how often the coarse ranking was wrong (docs/shaped-fins.md, "Converged speeds").
void print_refinement(const ExperimentDef& e, const EvolutionResult& r) {
  const RefinedCandidate* best = best_refined(r.refined, r.best.run);
  if (best == nullptr) return;
  int unconverged = 0;
  for (const RefinedCandidate& c : r.refined) unconverged += c.converged ? 0 : 1;
  std::cout << std::setprecision(4) << "refined: " << r.refined.size() << " designs (" << e.refine.top
            << " a run) re-simulated on 2x, 4x, ... the segments with distributed forces until two doublings "
               "in a row "
            << "each move them by at most " << e.refine.tolerance * 100 << " %; the best swims "
            << best->refined.fitness << " cm/s at " << best->segments << " segments ("
            << best->coarse.evaluation.fitness << " on " << e.design.fin.segments << "; coarse rank "
            << best->coarse_rank + 1 << " of its run)";
  const int flips = ranking_flips(r.refined);
  std::cout << "; " << flips << (flips == 1 ? " pair" : " pairs") << " ranked otherwise than coarse";
  if (unconverged > 0)
    std::cout << "; " << unconverged << " not converged at " << e.refine.max_segments << " segments";
  std::cout << std::setprecision(6) << "\n";
}

int run_evolve(const EvolveArgs& a) {
  ExperimentDef e = read_experiment_file(a.experiment_file, load_database(a.database));
  // A flag given is used as given (0 or -1 included), and validate() names it when out of range.
  if (a.runs) e.runs = *a.runs;
  apply_budget(e, {a.generations, a.population, a.evaluations}, "--");
  if (!a.seed.empty()) {
    std::uint64_t seed = 0;
    const auto [end, ec] = std::from_chars(a.seed.data(), a.seed.data() + a.seed.size(), seed);
    if (ec != std::errc() || end != a.seed.data() + a.seed.size())
      throw InputError("--seed: '" + a.seed +
                       "' is not a seed (expected a whole number 0 .. 18446744073709551615)");
    e.seed = seed;
  }
  if (!a.design_file.empty()) e.design = read_design_file(a.design_file, e.database.get());
  validate(e);
  if (a.threads < 0)
    throw InputError("--threads: " + std::to_string(a.threads) + " is out of range (expected >= 0)");
  EvolutionOptions options;
  options.out_dir = a.out_dir;
  options.threads = resolve_thread_count(a.threads);
  options.resume = a.resume;
  options.overwrite = a.overwrite;
  if (a.resume && a.overwrite) throw InputError("--overwrite: given with --resume (expected one)");
  options.make_backend = cluster_backend();
  options.array_task = a.array_task;
  options.array_tasks = a.array_tasks;
  const bool terminal = ::isatty(STDERR_FILENO) != 0;
  if (!a.quiet)
    options.on_generation = [terminal](const EvolutionProgress& p) { print_progress(p, terminal); };
  if (!a.quiet)
    std::cerr << "planned: " << planned_evaluations(e) << " evaluations (" << e.runs << " runs), on "
              << where(options.threads) << "\n";
  const EvolutionResult r = run_evolution(e, options);
  std::cout << "best: " << r.best.best.evaluation.fitness << " cm/s (run " << r.best.run << ") with";
  for (std::size_t i = 0; i < e.genes.size(); ++i)
    std::cout << ' ' << e.genes[i].name << " = " << r.best.best.genes[i];
  const FinDesign best = apply_genes(e, r.best.best.genes);
  if (e.printable) std::cout << " (" << best.fin.material.code << ")";
  std::cout << "\n";
  if (e.refine.enabled()) print_refinement(e, r);
  std::cout << r.evaluations << " evaluations (" << r.simulations << " simulated) in " << r.wall_s << " s on "
            << where(options.threads) << ": " << r.simulations / std::max(1e-9, r.wall_s)
            << " simulations/s\n";
  std::cout << "wrote " << a.out_dir
            << "/{results.json,history.csv,best_design.json,convergence.svg,landscape_*.svg}\n";
  return 0;
}

}  // namespace

void register_evolve(CLI::App& app, int& status) {
  auto a = std::make_shared<EvolveArgs>();
  CLI::App* c = app.add_subcommand(
      "evolve",
      "Evolve fins: the paper's hill climber or GA, CMA-ES or NSGA-II, in parallel (or under mpirun).");
  c->add_option("experiment", a->experiment_file, "experiment file (JSON), e.g. examples/quick.json")
      ->required();
  c->add_option("--out", a->out_dir, "output folder")->required();
  c->add_option("--design", a->design_file,
                "base design file, replacing the experiment's (e.g. a trials calibrated.json)");
  c->add_option("--runs", a->runs, "independent replicate runs [default: the file's]");
  c->add_option("--generations", a->generations,
                "generations after the initial population [default: the file's]");
  c->add_option("--population", a->population, "population size [default: the file's]");
  c->add_option("--evaluations", a->evaluations, "hill climber: evaluations per run [default: the file's]");
  c->add_option("--seed", a->seed, "experiment seed; each run's seed derives from it [default: the file's]");
  c->add_option("--threads", a->threads, "worker threads [default: all cores]");
  c->add_flag("--resume", a->resume, "carry on from DIR/checkpoint.json");
  c->add_flag("--overwrite", a->overwrite, "start again in a folder that holds an earlier evolution");
  add_database_flags(*c, a->database);
  c->add_flag("--quiet", a->quiet, "no progress on stderr");
  c->add_option("--array-task", a->array_task,
                "job-array task I of --array-tasks: runs I, I + N, ... ($SLURM_ARRAY_TASK_ID) [default 0]");
  c->add_option("--array-tasks", a->array_tasks, "job-array size N ($SLURM_ARRAY_TASK_COUNT) [default 1]");
  c->callback([a, &status] { status = guarded([&] { return run_evolve(*a); }); });
}

void register_merge(CLI::App& app, int& status) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto database = std::make_shared<DatabaseFlags>();
  CLI::App* c = app.add_subcommand(
      "merge", "Merge a job array's evolve folders into the folder one whole run writes (the same bytes).");
  c->add_option("tasks", *dirs, "the tasks' --out folders")->required();
  c->add_option("--out", *out, "output folder")->required();
  add_database_flags(*c, *database);
  c->callback([dirs, out, database, &status] {
    status = guarded([&] {
      merge_array_runs(*dirs, *out, load_database(*database));
      std::cout << "merged " << dirs->size() << " task folders into " << *out << "\n";
      return 0;
    });
  });
}

}  // namespace finforge::cli
