// The optimiser part of an experiment: reading, checking and writing each algorithm's own settings
// (ExperimentDef::algorithm), and what the runner and the figures ask of an algorithm without naming
// it. make_algorithm() and planned_evaluations() (experiment.h) live beside them.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/json_reader.h"
#include "evolve/experiment.h"

namespace finforge {

// Reads a string key that names one of a few choices; `expected` lists them for the error.
template <typename Enum>
void read_choice(JsonObjectReader& r, const std::string& key,
                 const std::vector<std::pair<std::string, Enum>>& choices, const std::string& expected,
                 Enum& out) {
  std::string text;
  if (!r.string(key, text)) return;
  for (const auto& [name, value] : choices)
    if (text == name) {
      out = value;
      return;
    }
  throw InputError(r.field(key) + ": '" + text + "' is not known (expected " + expected + ")");
}

// Every algorithm key, after the genes and "printable" (the defaults depend on them).
void read_algorithm_settings(JsonObjectReader& r, ExperimentDef& e);
// The algorithm's ranges, and the sizes that would run for weeks or exhaust memory.
void validate_algorithm_settings(const ExperimentDef& e);
// The keys of the chosen algorithm, resolved defaults included.
void write_algorithm_settings(const ExperimentDef& e, nlohmann::json& j);

// "hill_climber", "genetic", "cmaes" or "nsga2", as the file names it.
std::string algorithm_name(const AlgorithmSettings& algorithm);
// The named algorithm with the experiment file's defaults (CMA-ES's lambda is resolved when read).
AlgorithmSettings default_algorithm_settings(const std::string& name);

// The command line's budget flags (`evolve --generations/--population/--evaluations`, the Python
// verb's arguments) on the experiment's algorithm; one it does not take is refused, named with
// `flag_prefix` ("--" or "").
struct AlgorithmBudget {
  std::optional<int> generations, population, evaluations;
};
void apply_budget(ExperimentDef& e, const AlgorithmBudget& budget, const std::string& flag_prefix);

// The most evaluations the experiment can make: planned_evaluations(), CMA-ES restarts doubling it.
long most_evaluations(const ExperimentDef& e);
// Generations after the initial one (a hill climber's generation is one evaluation), and their name.
int generation_count(const ExperimentDef& e);
std::string generation_unit(const ExperimentDef& e);
// What a run's final population says of the algorithm's own state ({"cmaes": {...}}), null when the
// algorithm keeps none; and the check of a checkpoint's population for that state (throws
// std::invalid_argument saying what is wrong).
nlohmann::json algorithm_run_state(const ExperimentDef& e, const Population& population,
                                   const std::vector<GeneBounds>& bounds);
void check_algorithm_state(const ExperimentDef& e, const nlohmann::json& population,
                           const std::vector<GeneBounds>& bounds);

}  // namespace finforge
