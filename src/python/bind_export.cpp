// finforge.export: printable meshes, as the CLI's `finforge export`.
#include <pybind11/stl.h>

#include "core/error.h"
#include "export/fin_export.h"
#include "export/fin_mesh.h"
#include "python/bindings.h"
#include "python/json_convert.h"

namespace py = pybind11;

namespace finforge::python {
namespace {

struct ExportArgs {
  std::string format = "3mf";
  bool ascii = false, tab = true, force = false;
  py::object holes;
  double tab_length_mm = 10.0, tab_thickness_mm = 3.0;
  std::string tab_material;
  py::object database, printer;
  std::vector<std::string> resins;
};

std::vector<FinDesign> designs_of(const py::object& designs, const MaterialDatabase& db) {
  std::vector<FinDesign> out;
  if (py::isinstance<py::list>(designs) || py::isinstance<py::tuple>(designs)) {
    std::size_t i = 0;
    for (const auto& d : designs) out.push_back(to_design(d, "designs[" + std::to_string(i++) + "]", &db));
  } else {
    out.push_back(to_design(designs, "designs", &db));
  }
  if (out.empty()) throw InputError("designs: none given (expected at least one design)");
  return out;
}

py::dict export_designs(const py::object& designs_object, const py::object& out_object, const ExportArgs& a) {
  if (a.format != "stl" && a.format != "3mf")
    throw InputError("format: '" + a.format + "' is not known (expected stl or 3mf)");
  if (a.ascii && a.format != "stl")
    throw InputError("ascii: given with format " + a.format + " (expected stl)");
  const std::shared_ptr<const MaterialDatabase> database = load_database(a.database, a.printer, a.resins);
  const MaterialDatabase& db = *database;
  const std::vector<FinDesign> designs = designs_of(designs_object, db);
  if (a.format == "stl" && designs.size() > 1)
    throw InputError("designs: " + std::to_string(designs.size()) +
                     " given with format stl (expected one; several make a plate with format 3mf)");
  ExportOptions options;
  options.force = a.force;
  options.tab.enabled = a.tab;
  options.tab.length_m = a.tab_length_mm * 1e-3;
  options.tab.thickness_m = a.tab_thickness_mm * 1e-3;
  options.tab.material_code = a.tab_material;
  if (!a.holes.is_none()) {
    if (!a.tab) throw InputError("holes: given with tab=False (expected a tab to drill)");
    parse_holes(to_path(a.holes, "holes"), "holes", options.tab);
  }
  const std::string out = to_path(out_object, "out");
  ExportSummary summary;
  without_gil([&] {
    summary = a.format == "stl" ? export_stl(designs.front(), options, db, out, a.ascii)
                                : export_3mf(designs, options, db, out);
  });
  py::dict d;
  d["out"] = out;
  d["bodies"] = summary.bodies;
  d["warnings"] = summary.warnings;
  return d;
}

}  // namespace

void bind_export(py::module_& m) {
  m.def(
      "export",
      [](const py::object& designs, const py::object& out, const std::string& format, bool ascii, bool tab,
         const py::object& holes, double tab_length_mm, double tab_thickness_mm,
         const std::string& tab_material, bool force, const py::object& database, const py::object& printer,
         const std::vector<std::string>& resins) {
        return export_designs(designs, out,
                              ExportArgs{format, ascii, tab, force, holes, tab_length_mm, tab_thickness_mm,
                                         tab_material, database, printer, resins});
      },
      py::arg("designs"), py::kw_only(), py::arg("out"), py::arg("format") = "3mf", py::arg("ascii") = false,
      py::arg("tab") = true, py::arg("holes") = py::none(), py::arg("tab_length_mm") = 10.0,
      py::arg("tab_thickness_mm") = 3.0, py::arg("tab_material") = "", py::arg("force") = false,
      py::arg("database") = py::none(), py::arg("printer") = py::none(),
      py::arg("resins") = std::vector<std::string>{},
      R"(Write a printable mesh (the CLI's `finforge export`): the same file for the same designs.

designs: one design (Design, dict or path) or a list of them (a plate; 3MF only), bound to materials.
format: '3mf' (blade and tab bodies with their materials) or 'stl' (one solid, mm; ascii=True for text).
tab: a root tab of tab_length_mm along the chord, tab_thickness_mm thick, of tab_material (default
    the printer's); holes: 'COUNTxDIAMETER@SPACING', e.g. '2x2mm@10mm'.
force: write despite printability violations (they come back as warnings). Without it a violation is
    a ValueError and nothing is written.
Returns a dict: out, bodies (one line each), warnings.)");
}

}  // namespace finforge::python
