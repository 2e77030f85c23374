// From designs to files on the printer's tray: printability checks against the printer profile, the
// plate layout, and the STL / 3MF files with their materials and metadata.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "export/fin_mesh.h"
#include "materials/material_database.h"
#include "sim/fin_design.h"

namespace finforge {

struct ExportOptions {
  TabDef tab;
  bool force = false;            // print a printability violation as a warning instead of an error
  double spacing_m = 0.005;      // gap between fins on a plate, m
  double tray_margin_m = 0.005;  // keep-out along the tray's edges, m
  // A 3MF plate's object names, one per design ("A", "B": a blind trial plan's codes, so that the plate
  // on the tray matches the sheet); empty: "fin1", "fin2", ...
  std::vector<std::string> object_names;
};

// A graded fin's display colours tell its bands apart by stiffness: log modulus from 0.1 MPa (pale
// yellow) to 3 GPa (dark blue), so a slicer or GrabCAD Print shows the gradient at a glance.
std::array<double, 3> stiffness_colour(double modulus_pa);

// Where each fin lands on the tray (the tab's corner at x, y), m.
struct PlateSlot {
  double x_m = 0.0;
  double y_m = 0.0;
};

// Fins in columns along y, columns along x, in the order given. Throws InputError saying how many fit
// when they do not all fit the tray.
std::vector<PlateSlot> lay_out_plate(const std::vector<FinDesign>& designs, const ExportOptions& options,
                                     const PrinterProfile& printer);

// Violations of the printer profile (thinnest feature, envelope), one line each; empty if none.
std::vector<std::string> printability_problems(const FinDesign& design, const ExportOptions& options,
                                               const PrinterProfile& printer);

struct ExportSummary {
  std::vector<std::string> warnings;  // --force'd violations, unloadable material sets, STL without material
  std::vector<std::string> bodies;    // "fin1 blade: FLX9885-DM, 2000 mm^3, 80 x 25 x 1 mm"
};

// The tab's material: the one named (an InputError if the loaded resins do not jet it), else the printer
// profile's when loaded, else the stiffest loaded resin that prints on its own.
const Material& tab_material(const MaterialDatabase& db, const ExportOptions& options);

// Every material the blade is printed in: each band's for a graded fin, else the one bound material. An
// InputError naming the field (after `fin`, "fin2 ") for a missing code or one that does not print alone.
// Export, the pipeline and the report all ask this.
std::vector<const Material*> blade_materials(const MaterialDatabase& db, const FinDesign& design,
                                             const std::string& fin = "");

// One design as one solid (blade and tab united) at `path`, units mm; with a material, one file per
// material beside it in the same frame (PATH_STEM_<CODE>.stl, the tab in PATH_STEM_tab_<CODE>.stl).
ExportSummary export_stl(const FinDesign& design, const ExportOptions& options, const MaterialDatabase& db,
                         const std::string& path, bool ascii);

// A plate as the Objet Studio way has it: one STL per fin and material, each where the fin lies on the
// tray (PATH_STEM_<NAME>_<CODE>.stl, PATH_STEM_<NAME>_tab_<CODE>.stl; NAME from object_names, else
// fin1, fin2, ...), checked as the 3MF plate is. Nothing is written at `path` itself.
ExportSummary export_plate_stl(const std::vector<FinDesign>& designs, const ExportOptions& options,
                               const MaterialDatabase& db, const std::string& path, bool ascii);

// One or more designs as one 3MF plate: per fin a blade object in its material and a tab object in the
// tab material, object-level materials, display colours, and the designs and finforge version in the
// metadata. Every design must name a material in the database.
// The designs grouped into print jobs whose resins the printer loads at once (first fit, in design order;
// the tab in ExportOptions' material). One job when the whole plate fits.
std::vector<std::vector<std::size_t>> split_into_jobs(const std::vector<FinDesign>& designs,
                                                      const ExportOptions& options,
                                                      const MaterialDatabase& db);

// An InputError, before anything is written, when the plate needs more resins than the printer loads: it
// names them and the jobs to split the plate into.
ExportSummary export_3mf(const std::vector<FinDesign>& designs, const ExportOptions& options,
                         const MaterialDatabase& db, const std::string& path);

}  // namespace finforge
