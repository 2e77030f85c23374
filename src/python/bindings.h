// The module's pieces, one function a verb group (each in its own translation unit), and what they share.
#pragma once

#include <pybind11/pybind11.h>

#include <functional>
#include <optional>

#include "sim/fin_design.h"

namespace finforge::python {

void bind_sim(pybind11::module_& m);        // Design, simulate, sweep, model
void bind_evolve(pybind11::module_& m);     // evolve
void bind_materials(pybind11::module_& m);  // materials.list/show/match/apply
void bind_export(pybind11::module_& m);     // export
void bind_trials(pybind11::module_& m);     // trials.plan/power/analyze

// A Design object, a dict in the design file's keys, or a path to a design file; None: the default fin.
FinDesign to_design(const pybind11::handle& object, const std::string& field = "design");

// Runs `body` with the GIL released. A Python exception raised where `body` calls back into Python
// (a progress callback, Ctrl-C seen by check_signals) unwinds the C++ and is re-raised here.
void without_gil(const std::function<void()>& body);
// From inside without_gil: takes the GIL, runs `python` (and Python's signal handlers); an exception
// there is kept and the C++ stack unwound.
void with_gil(const std::function<void()>& python);

}  // namespace finforge::python
