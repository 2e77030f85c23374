#include "evolve/evolution_runner.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

#include "core/json_reader.h"
#include "core/output_lock.h"
#include "evolve/evolution_figures.h"
#include "evolve/experiment_algorithms.h"
#include "evolve/pareto_outputs.h"
#include "optim/batch_evaluator.h"
#include "optim/lockstep.h"
#include "sim/design_io.h"

namespace finforge {
namespace {

namespace fs = std::filesystem;
constexpr const char* kCheckpointFormat = "finforge-evolution-checkpoint-1";
// No robotic fish swims 100 m/s, and no objective (a power in W, a torque in N m) reaches 1e6: a
// checkpoint with such a value was not written by a run.
constexpr double kMaxFitness = 1e4;

// The replicate runs: their algorithms (owned here) and the lock-step views of them.
struct Runs {
  std::vector<std::unique_ptr<Algorithm>> algorithms;
  std::vector<LockstepRun> lockstep;
  std::vector<int> ids;  // each run's index in the experiment (a job-array task runs a subset)
};

// Objectives and the strategy only where an algorithm has them, so GA and hill-climber checkpoints
// keep their form.
nlohmann::json population_to_json(const Population& p) {
  nlohmann::json members = nlohmann::json::array();
  for (const auto& m : p.members) {
    nlohmann::json j = {{"genes", m.genes}, {"fitness", m.evaluation.fitness}, {"valid", m.evaluation.valid}};
    if (!m.evaluation.objectives.empty()) j["objectives"] = m.evaluation.objectives;
    members.push_back(j);
  }
  nlohmann::json out = {{"generation", p.generation}, {"members", members}};
  if (!p.strategy.empty()) out["strategy"] = p.strategy;
  return out;
}

Population population_from_json(const nlohmann::json& j) {
  Population p;
  p.generation = j.at("generation").get<int>();
  for (const auto& m : j.at("members"))
    p.members.push_back({m.at("genes").get<Genes>(),
                         {m.at("fitness").get<double>(), m.at("valid").get<bool>(),
                          m.value("objectives", std::vector<double>{})}});
  p.strategy = j.value("strategy", std::vector<double>{});
  return p;
}

// The problem says how many objectives it has; the runner does not ask which algorithm runs.
bool multi_objective(const ExperimentDef& e) {
  return FinProblem(e).objective_count() > 1;
}

std::string history_header(const ExperimentDef& e) {
  std::string h = "run,generation,individual";
  for (const auto& g : e.genes) h += "," + g.name;
  if (!multi_objective(e)) return h + ",fitness_cm_s,valid\n";
  for (const auto kind : e.objectives) h += "," + objective_info(kind).column;
  return h + ",valid\n";
}

void append_history(std::ostream& out, const ExperimentDef& e, int run, int generation,
                    const std::vector<Individual>& evaluated) {
  for (std::size_t i = 0; i < evaluated.size(); ++i) {
    const Evaluation& ev = evaluated[i].evaluation;
    out << run << ',' << generation << ',' << i;
    for (const double g : evaluated[i].genes) out << ',' << g;
    if (!multi_objective(e)) {
      out << ',';
      if (ev.valid) out << ev.fitness;
    } else {
      const std::vector<double> values = objectives_in_units(e, ev);
      for (std::size_t k = 0; k < e.objectives.size(); ++k) {
        out << ',';
        if (ev.valid) out << values[k];
      }
    }
    out << ',' << (ev.valid ? 1 : 0) << '\n';
  }
}

// Runs task, task + tasks, task + 2 tasks, ... of the experiment (all of them for one task).
Runs make_runs(const ExperimentDef& e, int task, int tasks) {
  Runs runs;
  for (int r = task; r < e.runs; r += tasks) {
    runs.algorithms.push_back(make_algorithm(e, r));
    runs.lockstep.push_back({runs.algorithms.back().get(), {}});
    runs.ids.push_back(r);
  }
  return runs;
}

// What no run of this experiment could have written: a generation past its last, populations of another
// generation, more evaluations than its generations hold, or fitnesses no fish swims.
void check_checkpoint_counts(const nlohmann::json& cp, const ExperimentDef& e, const Runs& runs,
                             const std::string& source) {
  const auto corrupt = [&](const std::string& what) {
    return InputError(source + ": " + what +
                      " (no run of this experiment writes that: delete it to start again)");
  };
  const long generation = cp.at("generation").get<long>();
  const int total = runs.algorithms.front()->total_generations();
  if (generation > total)
    throw corrupt("generation " + std::to_string(generation) + " of " + std::to_string(total));
  for (const auto& run : cp.at("runs")) {
    const auto& pop = run.at("population");
    if (pop.at("generation").get<long>() != generation)
      throw corrupt("a run's population is of another generation");
    for (const auto& m : pop.at("members")) {
      const double f = m.at("fitness").get<double>();
      if (m.at("valid").get<bool>() && !(std::isfinite(f) && std::abs(f) <= kMaxFitness))
        throw corrupt("a fitness of " + std::to_string(f));
      for (const auto& o : m.value("objectives", nlohmann::json::array()))
        if (!(std::isfinite(o.get<double>()) && std::abs(o.get<double>()) <= kMaxFitness))
          throw corrupt("an objective of " + std::to_string(o.get<double>()));
    }
  }
  // No more than the whole experiment plans (CMA-ES restarts double the population each time).
  const long most = most_evaluations(e);
  if (cp.at("evaluations").get<long>() > most)
    throw corrupt(std::to_string(cp.at("evaluations").get<long>()) + " evaluations (expected at most " +
                  std::to_string(most) + ", all the experiment plans)");
}

// Restores every run from the checkpoint and cuts the history back to it. Returns the next generation.
int resume_from(const fs::path& checkpoint_path, const fs::path& history_path, const ExperimentDef& e,
                Runs& runs, long& evaluations) {
  const nlohmann::json cp = read_json_file(checkpoint_path.string());
  validate_checkpoint(cp, e, checkpoint_path.string(), runs.ids.size());
  check_checkpoint_counts(cp, e, runs, checkpoint_path.string());
  evaluations = cp.at("evaluations").get<long>();
  for (std::size_t r = 0; r < runs.ids.size(); ++r) {
    runs.algorithms[r]->engine().set_state(cp.at("runs")[r].at("engine").get<std::string>());
    runs.lockstep[r].population = population_from_json(cp.at("runs")[r].at("population"));
  }
  // Rows written after the checkpoint belong to a generation that never completed.
  const auto history_bytes = cp.at("history_bytes").get<std::uintmax_t>();
  std::error_code ec;
  if (fs::file_size(history_path, ec) < history_bytes || ec)
    throw InputError(history_path.string() + ": shorter than its checkpoint says (" +
                     std::to_string(history_bytes) +
                     " bytes; the folder is corrupt: start again in a new one)");
  fs::resize_file(history_path, history_bytes);
  return cp.at("generation").get<int>() + 1;
}

void write_checkpoint(const fs::path& path, const nlohmann::json& experiment_json, int generation,
                      long evaluations, const fs::path& history_path, const Runs& runs,
                      const ParetoLog* pareto) {
  nlohmann::json cp = {{"format", kCheckpointFormat},
                       {"experiment", experiment_json},
                       {"generation", generation},
                       {"evaluations", evaluations},
                       {"history_bytes", fs::file_size(history_path)},
                       {"runs", nlohmann::json::array()}};
  for (std::size_t r = 0; r < runs.lockstep.size(); ++r)
    cp["runs"].push_back({{"engine", runs.algorithms[r]->engine().state()},
                          {"population", population_to_json(runs.lockstep[r].population)}});
  if (pareto != nullptr) cp["pareto"] = pareto->checkpoint();
  write_file_atomically(path.string(), cp.dump());
}

double best_fitness_so_far(const Runs& runs) {
  double best = 0;
  for (const auto& run : runs.lockstep) {
    const auto& b = run.population.members[run.population.best_index()].evaluation;
    if (b.valid) best = std::max(best, b.fitness);
  }
  return best;
}

EvolutionResult collect_result(const ExperimentDef& e, const Runs& runs, long evaluations, long simulations) {
  EvolutionResult result;
  result.completed = true;
  result.evaluations = evaluations;
  result.simulations = simulations;
  for (std::size_t i = 0; i < runs.ids.size(); ++i) {
    const Population& p = runs.lockstep[i].population;
    result.runs.push_back({runs.ids[i], derive_run_seed(e.seed, runs.ids[i]), p.members[p.best_index()]});
    if (i == 0 || better(result.runs[i].best.evaluation, result.best.best.evaluation))
      result.best = result.runs[i];
  }
  return result;
}

// Multi-fidelity: each run's best designs re-simulated until converged in N; the runs' and the overall best
// become the best converged figures (the coarse ones stay in results.json's "refinement").
void refine_result(const ExperimentDef& e, const Runs& runs, int threads, EvolutionResult& result) {
  std::vector<const Population*> populations;
  for (const auto& run : runs.lockstep) populations.push_back(&run.population);
  result.refined = refine_candidates(e, populations, runs.ids, threads, result.simulations);
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    const RefinedCandidate* c = best_refined(result.refined, result.runs[i].run);
    if (c != nullptr) result.runs[i].best = {c->coarse.genes, c->refined};
    if (i == 0 || better(result.runs[i].best.evaluation, result.best.best.evaluation))
      result.best = result.runs[i];
  }
}

// The chain a run's reported best was simulated on (the experiment's own unless refined).
int reported_segments(const ExperimentDef& e, const EvolutionResult& result, int run) {
  const RefinedCandidate* c = best_refined(result.refined, run);
  return c != nullptr ? c->segments : e.design.fin.segments;
}

// The experiment a run's reported best stands for: refined, on its converged chain.
ExperimentDef as_reported(const ExperimentDef& e, const EvolutionResult& result, int run) {
  return e.refine.enabled() ? at_resolution(e, reported_segments(e, result, run)) : e;
}

void write_results(const ExperimentDef& e, const nlohmann::json& experiment_json,
                   const EvolutionResult& result, const Runs& runs, const ParetoLog* pareto,
                   const fs::path& dir, const nlohmann::json& array) {
  nlohmann::json out = {{"experiment", experiment_json},
                        {"evaluations", result.evaluations},
                        {"runs", nlohmann::json::array()}};
  const std::vector<GeneBounds> bounds = FinProblem(e).bounds();
  if (!array.is_null()) out["array_task"] = array;
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    const RunBest& run = result.runs[i];
    out["runs"].push_back({{"run", run.run},
                           {"seed", run.seed},
                           {"best_fitness_cm_s", run.best.evaluation.fitness},
                           {"best_valid", run.best.evaluation.valid},
                           {"best_genes", genes_to_json(e, run.best.genes)}});
    const nlohmann::json state = algorithm_run_state(e, runs.lockstep[i].population, bounds);
    if (!state.is_null()) out["runs"].back().update(state);
    if (e.refine.enabled()) out["runs"].back()["best_segments"] = reported_segments(e, result, run.run);
  }
  if (pareto != nullptr) pareto->finish(runs.lockstep, result.refined, out);
  const ExperimentDef reported = as_reported(e, result, result.best.run);
  out["best"] = best_entry(reported, result.best.run, result.best.best);
  if (e.refine.enabled()) {
    out["best"]["segments"] = reported.design.fin.segments;
    out["refinement"] = refinement_to_json(e, result.refined);
  }
  write_file_atomically((dir / "results.json").string(), out.dump(2) + "\n");
  write_best_design(reported, result.best.run, result.best.best.genes, dir.string());
}

