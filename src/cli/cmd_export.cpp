#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "core/json_reader.h"
#include "core/units.h"
#include "export/fin_export.h"
#include "sim/design_io.h"

namespace finforge::cli {
namespace {

struct ExportArgs {
  std::vector<std::string> design_files;
  std::string format = "3mf";
  bool ascii = false, no_tab = false, force = false;
  std::string holes, tab_length = "10mm", tab_thickness = "3mm", tab_material, out;
  DatabaseFlags database;
};

int run_export(const ExportArgs& a) {
  if (a.format != "stl" && a.format != "3mf")
    throw InputError("--format: '" + a.format + "' is not known (expected stl or 3mf)");
  if (a.ascii && a.format != "stl")
    throw InputError("--ascii: given with --format " + a.format + " (expected stl)");
  if (a.format == "stl" && a.design_files.size() > 1)
    throw InputError("designs: " + std::to_string(a.design_files.size()) +
                     " given with --format stl (expected one; several make a plate with --format 3mf)");
  const MaterialDatabase db = *load_database(a.database);
  ExportOptions options;
  options.force = a.force;
  options.tab.enabled = !a.no_tab;
  options.tab.length_m = parse_quantity(a.tab_length, Dimension::kLength, "--tab-length");
  options.tab.thickness_m = parse_quantity(a.tab_thickness, Dimension::kLength, "--tab-thickness");
  options.tab.material_code = a.tab_material;
  if (!a.holes.empty()) {
    if (a.no_tab) throw InputError("--holes: given with --no-tab (expected a tab to drill)");
    parse_holes(a.holes, "--holes", options.tab);
  }
  std::vector<FinDesign> designs;
  for (const auto& f : a.design_files) designs.push_back(read_design_file(f, &db));
  const std::string out =
      !a.out.empty() ? a.out : std::filesystem::path(a.design_files.front()).stem().string() + "." + a.format;
  check_output_path(out, "--out");
  refuse_same_file(out, a.design_files, "--out");
  const ExportSummary summary = a.format == "stl" ? export_stl(designs.front(), options, db, out, a.ascii)
                                                  : export_3mf(designs, options, db, out);
  for (const auto& w : summary.warnings) std::cerr << "warning: " << w << '\n';
  for (const auto& b : summary.bodies) std::cout << b << '\n';
  std::cout << "wrote " << out << '\n';
  return 0;
}

}  // namespace

void register_export(CLI::App& app, int& status) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App* c = app.add_subcommand(
      "export",
      "Write a printable mesh: STL (one solid) or 3MF (blade and tab bodies with materials; a plate).");
  c->add_option("designs", a->design_files, "design files (JSON), bound to a material for 3MF")->required();
  c->add_option("--format", a->format, "stl or 3mf [default: 3mf]");
  c->add_flag("--ascii", a->ascii, "ASCII STL instead of binary");
  c->add_flag("--no-tab", a->no_tab, "the blade only, without the root tab");
  c->add_option("--holes", a->holes,
                "mounting holes through the tab, COUNTxDIAMETER@SPACING, e.g. 2x2mm@10mm");
  c->add_option("--tab-length", a->tab_length, "root tab length along the chord [default: 10mm]");
  c->add_option("--tab-thickness", a->tab_thickness, "root tab thickness [default: 3mm]");
  c->add_option("--tab-material", a->tab_material, "tab material code [default: the printer's, RGD835]");
  c->add_option("--out", a->out, "file to write [default: DESIGN.stl or DESIGN.3mf here]");
  c->add_flag("--force", a->force, "write despite printability violations (each is still warned about)");
  add_database_flags(*c, a->database);
  c->footer("Exit status: 0 written, 2 bad input or a printability violation (nothing written).");
  c->callback([a, &status] { status = guarded([&] { return run_export(*a); }); });
}

}  // namespace finforge::cli
