// finforge.materials: the PolyJet database (list, show), matching a stiffness (match), binding (apply).
#include <pybind11/stl.h>

#include <memory>

#include "core/error.h"
#include "materials/material_match.h"
#include "python/bindings.h"
#include "python/json_convert.h"

namespace py = pybind11;

namespace finforge::python {
namespace {

py::dict match(const py::object& modulus_gpa, const py::object& design_object, int top, const MatchOptions& o,
               const std::shared_ptr<const MaterialDatabase>& db, const py::object& progress) {
  std::optional<FinDesign> design;
  if (!design_object.is_none()) design = to_design(design_object, "design", db.get());
  double target = 0.0;
  if (!modulus_gpa.is_none()) {
    target = to_number(modulus_gpa, "modulus_gpa") * 1e9;
    if (!(target > 0))
      throw InputError("modulus_gpa: " + py::repr(modulus_gpa).cast<std::string>() +
                       " is not positive (expected a modulus > 0)");
  } else if (design) {
    target = design->fin.material.youngs_modulus_pa;
  } else {
    throw InputError("modulus_gpa: missing (expected a modulus in GPa, or design)");
  }
  if (top < 1) throw InputError("top: " + std::to_string(top) + " is out of range (expected >= 1)");
  if (o.samples < 0 || o.samples > 1000 || (o.samples > 0 && !o.robust))
    throw InputError("samples: " + std::to_string(o.samples) + " (expected 0 .. 1000, and only with robust)");
  if (o.robust && !design) throw InputError("robust: given without design (expected a design to simulate)");
  if (o.threads < 0)
    throw InputError("threads: " + std::to_string(o.threads) + " is out of range (expected >= 0)");
  nlohmann::json report_json;
  ProgressRelay relay(progress);
  run_interruptible(
      [&](const std::function<void()>& interrupt) {
        MatchReport report = rank_materials(*db, target);
        if (design) {
          FinDesign at_target = *design;
          at_target.fin.material.youngs_modulus_pa = target;
          MatchOptions options = o;
          options.interrupt = &interrupt;  // Ctrl-C stops the 100-odd simulations of a match
          options.progress = relay.hook();
          predict_matches(*db, at_target, options, report);
        }
        if (report.matches.size() > static_cast<std::size_t>(top)) report.matches.resize(top);
        report_json = match_report_to_json(report);
      },
      relay.poll());
  return from_json(report_json);
}

}  // namespace

void bind_materials(py::module_& parent) {
  py::module_ m = parent.def_submodule("materials", "The Stratasys PolyJet materials database and matching.");
  m.def(
      "list",
      [](const py::object& database, const py::object& printer) {
        nlohmann::json j = nlohmann::json::array();
        for (const auto& material : load_database(database, printer)->materials())
          j.push_back(material_to_json(material));
        return from_json(j);
      },
      py::kw_only(), py::arg("database") = py::none(), py::arg("printer") = py::none(),
      "Every material as a dict (the CLI's `materials list --json`): code, name, family, modulus range in "
      "MPa with its provenance and source, ...");
  m.def(
      "show",
      [](const std::string& code, const py::object& database, const py::object& printer) {
        return from_json(material_to_json(load_database(database, printer)->at(code, "code")));
      },
      py::arg("code"), py::kw_only(), py::arg("database") = py::none(), py::arg("printer") = py::none(),
      "One material (e.g. 'RGD835') with every value's provenance and source; ValueError if unknown.");
  m.def(
      "match",
      [](const py::object& modulus_gpa, const py::object& design, int top, bool robust, int samples,
         std::uint64_t seed, int threads, const std::string& rank, const std::vector<std::string>& resins,
         const py::object& progress, const py::object& database, const py::object& printer) {
        MatchOptions o;
        o.robust = robust;
        o.samples = samples;
        o.seed = seed;
        o.threads = threads;
        if (rank != "stiffness" && rank != "speed")
          throw InputError("rank: '" + rank + "' is not known (expected stiffness or speed)");
        o.fastest = rank == "speed";
        if (o.fastest && design.is_none()) throw InputError("rank: speed given without design");
        return match(modulus_gpa, design, top, o, load_database(database, printer, resins), progress);
      },
      py::kw_only(), py::arg("modulus_gpa") = py::none(), py::arg("design") = py::none(), py::arg("top") = 5,
      py::arg("robust") = false, py::arg("samples") = 0, py::arg("seed") = 1, py::arg("threads") = 0,
      py::arg("rank") = "stiffness", py::arg("resins") = std::vector<std::string>{},
      py::arg("progress") = py::none(), py::arg("database") = py::none(), py::arg("printer") = py::none(),
      R"(Rank printable materials against a modulus (GPa; default: the design's), as `materials match --json`.

With a design, each match also has its K-matched printed thickness and the predicted speed range
(cm/s) over the material's modulus range; robust=True also varies the thickness by the printer's
error and ranks by the worst case (samples extra seeded draws per material, 0 .. 1000). rank="speed"
puts each material at its fastest printable thickness and ranks by predicted speed; resins=[...] is
the printer's state (the CLI's --resins): only the grades those resins jet are offered. progress:
called on this thread as each batch of simulations goes, with {"done": ..., "total": ...} (of that
batch); raise in it to stop.)");
  m.def(
      "apply",
      [](const py::object& design, const std::string& material, bool keep_stiffness,
         const py::object& database, const py::object& printer) {
        const auto db = load_database(database, printer);
        return bind_material(*db, to_design(design, "design", db.get()), db->at(material, "material"),
                             keep_stiffness);
      },
      py::arg("design"), py::arg("material"), py::kw_only(), py::arg("keep_stiffness") = false,
      py::arg("database") = py::none(), py::arg("printer") = py::none(),
      "The design bound to a material code (its nominal modulus and density); keep_stiffness=True also "
      "changes the thickness so that K = E d h^3/(12 l) stays. Returns a new Design.");
}

}  // namespace finforge::python
