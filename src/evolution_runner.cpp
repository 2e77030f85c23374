#include "evolution_runner.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

#include "batch_evaluator.h"
#include "design_io.h"
#include "evolution_figures.h"
#include "json_reader.h"

namespace finforge {
namespace {

namespace fs = std::filesystem;
constexpr const char* kCheckpointFormat = "finforge-evolution-checkpoint-1";

struct RunState {
  std::unique_ptr<Algorithm> algorithm;
  Population population;
};

nlohmann::json population_to_json(const Population& p) {
  nlohmann::json members = nlohmann::json::array();
  for (const auto& m : p.members)
    members.push_back({{"genes", m.genes}, {"fitness", m.evaluation.fitness}, {"valid", m.evaluation.valid}});
  return {{"generation", p.generation}, {"members", members}};
}

Population population_from_json(const nlohmann::json& j) {
  Population p;
  p.generation = j.at("generation").get<int>();
  for (const auto& m : j.at("members"))
    p.members.push_back(
        {m.at("genes").get<Genes>(), {m.at("fitness").get<double>(), m.at("valid").get<bool>()}});
  return p;
}

std::string history_header(const ExperimentDef& e) {
  std::string h = "run,generation,individual";
  for (const auto& g : e.genes) h += "," + g.name;
  return h + ",fitness_cm_s,valid\n";
}

void append_history(std::ostream& out, int run, int generation, const std::vector<Individual>& evaluated) {
  for (std::size_t i = 0; i < evaluated.size(); ++i) {
    out << run << ',' << generation << ',' << i;
    for (const double g : evaluated[i].genes) out << ',' << g;
    out << ',';
    if (evaluated[i].evaluation.valid) out << evaluated[i].evaluation.fitness;
    out << ',' << (evaluated[i].evaluation.valid ? 1 : 0) << '\n';
  }
}

}  // namespace

nlohmann::json genes_to_json(const ExperimentDef& e, const Genes& genes) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < e.genes.size(); ++i) j[e.genes[i].name] = genes[i];
  return j;
}

