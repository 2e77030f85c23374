#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "core/error.h"
#include "evolve/optimizer_benchmark.h"
#include "sim/design_io.h"
#include "sim/simulation.h"

namespace finforge::cli {
namespace {

struct BenchArgs {
  double seconds = 3.0;
  bool optimizers = false;
  int seeds = 10;
  int threads = 0;
  std::string examples = "examples";
  std::string design;  // "": the paper fin
  int iterations = 0;  // > 0: the iterative step's too, with --design
  DatabaseFlags database;
};

// Evaluations per second of the paper fin (10 simulated seconds at the default step) on this thread.
double evaluations_per_second(FinDesign design, int segments, double min_seconds) {
  design.fin.segments = segments;
  const FishModel model = make_model(design);
  simulate(model);  // warm-up
  const auto start = std::chrono::steady_clock::now();
  int evaluations = 0;
  double elapsed = 0.0;
  do {
    simulate(model);
    ++evaluations;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } while (elapsed < min_seconds);
  return evaluations / elapsed;
}

double steady_cm_s(FinDesign design, int segments) {
  design.fin.segments = segments;
  const SimulationResult r = simulate(make_model(design));
  return r.valid ? r.steady_speed_m_s * 100.0 : 0.0;
}

int run_optimizer_bench(const BenchArgs& args) {
  if (args.seeds < 1 || args.seeds > 1000)
    throw InputError("--seeds: " + std::to_string(args.seeds) + " is out of range (expected 1 .. 1000)");
  BenchmarkOptions options;
  options.seeds = args.seeds;
  options.threads = args.threads;
  options.on_progress = [](const std::string& line) { std::cerr << line << "\n"; };
  const auto rows = run_optimizer_benchmark(
      standard_benchmark_problems(args.examples, load_database(args.database)), options);
  std::cout << benchmark_table(rows, options.tolerance);
  return 0;
}

// A design: the cost as the chain grows, ODE's dense step (the reference) against the chain step (and,
// with --iterations, ODE's iterative step), each with the steady speed it gives.
void print_design_table(const FinDesign& defaults, const BenchArgs& args) {
  struct Column {
    const char* name;
    ConstraintSolver solver;
    int iterations;
  };
  std::vector<Column> columns{{"dense", ConstraintSolver::kDense, 0}, {"chain", ConstraintSolver::kChain, 0}};
  if (args.iterations > 0) columns.push_back({"iterative", ConstraintSolver::kDense, args.iterations});
  std::cout << "  N   ";
  for (const Column& c : columns)
    std::cout << std::left << std::setw(24) << (std::string(c.name) + " ms, cm/s");
  std::cout << (columns.size() > 2 ? "chain, iterative vs dense\n" : "chain vs dense\n");
  for (const int segments : {6, 12, 24, 48}) {
    std::cout << "  " << std::left << std::setw(4) << segments;
    std::vector<double> speeds;
    for (const Column& c : columns) {
      FinDesign d = defaults;
      d.simulation.constraint_solver = c.solver;
      d.simulation.solver_iterations = c.iterations;
      const double rate = evaluations_per_second(d, segments, args.seconds);
      speeds.push_back(steady_cm_s(d, segments));
      std::ostringstream cell;
      cell << std::setprecision(3) << 1000.0 / rate << ", " << std::setprecision(5) << speeds.back();
      std::cout << std::setw(24) << cell.str();
    }
    for (std::size_t i = 1; i < speeds.size(); ++i)
      std::cout << (i > 1 ? ", " : "") << std::showpos << std::setprecision(3)
                << 100 * (speeds[i] / speeds[0] - 1) << std::noshowpos << " %";
    std::cout << "\n";
  }
}

int run_bench(const BenchArgs& args) {
  if (!(args.seconds > 0 && args.seconds <= 600))  // inf or nan would measure forever
    throw InputError("--seconds: " + std::to_string(args.seconds) + " is out of range (expected 0 .. 600 s)");
  if (args.iterations < 0 || args.iterations > 1000)
    throw InputError("--iterations: " + std::to_string(args.iterations) +
                     " is out of range (expected 0 .. 1000)");
  if (args.optimizers) return run_optimizer_bench(args);
  const FinDesign defaults =
      args.design.empty() ? FinDesign{} : read_design_file(args.design, load_database(args.database).get());
  std::cout << (args.design.empty() ? std::string("paper fin") : args.design) << ", "
            << defaults.simulation.duration_s
            << " s simulated at dt = " << defaults.simulation.time_step_s * 1000 << " ms, one thread\n";
  if (args.design.empty()) {
    for (const int segments : {3, 10}) {
      const double rate = evaluations_per_second(defaults, segments, args.seconds);
      std::cout << "  " << segments << " segments: " << rate << " evaluations/s (" << 1000.0 / rate
                << " ms each)\n";
    }
    return 0;
  }
  print_design_table(defaults, args);
  return 0;
}

}  // namespace

void register_bench(CLI::App& app, int& status) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* c = app.add_subcommand(
      "bench",
      "Measure simulator throughput (evaluations per second), or with --optimizers the optimisers' cost.");
  c->add_option("--seconds", args->seconds, "minimum measuring time per case, s [default 3]");
  c->add_option("--design", args->design,
                "a design: its cost and steady speed at 6, 12, 24 and 48 segments, dense and chain step");
  c->add_option(
      "--iterations", args->iterations,
      "--design: ODE's iterative step too, at this many SOR iterations (1 .. 1000) [default: not run]");
  c->add_flag("--optimizers", args->optimizers,
              "instead: simulations each optimiser needs to reach the best known fitness (docs/results.md)");
  c->add_option("--seeds", args->seeds, "--optimizers: runs per algorithm and problem [default 10]");
  c->add_option("--threads", args->threads, "--optimizers: runs in parallel [default 0: all cores]");
  c->add_option("--examples", args->examples,
                "--optimizers: the folder of the example experiments [default examples]");
  add_database_flags(*c, args->database);
  c->callback([args, &status] { status = guarded([&] { return run_bench(*args); }); });
}

}  // namespace finforge::cli
