// The module's pieces, one function a verb group (each in its own translation unit), and what they share.
#pragma once

#include <pybind11/pybind11.h>

#include <functional>
#include <memory>
#include <mutex>
#include <optional>

#include "materials/material_database.h"
#include "sim/batch.h"
#include "sim/fin_design.h"

namespace finforge::python {

void bind_sim(pybind11::module_& m);        // Design, simulate, sweep, model
void bind_evolve(pybind11::module_& m);     // evolve
void bind_materials(pybind11::module_& m);  // materials.list/show/match/apply
void bind_export(pybind11::module_& m);     // export
void bind_trials(pybind11::module_& m);     // trials.plan/power/analyze

// A Design object, a dict in the design file's keys, or a path to a design file; None: the default fin.
// Material codes are read in `db` (the module, an entry point, defaults to the embedded database).
FinDesign to_design(const pybind11::handle& object, const std::string& field = "design",
                    const MaterialCatalogue* db = nullptr);

// The `database=` and `printer=` arguments every verb takes (the CLI's --database, --printer): the
// embedded Connex350 set when both are None.
std::shared_ptr<const MaterialDatabase> load_database(const pybind11::object& database,
                                                      const pybind11::object& printer);
// With `resins=` (the CLI's --resins): the printer's state; empty, the printer file's.
std::shared_ptr<const MaterialDatabase> load_database(const pybind11::object& database,
                                                      const pybind11::object& printer,
                                                      const std::vector<std::string>& resins);

// Runs `body` with the GIL released. A Python exception raised where `body` calls back into Python
// (a progress callback, Ctrl-C seen by check_signals) unwinds the C++ and is re-raised here.
void without_gil(const std::function<void()>& body);
// From inside without_gil: takes the GIL, runs `python` (and Python's signal handlers); an exception
// there is kept and the C++ stack unwound.
void with_gil(const std::function<void()>& python);
// Runs `body` on a helper thread with the GIL released while this thread (Python's main thread, the
// only one that sees signals) checks for Ctrl-C every 50 ms. `body` passes `interrupt` to its
// simulations (SimulationOptions::interrupt, MatchOptions::interrupt); after a signal every call of it
// throws, so the workers stop within one interrupt interval and the Python exception is raised here.
// `poll`, when given, runs on Python's thread with the GIL every 50 ms while `body` runs and once after
// it: a progress callback, so that Python is never called from a worker thread. What it raises stops
// `body` as Ctrl-C does and is raised here.
void run_interruptible(const std::function<void(const std::function<void()>& interrupt)>& body,
                       const std::function<void()>& poll = {});

// A `progress=` callback fed from a batch of simulations: the workers count through hook(), and
// run_interruptible's poll calls the callback with {"done": ..., "total": ...} when the count moved.
class ProgressRelay {
 public:
  explicit ProgressRelay(const pybind11::object& callback);  // None, or a callable (else an InputError)
  const BatchProgress* hook() const { return callback_.is_none() ? nullptr : &hook_; }
  std::function<void()> poll();  // empty without a callback

 private:
  pybind11::object callback_;
  std::mutex count_;  // the workers' count, read by Python's thread
  std::size_t done_ = 0, total_ = 0;
  std::size_t reported_done_ = 0, reported_total_ = 0;  // what the callback last saw
  BatchProgress hook_;
};

}  // namespace finforge::python