bool numbers(const nlohmann::json& list) {
  return list.is_array() &&
         std::all_of(list.begin(), list.end(), [](const auto& v) { return v.is_number(); });
}

// The algorithm's own state in a population (CMA-ES: its strategy must decode).
template <typename Corrupt>
void check_strategy(const nlohmann::json& pop, const ExperimentDef& e, const Corrupt& corrupt) {
  try {
    check_algorithm_state(e, pop, FinProblem(e).bounds());
  } catch (const std::invalid_argument& err) {
    throw corrupt(err.what());
  }
}

}  // namespace

nlohmann::json best_entry(const ExperimentDef& e, int run, const Individual& best) {
  const FinDesign d = apply_genes(e, best.genes);
  return {{"run", run},
          {"fitness_cm_s", best.evaluation.fitness},
          {"genes", genes_to_json(e, best.genes)},
          {"fin_stiffness_n_m", fin_stiffness(d.fin)},
          {"height_cm", d.fin.height_m * 100.0}};
}

void write_best_design(const ExperimentDef& e, int run, const Genes& genes, const std::string& dir) {
  FinDesign described = apply_genes(e, genes);
  described.description = "Best fin of " +
                          (e.description.empty() ? std::string("an evolution") : e.description) + " (run " +
                          std::to_string(run) + ")";
  write_design_file((fs::path(dir) / "best_design.json").string(), described);
}

