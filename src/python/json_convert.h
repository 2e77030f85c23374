// Python objects <-> nlohmann::json, so that the module speaks the design file's own dicts: the same keys,
// the same readers, the same error text. Numbers keep every bit (a double is a double both ways).
#pragma once

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace finforge::python {

// dict, list, tuple, str, int, float, bool, None; os.PathLike as its string. Anything else: ValueError.
nlohmann::json to_json(const pybind11::handle& object, const std::string& field);
pybind11::object from_json(const nlohmann::json& value);

// A real number (int, float, numpy scalar); anything else: ValueError naming `field`.
double to_number(const pybind11::handle& object, const std::string& field);

// A str or os.PathLike as a path string; anything else: ValueError naming `field`.
std::string to_path(const pybind11::handle& object, const std::string& field);

}  // namespace finforge::python
