// The optimiser part of an experiment file: reading, checking and writing each algorithm's settings.
// make_algorithm() and planned_evaluations() (experiment.h) live beside them.
#pragma once

#include <nlohmann/json.hpp>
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

std::string algorithm_name(AlgorithmKind kind);

}  // namespace finforge