void validate_checkpoint(const nlohmann::json& cp, const ExperimentDef& e, const std::string& source,
                         std::size_t expected_runs) {
  if (expected_runs == 0) expected_runs = static_cast<std::size_t>(e.runs);
  const auto corrupt = [&](const std::string& what) {
    return InputError(source + ": " + what + " (the checkpoint is corrupt: delete it to start again)");
  };
  if (!cp.is_object() || cp.value("format", "") != kCheckpointFormat)
    throw InputError(source + ": not a finforge evolution checkpoint");
  if (!cp.contains("experiment") || cp["experiment"] != experiment_to_json(e))
    throw InputError(
        source + ": written for a different experiment (expected the same file and flags as the first run)");
  for (const char* key : {"generation", "evaluations", "history_bytes"})
    if (!cp.contains(key) || !cp[key].is_number_unsigned())
      throw corrupt(std::string(key) + " is not a count");
  const auto& runs = cp.value("runs", nlohmann::json());
  if (!runs.is_array() || runs.size() != expected_runs)
    throw corrupt("runs: " + std::to_string(runs.is_array() ? runs.size() : 0) + " entries (expected " +
                  std::to_string(expected_runs) + ")");
  if (multi_objective(e)) {  // the front files' sizes and the reference point
    const auto& p = cp.value("pareto", nlohmann::json());
    if (!p.is_object() || !p.value("fronts_bytes", nlohmann::json()).is_number_unsigned() ||
        !p.value("archive", nlohmann::json()).is_array() ||
        !p.value("hypervolume_bytes", nlohmann::json()).is_number_unsigned() ||
        !numbers(p.value("reference", nlohmann::json())) || p["reference"].size() != e.objectives.size())
      throw corrupt("pareto: no front sizes or reference point");
  }
  for (const auto& run : runs) {
    if (!run.is_object() || !run.contains("engine") || !run["engine"].is_string())
      throw corrupt("a run has no engine");
    SeededEngine probe(0);
    try {
      probe.set_state(run["engine"].get<std::string>());
    } catch (const std::invalid_argument&) {
      throw corrupt("a run's engine state is malformed");
    }
    const auto& pop = run.value("population", nlohmann::json());
    if (!pop.is_object() || !pop.value("generation", nlohmann::json()).is_number_integer())
      throw corrupt("a run has no population");
    const auto& members = pop.value("members", nlohmann::json());
    if (!members.is_array() || members.empty()) throw corrupt("a run's population is empty");
    for (const auto& m : members) {
      const auto& genes = m.is_object() ? m.value("genes", nlohmann::json()) : nlohmann::json();
      if (!genes.is_array() || genes.size() != e.genes.size() ||
          !std::all_of(genes.begin(), genes.end(), [](const auto& g) { return g.is_number(); }))
        throw corrupt("a member has not " + std::to_string(e.genes.size()) + " numeric genes");
      if (!m.value("fitness", nlohmann::json()).is_number() ||
          !m.value("valid", nlohmann::json()).is_boolean())
        throw corrupt("a member has no fitness");
      const auto& objectives = m.value("objectives", nlohmann::json::array());
      const bool valid = m.value("valid", false);
      if (!numbers(objectives) || (multi_objective(e) && valid && objectives.size() != e.objectives.size()))
        throw corrupt("a member has not " + std::to_string(e.objectives.size()) + " numeric objectives");
    }
    check_strategy(pop, e, corrupt);
  }
}

