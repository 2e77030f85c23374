// finforge._core: the Python face of the same C++ libraries the command line calls. The package's
// __init__.py re-exports it; every function's docstring gives its units and defaults.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "core/error.h"
#include "python/bindings.h"
#include "sim/simulation.h"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "finforge: design, evolve, match, export and test robotic-fish caudal fins (C++ core).";
  m.attr("__version__") = FINFORGE_VERSION;
  // Bad input is the caller's to fix: ValueError with the CLI's one-line message.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const finforge::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  // numpy's C API is set up here, once, under the import lock: set up lazily by the first array, two
  // threads making their first arrays at once deadlocked on it.
  py::array_t<double> warm_up(0);
  finforge::python::bind_sim(m);
  finforge::python::bind_evolve(m);
  finforge::python::bind_materials(m);
  finforge::python::bind_export(m);
  finforge::python::bind_trials(m);
}
