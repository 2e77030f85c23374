#include "python/json_convert.h"

#include "core/error.h"
#include "core/json_reader.h"

namespace py = pybind11;

namespace finforge::python {

namespace {

nlohmann::json convert(const py::handle& o, const std::string& field, std::size_t depth);

}  // namespace

nlohmann::json to_json(const py::handle& o, const std::string& field) {
  return convert(o, field, 0);
}

namespace {

// `depth` bounds the recursion: a dict that contains itself, or one nested 100 000 deep, is refused at
// the file readers' own depth limit instead of exhausting the C stack.
nlohmann::json convert(const py::handle& o, const std::string& field, std::size_t depth) {
  if (depth > kMaxJsonDepth)
    throw InputError(field.substr(0, 80) + ": nested deeper than " + std::to_string(kMaxJsonDepth) +
                     " levels, or contains itself (expected a design file's few levels)");
  if (o.is_none()) return nullptr;
  // bool before int: Python's bool is an int.
  if (py::isinstance<py::bool_>(o)) return o.cast<bool>();
  if (py::isinstance<py::int_>(o)) {
    try {
      return o.cast<long long>();
    } catch (const py::cast_error&) {
      throw InputError(field + ": " + py::str(o).cast<std::string>() +
                       " is out of range (expected a 64-bit integer)");
    }
  }
  if (py::isinstance<py::float_>(o)) return o.cast<double>();
  if (py::isinstance<py::str>(o)) return o.cast<std::string>();
  if (py::hasattr(o, "__fspath__")) return to_path(o, field);
  if (py::isinstance<py::dict>(o)) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [key, value] : o.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key))
        throw InputError(field + ": key " + py::repr(key).cast<std::string>() +
                         " is not a string (expected str keys)");
      const std::string k = key.cast<std::string>();
      j[k] = convert(value, field + "." + k, depth + 1);
    }
    return j;
  }
  if (py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o)) {
    nlohmann::json j = nlohmann::json::array();
    std::size_t i = 0;
    for (const auto& item : o) j.push_back(convert(item, field + "[" + std::to_string(i++) + "]", depth + 1));
    return j;
  }
  // numpy scalars and the like: anything with __float__ is a number.
  if (py::hasattr(o, "__float__")) return o.attr("__float__")().cast<double>();
  throw InputError(field + ": a " + py::type::of(o).attr("__name__").cast<std::string>() +
                   " is not JSON (expected dict, list, str, number, bool or None)");
}

}  // namespace

py::object from_json(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(v.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(v.get<long long>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(v.get<unsigned long long>());
    case nlohmann::json::value_t::number_float:
      return py::float_(v.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(v.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& item : v) l.append(from_json(item));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [key, item] : v.items()) d[py::str(key)] = from_json(item);
      return d;
    }
    default:
      throw std::runtime_error("from_json: a binary JSON value has no Python form");
  }
}

double to_number(const py::handle& o, const std::string& field) {
  if (!py::isinstance<py::bool_>(o) && !py::isinstance<py::str>(o) && py::hasattr(o, "__float__"))
    return o.attr("__float__")().cast<double>();
  throw InputError(field + ": " + py::repr(o).cast<std::string>() +
                   " is not a number (expected int or float)");
}

std::string to_path(const py::handle& o, const std::string& field) {
  if (py::isinstance<py::str>(o)) return o.cast<std::string>();
  if (py::hasattr(o, "__fspath__")) {
    const py::object p = o.attr("__fspath__")();
    if (py::isinstance<py::str>(p)) return p.cast<std::string>();
  }
  throw InputError(field + ": a " + py::type::of(o).attr("__name__").cast<std::string>() +
                   " is not a path (expected str or pathlib.Path)");
}

}  // namespace finforge::python