nlohmann::json genes_to_json(const ExperimentDef& e, const Genes& genes) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < e.genes.size(); ++i) j[e.genes[i].name] = genes[i];
  return j;
}

namespace {

// Every run has finished early (a CMA-ES out of restarts proposes nothing): the generations left would
// only count up and rewrite the checkpoint (100 000 of them took 77 s for 900 simulations), so the loop
// jumps to the last one, with the populations and checkpoint those generations would have left.
void skip_to_last_generation(Runs& runs, int& generation, int total_generations) {
  for (LockstepRun& run : runs.lockstep) run.population.generation += total_generations - generation;
  generation = total_generations;
}

// A fresh start (the history's header, no checkpoint) or the checkpoint's state; the next generation.
int start_or_resume(const ExperimentDef& e, const EvolutionOptions& options, const fs::path& dir, Runs& runs,
                    ParetoLog* pareto, long& evaluations) {
  const fs::path history_path = dir / "history.csv", checkpoint_path = dir / "checkpoint.json";
  for (const fs::path& appended : {history_path, dir / "fronts.csv", dir / "hypervolume.csv"})
    refuse_symlink(appended.string(), "--out");
  if (!(options.resume && fs::exists(checkpoint_path))) {
    write_file_atomically(history_path.string(), history_header(e));
    if (pareto) pareto->start();
    std::error_code ignored;
    fs::remove(checkpoint_path, ignored);
    return 0;
  }
  try {
    const int next = resume_from(checkpoint_path, history_path, e, runs, evaluations);
    if (pareto) pareto->resume(read_json_file(checkpoint_path.string()));
    return next;
  } catch (const nlohmann::json::exception&) {  // a field of the wrong type deep inside: one clean line
    throw InputError(checkpoint_path.string() +
                     ": a field has the wrong type (the checkpoint is corrupt: delete it to start again)");
  }
}

}  // namespace

