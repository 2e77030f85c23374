// finforge.evolve: an experiment's runs on this machine's threads, with a progress callback.
#include <pybind11/stl.h>

#include <optional>

#include "core/error.h"
#include "core/thread_pool.h"
#include "evolve/evolution_runner.h"
#include "evolve/experiment_algorithms.h"
#include "python/bindings.h"
#include "python/json_convert.h"
#include "sim/design_io.h"

namespace py = pybind11;

namespace finforge::python {
namespace {

ExperimentDef to_experiment(const py::handle& o, std::shared_ptr<const MaterialDatabase> db) {
  if (py::isinstance<py::dict>(o))
    return experiment_from_json(to_json(o, "experiment"), "experiment", std::move(db), ".");
  return read_experiment_file(to_path(o, "experiment"), std::move(db));
}

struct Overrides {
  std::optional<int> runs, generations, population, evaluations;
  std::optional<std::uint64_t> seed;
  py::object design;
};

// The CLI's `evolve` flags on top of the file, then the file's own checks (which name the field).
void apply(const Overrides& o, ExperimentDef& e) {
  if (o.runs) e.runs = *o.runs;
  apply_budget(e, {o.generations, o.population, o.evaluations}, "");
  if (o.seed) e.seed = *o.seed;
  if (!o.design.is_none()) e.design = to_design(o.design, "design", e.database.get());
  validate(e);
}

py::dict progress_dict(const EvolutionProgress& p) {
  py::dict d;
  d["evaluations_done"] = p.evaluations_done;
  d["evaluations_total"] = p.evaluations_total;
  d["generation"] = p.generation;
  d["generations_total"] = p.generations_total;
  d["elapsed_s"] = p.elapsed_s;
  d["best_speed_cm_s"] = p.best_fitness_cm_s;
  return d;
}

py::dict evolve(const py::object& experiment, const py::object& out, int threads, const py::object& progress,
                bool resume, const Overrides& overrides, std::shared_ptr<const MaterialDatabase> db) {
  ExperimentDef e = to_experiment(experiment, std::move(db));
  apply(overrides, e);
  if (threads < 0)
    throw InputError("threads: " + std::to_string(threads) + " is out of range (expected >= 0)");
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw InputError("progress: not callable (expected a function taking one dict)");
  EvolutionOptions options;
  options.out_dir = to_path(out, "out");
  options.threads = resolve_thread_count(threads);
  options.resume = resume;
  // Called between generations on this thread: Ctrl-C and the callback's own exceptions stop the run
  // there, with the last generation's checkpoint written (resume=True carries on).
  options.on_generation = [&progress](const EvolutionProgress& p) {
    with_gil([&] {
      if (!progress.is_none()) progress(progress_dict(p));
    });
  };
  EvolutionResult r;
  without_gil([&] { r = run_evolution(e, options); });
  py::dict d;
  d["best_speed_cm_s"] = r.best.best.evaluation.fitness;
  d["best_run"] = r.best.run;
  d["genes"] = from_json(genes_to_json(e, r.best.best.genes));
  d["best_design"] = py::cast(apply_genes(e, r.best.best.genes));
  py::list runs;
  for (const RunBest& b : r.runs) runs.append(b.best.evaluation.fitness);
  d["run_best_speeds_cm_s"] = runs;
  d["evaluations"] = r.evaluations;
  d["simulations"] = r.simulations;
  d["wall_s"] = r.wall_s;
  d["out"] = options.out_dir;
  return d;
}

}  // namespace

void bind_evolve(py::module_& m) {
  m.def(
      "evolve",
      [](const py::object& experiment, const py::object& out, int threads, const py::object& progress,
         bool resume, std::optional<int> runs, std::optional<int> generations, std::optional<int> population,
         std::optional<int> evaluations, std::optional<std::uint64_t> seed, const py::object& design,
         const py::object& database, const py::object& printer, const std::vector<std::string>& resins) {
        return evolve(experiment, out, threads, progress, resume,
                      Overrides{runs, generations, population, evaluations, seed, design},
                      load_database(database, printer, resins));
      },
      py::arg("experiment"), py::kw_only(), py::arg("out"), py::arg("threads") = 0,
      py::arg("progress") = py::none(), py::arg("resume") = false, py::arg("runs") = py::none(),
      py::arg("generations") = py::none(), py::arg("population") = py::none(),
      py::arg("evaluations") = py::none(), py::arg("seed") = py::none(), py::arg("design") = py::none(),
      py::arg("database") = py::none(), py::arg("printer") = py::none(),
      py::arg("resins") = std::vector<std::string>{},
      R"(Evolve fins (the CLI's `finforge evolve`): the same outputs in `out`, the same bytes for the same seed.

experiment: an experiment file's path, or a dict in its keys (relative paths from the working folder).
out: the output folder (results.json, history.csv, best_design.json, figures, checkpoint.json).
threads: 0 is every core; the results do not depend on it.
progress: called after every generation with a dict: evaluations_done, evaluations_total, generation,
    generations_total, elapsed_s, best_speed_cm_s. An exception it raises (or Ctrl-C) stops the run after
    that generation's checkpoint; resume=True carries on from it.
runs, generations, population, evaluations, seed, design: override the file's, as the CLI's flags.
Returns a dict: best_speed_cm_s, best_run, genes (gene name -> value in gene units), best_design (a
Design), run_best_speeds_cm_s, evaluations, simulations, wall_s, out.)");
}

}  // namespace finforge::python
