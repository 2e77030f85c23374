#include "evolve/experiment_algorithms.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "evolve/field_errors.h"
#include "optim/cmaes.h"
#include "optim/nsga2.h"

namespace finforge {
namespace {

using field_errors::reject;
using field_errors::str;

// Keys that only one algorithm reads are refused for the others, so a typo'd algorithm is caught.
void only_for(JsonObjectReader& r, const ExperimentDef& e, AlgorithmKind kind,
              const std::vector<std::string>& keys) {
  if (e.algorithm == kind) return;
  for (const auto& key : keys)
    if (r.child(key) != nullptr)
      throw InputError(r.field(key) + ": given for algorithm '" + algorithm_name(e.algorithm) +
                       "' (expected only with " + algorithm_name(kind) + ")");
}

void read_objectives(JsonObjectReader& r, ExperimentDef& e) {
  if (const nlohmann::json* list = r.child("objectives")) {
    if (!list->is_array()) throw InputError(r.field("objectives") + ": is not an array of objective names");
    for (std::size_t i = 0; i < list->size(); ++i) {
      const std::string field = r.field("objectives[" + std::to_string(i) + "]");
      const std::string name = (*list)[i].is_string() ? (*list)[i].get<std::string>() : (*list)[i].dump();
      const auto& cat = objective_catalogue();
      const auto it = std::find_if(cat.begin(), cat.end(), [&](const auto& o) { return o.name == name; });
      if (it == cat.end())
        throw InputError(field + ": '" + name +
                         "' is not an objective (expected one of: " + objective_names() + ")");
      if (std::find(e.objectives.begin(), e.objectives.end(), it->kind) != e.objectives.end())
        throw InputError(field + ": '" + name + "' appears twice");
      e.objectives.push_back(it->kind);
    }
  }
  const nlohmann::json* reference = r.child("hypervolume_reference");
  if (reference == nullptr) return;
  JsonObjectReader ref(*reference, r.field("hypervolume_reference"));
  e.hypervolume_reference.assign(e.objectives.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < e.objectives.size(); ++i)
    ref.number(objective_info(e.objectives[i]).name, e.hypervolume_reference[i]);
  ref.reject_unknown_keys();
}

}  // namespace

std::string algorithm_name(AlgorithmKind kind) {
  switch (kind) {
    case AlgorithmKind::kHillClimber:
      return "hill_climber";
    case AlgorithmKind::kGenetic:
      return "genetic";
    case AlgorithmKind::kCmaes:
      return "cmaes";
    case AlgorithmKind::kNsga2:
      return "nsga2";
  }
  return "genetic";
}

void read_algorithm_settings(JsonObjectReader& r, ExperimentDef& e) {
  read_choice<AlgorithmKind>(r, "algorithm",
                             {{"hill_climber", AlgorithmKind::kHillClimber},
                              {"genetic", AlgorithmKind::kGenetic},
                              {"cmaes", AlgorithmKind::kCmaes},
                              {"nsga2", AlgorithmKind::kNsga2}},
                             "hill_climber, genetic, cmaes or nsga2", e.algorithm);
  only_for(r, e, AlgorithmKind::kCmaes,
           {"initial_step_fraction", "restarts", "tolerance_x_fraction", "tolerance_fitness"});
  only_for(r, e, AlgorithmKind::kNsga2,
           {"crossover_eta", "mutation_eta", "objectives", "hypervolume_reference"});
  const bool modern = e.algorithm == AlgorithmKind::kCmaes || e.algorithm == AlgorithmKind::kNsga2;
  if (modern && r.child("bounds_rule") != nullptr)
    throw InputError(r.field("bounds_rule") + ": given for algorithm '" + algorithm_name(e.algorithm) +
                     "' (expected only with hill_climber or genetic; " + algorithm_name(e.algorithm) +
                     " handles bounds itself)");
  r.integer("evaluations", e.evaluations);
  const bool has_population = r.integer("population", e.population);
  r.integer("generations", e.generations);
  r.integer("tournament_size", e.tournament_size);
  r.number("elite_fraction", e.elite_fraction);
  const bool has_crossover = r.number("crossover_rate", e.crossover_rate);
  const bool has_mutation = r.number("mutation_rate", e.mutation_rate);
  read_choice<BoundsRule>(r, "bounds_rule",
                          {{"reflect", BoundsRule::kReflect}, {"clamp", BoundsRule::kClamp}},
                          "reflect or clamp", e.bounds_rule);
  r.number("initial_step_fraction", e.initial_step);
  r.integer("restarts", e.restarts);
  r.number("tolerance_x_fraction", e.tolerance_x);
  r.number("tolerance_fitness", e.tolerance_fitness);
  r.number("crossover_eta", e.crossover_eta);
  r.number("mutation_eta", e.mutation_eta);
  read_objectives(r, e);
  const int genes = std::max<int>(1, static_cast<int>(e.genes.size()));
  if (e.algorithm == AlgorithmKind::kCmaes && !has_population) e.population = default_cmaes_population(genes);
  if (e.algorithm == AlgorithmKind::kNsga2) {
    if (!has_population) e.population = 40;
    if (!has_crossover) e.crossover_rate = 0.9;
    if (!has_mutation) e.mutation_rate = 1.0 / genes;
  }
}

void validate_algorithm_settings(const ExperimentDef& e) {
  if (e.algorithm == AlgorithmKind::kHillClimber && (e.evaluations < 1 || e.evaluations > 10000000))
    reject("evaluations", std::to_string(e.evaluations), "1 .. 10000000");
  if (e.algorithm != AlgorithmKind::kHillClimber) {
    const int min_population = e.algorithm == AlgorithmKind::kNsga2 ? 4 : 2;
    if (e.population < min_population || e.population > 100000)
      reject("population", std::to_string(e.population), std::to_string(min_population) + " .. 100000");
    if (e.generations < 0 || e.generations > 100000)
      reject("generations", std::to_string(e.generations), "0 .. 100000");
  }
  if (e.algorithm == AlgorithmKind::kGenetic && (e.tournament_size < 1 || e.tournament_size > e.population))
    reject("tournament_size", std::to_string(e.tournament_size), "1 .. population");
  if (!(e.elite_fraction >= 0 && e.elite_fraction < 1))
    reject("elite_fraction", str(e.elite_fraction), "0 .. <1");
  if (!(e.crossover_rate >= 0 && e.crossover_rate <= 1))
    reject("crossover_rate", str(e.crossover_rate), "0 .. 1");
  if (!(e.mutation_rate >= 0 && e.mutation_rate <= 1))
    reject("mutation_rate", str(e.mutation_rate), "0 .. 1");
  if (!(e.initial_step > 0 && e.initial_step <= 1))
    reject("initial_step_fraction", str(e.initial_step), "> 0 and <= 1 (a fraction of each gene's range)");
  if (e.restarts < 0 || e.restarts > 20) reject("restarts", std::to_string(e.restarts), "0 .. 20");
  if (!(e.tolerance_x > 0 && e.tolerance_x < 1))
    reject("tolerance_x_fraction", str(e.tolerance_x), "> 0 and < 1");
  if (!(e.tolerance_fitness >= 0)) reject("tolerance_fitness", str(e.tolerance_fitness), ">= 0");
  for (const auto& [key, eta] :
       {std::pair{"crossover_eta", e.crossover_eta}, {"mutation_eta", e.mutation_eta}})
    if (!(eta >= 0 && eta <= 1000)) reject(key, str(eta), "0 .. 1000");
  if (e.algorithm == AlgorithmKind::kNsga2 && (e.objectives.size() < 2 || e.objectives.size() > 6))
    reject("objectives", std::to_string(e.objectives.size()) + " objectives",
           "2 .. 6 for nsga2, from: " + objective_names());
  const bool worst_case = std::find(e.objectives.begin(), e.objectives.end(),
                                    ObjectiveKind::kWorstCaseSpeed) != e.objectives.end();
  if (worst_case && !e.printable && e.band_materials.empty())
    throw InputError(
        "objectives: 'worst_case_speed' needs \"printable\": true or graded bands (expected material genes: "
        "the "
        "worst case is taken over each material's modulus range)");
  const double per_run = e.algorithm == AlgorithmKind::kHillClimber ? 1.0 : e.population;
  if (e.runs * per_run > 1e6)
    reject("runs", std::to_string(e.runs),
           "runs x population <= 1000000, the members held in memory at once");
  const double planned =
      static_cast<double>(e.runs) * (e.algorithm == AlgorithmKind::kHillClimber
                                         ? e.evaluations
                                         : static_cast<double>(e.population) * (e.generations + 1.0));
  if (planned > 1e8)
    throw InputError(
        "experiment: " + str(planned) +
        " evaluations planned (expected at most 1e8, about a week on 2 cores: fewer runs, a smaller "
        "population or fewer generations)");
}

void write_algorithm_settings(const ExperimentDef& e, nlohmann::json& j) {
  j["algorithm"] = algorithm_name(e.algorithm);
  switch (e.algorithm) {
    case AlgorithmKind::kHillClimber:
      j["evaluations"] = e.evaluations;
      break;
    case AlgorithmKind::kGenetic:
      j["population"] = e.population;
      j["generations"] = e.generations;
      j["tournament_size"] = e.tournament_size;
      j["elite_fraction"] = e.elite_fraction;
      j["crossover_rate"] = e.crossover_rate;
      j["mutation_rate"] = e.mutation_rate;
      break;
    case AlgorithmKind::kCmaes:
      j["population"] = e.population;
      j["generations"] = e.generations;
      j["initial_step_fraction"] = e.initial_step;
      j["restarts"] = e.restarts;
      j["tolerance_x_fraction"] = e.tolerance_x;
      j["tolerance_fitness"] = e.tolerance_fitness;
      break;
    case AlgorithmKind::kNsga2: {
      j["population"] = e.population;
      j["generations"] = e.generations;
      j["crossover_rate"] = e.crossover_rate;
      j["mutation_rate"] = e.mutation_rate;
      j["crossover_eta"] = e.crossover_eta;
      j["mutation_eta"] = e.mutation_eta;
      j["objectives"] = nlohmann::json::array();
      nlohmann::json reference = nlohmann::json::object();
      for (std::size_t i = 0; i < e.objectives.size(); ++i) {
        j["objectives"].push_back(objective_info(e.objectives[i]).name);
        if (i < e.hypervolume_reference.size() && !std::isnan(e.hypervolume_reference[i]))
          reference[objective_info(e.objectives[i]).name] = e.hypervolume_reference[i];
      }
      if (!reference.empty()) j["hypervolume_reference"] = reference;
      break;
    }
  }
  if (e.algorithm == AlgorithmKind::kHillClimber || e.algorithm == AlgorithmKind::kGenetic)
    j["bounds_rule"] = e.bounds_rule == BoundsRule::kReflect ? "reflect" : "clamp";
}

std::unique_ptr<Algorithm> make_algorithm(const ExperimentDef& e, int run) {
  const std::uint64_t seed = derive_run_seed(e.seed, run);
  std::vector<double> variance;
  for (const auto& g : e.genes) variance.push_back(g.mutation_variance);
  switch (e.algorithm) {
    case AlgorithmKind::kHillClimber:
      return std::make_unique<HillClimber>(HillClimberParams{e.evaluations, variance, e.bounds_rule}, seed);
    case AlgorithmKind::kCmaes:
      return std::make_unique<Cmaes>(CmaesParams{e.population, e.generations, e.initial_step, e.restarts,
                                                 e.tolerance_x, e.tolerance_fitness},
                                     seed);
    case AlgorithmKind::kNsga2:
      return std::make_unique<Nsga2>(Nsga2Params{e.population, e.generations, e.crossover_rate,
                                                 e.crossover_eta, e.mutation_eta, e.mutation_rate},
                                     seed);
    case AlgorithmKind::kGenetic:
      break;
  }
  GeneticParams p;
  p.population = e.population;
  p.generations = e.generations;
  p.tournament_size = e.tournament_size;
  p.elite_fraction = e.elite_fraction;
  p.crossover_rate = e.crossover_rate;
  p.mutation_rate = e.mutation_rate;
  p.mutation_variance = variance;
  p.bounds_rule = e.bounds_rule;
  return std::make_unique<GeneticAlgorithm>(p, seed);
}

long planned_evaluations(const ExperimentDef& e) {
  const long runs = e.runs;
  switch (e.algorithm) {
    case AlgorithmKind::kHillClimber:
      return runs * e.evaluations;
    case AlgorithmKind::kGenetic: {
      const long elites = elite_count(e.elite_fraction, e.population);
      return runs * (e.population + static_cast<long>(e.generations) * (e.population - elites));
    }
    case AlgorithmKind::kCmaes:
    case AlgorithmKind::kNsga2:
      break;
  }
  return runs * e.population * (e.generations + 1L);
}

}  // namespace finforge