EvolutionResult run_evolution(const ExperimentDef& e, const EvolutionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  fs::create_directories(options.out_dir);
  const fs::path dir(options.out_dir);
  const fs::path history_path = dir / "history.csv", checkpoint_path = dir / "checkpoint.json";
  const FinProblem problem(e);
  const std::vector<GeneBounds> bounds = problem.bounds();
  BatchEvaluator evaluator(problem, options.threads);

  std::vector<RunState> runs(e.runs);
  for (int r = 0; r < e.runs; ++r) runs[r].algorithm = make_algorithm(e, r);
  const int total_generations = runs.front().algorithm->total_generations();
  int next_generation = 0;
  long evaluations = 0;

  const nlohmann::json experiment_json = experiment_to_json(e);
  if (options.resume && fs::exists(checkpoint_path)) {
    const nlohmann::json cp = read_json_file(checkpoint_path.string());
    if (cp.value("format", "") != kCheckpointFormat)
      throw InputError(checkpoint_path.string() + ": not a finforge evolution checkpoint");
    if (cp.at("experiment") != experiment_json)
      throw InputError(
          checkpoint_path.string() +
          ": written for a different experiment (expected the same file and flags as the first run)");
    next_generation = cp.at("generation").get<int>() + 1;
    evaluations = cp.at("evaluations").get<long>();
    for (int r = 0; r < e.runs; ++r) {
      runs[r].algorithm->engine().set_state(cp.at("runs")[r].at("engine").get<std::string>());
      runs[r].population = population_from_json(cp.at("runs")[r].at("population"));
    }
    // Rows written after the checkpoint belong to a generation that never completed.
    fs::resize_file(history_path, cp.at("history_bytes").get<std::uintmax_t>());
  } else {
    write_file_atomically(history_path.string(), history_header(e));
    std::error_code ignored;
    fs::remove(checkpoint_path, ignored);
  }

  std::ofstream history(history_path, std::ios::app | std::ios::binary);
  history << std::setprecision(17);
  EvolutionProgress progress;
  progress.evaluations_total = planned_evaluations(e);
  progress.generations_total = total_generations;

  for (int gen = next_generation; gen <= total_generations; ++gen) {
    std::vector<Genes> batch;
    std::vector<std::size_t> offsets(e.runs + 1, 0);
    for (int r = 0; r < e.runs; ++r) {
      std::vector<Genes> proposals = gen == 0 ? runs[r].algorithm->initial(bounds)
                                              : runs[r].algorithm->propose(runs[r].population, bounds);
      offsets[r + 1] = offsets[r] + proposals.size();
      for (auto& p : proposals) batch.push_back(std::move(p));
    }
    const std::vector<Evaluation> results = evaluator.evaluate(batch);
    evaluations += static_cast<long>(batch.size());
    for (int r = 0; r < e.runs; ++r) {
      std::vector<Individual> evaluated;
      for (std::size_t i = offsets[r]; i < offsets[r + 1]; ++i) evaluated.push_back({batch[i], results[i]});
      append_history(history, r, gen, evaluated);
      runs[r].population = runs[r].algorithm->accept(runs[r].population, std::move(evaluated));
    }
    history.flush();
    if (!history) throw std::runtime_error(history_path.string() + ": write failed");

    nlohmann::json cp = {{"format", kCheckpointFormat},
                         {"experiment", experiment_json},
                         {"generation", gen},
                         {"evaluations", evaluations},
                         {"history_bytes", fs::file_size(history_path)},
                         {"runs", nlohmann::json::array()}};
    for (const auto& run : runs)
      cp["runs"].push_back(
          {{"engine", run.algorithm->engine().state()}, {"population", population_to_json(run.population)}});
    write_file_atomically(checkpoint_path.string(), cp.dump());

    progress.evaluations_done = evaluations;
    progress.generation = gen;
    progress.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.best_fitness_cm_s = 0;
    for (const auto& run : runs) {
      const auto& b = run.population.members[run.population.best_index()].evaluation;
      if (b.valid) progress.best_fitness_cm_s = std::max(progress.best_fitness_cm_s, b.fitness);
    }
    if (options.on_generation) options.on_generation(progress);
    if (options.stop_after && options.stop_after(gen)) return {};
  }
  history.close();

  EvolutionResult result;
  result.completed = true;
  result.evaluations = evaluations;
  result.simulations = evaluator.simulations();
  for (int r = 0; r < e.runs; ++r) {
    const Population& p = runs[r].population;
    result.runs.push_back({r, derive_run_seed(e.seed, r), p.members[p.best_index()]});
    if (r == 0 || better(result.runs[r].best.evaluation, result.best.best.evaluation))
      result.best = result.runs[r];
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json out = {{"experiment", experiment_json},
                        {"evaluations", result.evaluations},
                        {"runs", nlohmann::json::array()}};
  for (const auto& run : result.runs)
    out["runs"].push_back({{"run", run.run},
                           {"seed", run.seed},
                           {"best_fitness_cm_s", run.best.evaluation.fitness},
                           {"best_valid", run.best.evaluation.valid},
                           {"best_genes", genes_to_json(e, run.best.genes)}});
  const FinDesign best_design = apply_genes(e, result.best.best.genes);
  out["best"] = {{"run", result.best.run},
                 {"fitness_cm_s", result.best.best.evaluation.fitness},
                 {"genes", genes_to_json(e, result.best.best.genes)},
                 {"fin_stiffness_n_m", fin_stiffness(best_design.fin)},
                 {"height_cm", best_design.fin.height_m * 100.0}};
  write_file_atomically((dir / "results.json").string(), out.dump(2) + "\n");
  FinDesign described = best_design;
  described.description = "Best fin of " +
                          (e.description.empty() ? std::string("an evolution") : e.description) + " (run " +
                          std::to_string(result.best.run) + ")";
  write_design_file((dir / "best_design.json").string(), described);
  write_evolution_figures(e, history_path.string(), options.out_dir);
  return result;
}

}  // namespace finforge