EvolutionResult run_evolution(const ExperimentDef& e, const EvolutionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const OutputFolderLock lock(options.out_dir, "--out");
  const fs::path dir(options.out_dir);
  const fs::path history_path = dir / "history.csv", checkpoint_path = dir / "checkpoint.json";
  if (!options.resume && !options.overwrite &&
      (fs::exists(checkpoint_path) || fs::exists(dir / "results.json")))
    throw InputError("--out: '" + options.out_dir +
                     "' holds an earlier evolution (expected a new folder, --resume to carry it on, or "
                     "--overwrite to start again)");
  const FinProblem problem(e);
  const std::vector<GeneBounds> bounds = problem.bounds();
  BatchEvaluator evaluator = options.make_backend ? BatchEvaluator(problem, options.make_backend(e, problem))
                                                  : BatchEvaluator(problem, options.threads);
  if (options.array_tasks < 1 || options.array_task < 0 || options.array_task >= options.array_tasks ||
      options.array_tasks > e.runs)
    throw InputError("--array-task: " + std::to_string(options.array_task) + " of " +
                     std::to_string(options.array_tasks) +
                     " tasks is out of range (expected 0 .. tasks - 1, and " +
                     "at most as many tasks as runs, " + std::to_string(e.runs) + ")");
  if (options.array_tasks > 1 && multi_objective(e))
    throw InputError("--array-tasks: nsga2 writes fronts over all runs (expected one task, or MPI)");
  Runs runs = make_runs(e, options.array_task, options.array_tasks);
  const nlohmann::json array =
      options.array_tasks > 1
          ? nlohmann::json{{"task", options.array_task}, {"tasks", options.array_tasks}, {"runs", runs.ids}}
          : nlohmann::json();
  const int total_generations = runs.algorithms.front()->total_generations();
  long evaluations = 0;

  const nlohmann::json experiment_json = experiment_to_json(e);
  std::unique_ptr<ParetoLog> pareto;
  if (multi_objective(e)) pareto = std::make_unique<ParetoLog>(e, dir);
  const int next_generation = start_or_resume(e, options, dir, runs, pareto.get(), evaluations);

  std::ofstream history(history_path, std::ios::app | std::ios::binary);
  history << std::setprecision(17);
  EvolutionProgress progress;
  progress.evaluations_total = planned_evaluations(e) / e.runs * static_cast<long>(runs.ids.size());
  progress.generations_total = total_generations;

  for (int gen = next_generation; gen <= total_generations; ++gen) {
    const std::size_t batch = step_generation(runs.lockstep, gen, bounds, evaluator,
                                              [&](int run, const std::vector<Individual>& evaluated) {
                                                append_history(history, e, runs.ids[run], gen, evaluated);
                                                if (pareto) pareto->add_evaluated(run, evaluated);
                                              });
    evaluations += static_cast<long>(batch);
    if (batch == 0) skip_to_last_generation(runs, gen, total_generations);
    history.flush();
    if (!history) throw std::runtime_error(history_path.string() + ": write failed");
    if (pareto) pareto->after_generation(gen, runs.lockstep);
    write_checkpoint(checkpoint_path, experiment_json, gen, evaluations, history_path, runs, pareto.get());

    progress.evaluations_done = evaluations;
    progress.generation = gen;
    progress.elapsed_s = elapsed_s();
    progress.best_fitness_cm_s = best_fitness_so_far(runs);
    if (options.on_generation) options.on_generation(progress);
    if (options.stop_after && options.stop_after(gen)) return {};
  }
  history.close();

  EvolutionResult result = collect_result(e, runs, evaluations, evaluator.simulations());
  if (e.refine.enabled()) refine_result(e, runs, options.threads, result);
  result.wall_s = elapsed_s();
  write_results(e, experiment_json, result, runs, pareto.get(), dir, array);
  write_evolution_figures(e, history_path.string(), options.out_dir);
  return result;
}

}  // namespace finforge
