#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "core/json_reader.h"
#include "core/units.h"
#include "export/fin_export.h"
#include "export/voxel_export.h"
#include "export/voxel_levels.h"
#include "export/voxel_part.h"
#include "sim/design_io.h"
#include "sim/simulation.h"

namespace finforge::cli {
namespace {

struct ExportArgs {
  std::vector<std::string> design_files;
  std::string format = "3mf";
  bool ascii = false, no_tab = false, force = false;
  std::string holes, tab_length = "10mm", tab_thickness = "3mm", tab_material, out;
  DatabaseFlags database;
};

// A voxel-graded design as a GrabCAD Voxel Print stack, read back and simulated as printed.
int run_voxel_export(const ExportArgs& a, const MaterialDatabase& db, const TabDef& tab) {
  check_voxel_printer(db.printer(), "--format voxel");
  if (a.design_files.size() != 1)
    throw InputError("designs: " + std::to_string(a.design_files.size()) +
                     " given with --format voxel (expected one)");
  const FinDesign design = read_design_file(a.design_files.front(), &db);
  const std::string out =
      !a.out.empty() ? a.out : std::filesystem::path(a.design_files.front()).stem().string() + "_voxels";
  if (std::filesystem::exists(out) && !std::filesystem::is_directory(out))
    throw InputError("--out: '" + out + "' is a file (expected a folder for the layer stack)");
  const VoxelPart p = export_voxel_part(design, db, tab, out, "--format voxel");
  const VoxelStackSummary& s = p.stack;
  const PrinterProfile& printer = db.printer();
  std::cout << "voxel stack: " << s.width_px << " x " << s.height_px << " px, " << s.layers << " layers of "
            << printer.voxel_layer_m * 1e6 << " um at " << printer.voxel_x_m * 1e6 << " x "
            << printer.voxel_y_m * 1e6 << " um\nrigid fraction as written: within "
            << 100 * s.max_fraction_error << " % of the target in every one of " << p.options.chord_bins
            << " chord bins\nread back: the fin as printed swims " << p.printed_cm_s << " cm/s, the design "
            << p.designed_cm_s << " cm/s (" << 100 * (p.printed_cm_s / p.designed_cm_s - 1)
            << " %)\nas levels (" << p.level_bands << " bands, phi in steps of " << p.level_step
            << "): " << p.levelled_cm_s << " cm/s (" << 100 * (p.levelled_cm_s / p.designed_cm_s - 1)
            << " %), levels.3mf\nwrote " << out << "/{layer_0000.png .. layer_" << s.layers - 1
            << ".png, manifest.json, levels.3mf}\n";
  return 0;
}

// A voxel-graded design as a 3MF: its discrete levels, on a printer that mixes them (a J-series).
int run_voxel_levels_export(const FinDesign& design, const MaterialDatabase& db, const TabDef& tab,
                            const std::string& out) {
  if (!db.printer().voxel_print)
    throw InputError(
        "fin.voxel_field: a voxel-graded fin prints on a J-series printer (expected --printer "
        "materials/j850_printer.json, for --format voxel or its discrete levels as 3MF)");
  check_voxel_resins(design, db);
  const VoxelLevels levels = voxel_levels(design);
  const ExportSummary summary = export_voxel_levels_3mf(levels, tab, out);
  for (const auto& b : summary.bodies) std::cout << b << '\n';
  const double designed = simulate(make_model(design)).mean_speed_m_s * 100.0;
  const double levelled = simulate(make_model(levels.design)).mean_speed_m_s * 100.0;
  std::cout << "as levels (" << levels.design.fin.bands.size() << " bands, phi in steps of " << levels.step
            << "): " << levelled << " cm/s, the design " << designed << " cm/s ("
            << 100 * (levelled / designed - 1) << " %)\nwrote " << out << '\n';
  return 0;
}

int run_export(const ExportArgs& a) {
  if (a.format != "stl" && a.format != "3mf" && a.format != "voxel")
    throw InputError("--format: '" + a.format + "' is not known (expected stl, 3mf or voxel)");
  if (a.ascii && a.format != "stl")
    throw InputError("--ascii: given with --format " + a.format + " (expected stl)");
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
  if (a.format == "voxel") return run_voxel_export(a, db, options.tab);
  std::vector<FinDesign> designs;
  for (const auto& f : a.design_files) designs.push_back(read_design_file(f, &db));
  const std::string out =
      !a.out.empty() ? a.out : std::filesystem::path(a.design_files.front()).stem().string() + "." + a.format;
  check_output_path(out, "--out");
  refuse_same_file(out, a.design_files, "--out");
  if (a.format == "3mf" && designs.size() == 1 && !designs.front().fin.voxel_field.empty())
    return run_voxel_levels_export(designs.front(), db, options.tab, out);
  const bool plate_stl = a.format == "stl" && designs.size() > 1;  // one file per fin and material
  const ExportSummary summary = plate_stl           ? export_plate_stl(designs, options, db, out, a.ascii)
                                : a.format == "stl" ? export_stl(designs.front(), options, db, out, a.ascii)
                                                    : export_3mf(designs, options, db, out);
  for (const auto& w : summary.warnings) std::cerr << "warning: " << w << '\n';
  for (const auto& b : summary.bodies) std::cout << b << '\n';
  if (!plate_stl) std::cout << "wrote " << out << '\n';
  return 0;
}

}  // namespace

void register_export(CLI::App& app, int& status) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App* c = app.add_subcommand(
      "export",
      "Write a printable mesh: STL (one solid, and one file per material beside it; several designs: one "
      "file per fin and material, placed as on the plate) or 3MF (blade and tab bodies with materials; a "
      "plate).");
  c->add_option("designs", a->design_files, "design files (JSON), bound to a material for 3MF")->required();
  c->add_option(
      "--format", a->format,
      "stl, 3mf or voxel (a voxel-graded fin's GrabCAD Voxel Print layer stack, a J-series printer) "
      "[default: 3mf]");
  c->add_flag("--ascii", a->ascii, "ASCII STL instead of binary");
  c->add_flag("--no-tab", a->no_tab, "the blade only, without the root tab");
  c->add_option("--holes", a->holes,
                "mounting holes through the tab, COUNTxDIAMETER@SPACING, e.g. 2x2mm@10mm");
  c->add_option("--tab-length", a->tab_length, "root tab length along the chord [default: 10mm]");
  c->add_option("--tab-thickness", a->tab_thickness, "root tab thickness [default: 3mm]");
  c->add_option("--tab-material", a->tab_material, "tab material code [default: the printer's, RGD835]");
  c->add_option("--out", a->out,
                "file to write, or the stem of a plate's STLs [default: DESIGN.stl or DESIGN.3mf here]");
  c->add_flag("--force", a->force, "write despite printability violations (each is still warned about)");
  add_database_flags(*c, a->database);
  c->footer("Exit status: 0 written, 2 bad input or a printability violation (nothing written).");
  c->callback([a, &status] { status = guarded([&] { return run_export(*a); }); });
}

}  // namespace finforge::cli
