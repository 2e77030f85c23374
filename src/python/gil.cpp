#include <optional>

#include "python/bindings.h"

namespace py = pybind11;

namespace finforge::python {
namespace {

// Thrown through the C++ stack from with_gil(); not a std::exception, so no layer catches it as an error.
struct PythonRaised {};

// The pending Python exception of the current without_gil() call, per thread (calls may nest in threads).
thread_local std::optional<py::error_already_set>* pending = nullptr;

}  // namespace

void without_gil(const std::function<void()>& body) {
  std::optional<py::error_already_set> raised;
  auto* const outer = pending;
  pending = &raised;
  try {
    py::gil_scoped_release release;
    body();
  } catch (const PythonRaised&) {
  } catch (...) {
    pending = outer;
    throw;
  }
  pending = outer;
  if (raised) throw std::move(*raised);
}

void with_gil(const std::function<void()>& python) {
  py::gil_scoped_acquire acquire;
  try {
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    python();
  } catch (py::error_already_set& e) {
    if (pending == nullptr) throw;
    pending->emplace(std::move(e));
    throw PythonRaised{};
  }
}

}  // namespace finforge::python
