// A voxel-graded fin as a J-series print: the printer and its loaded resins checked, the GrabCAD Voxel
// Print stack written, read back and simulated as printed, and the same part as discrete levels
// (levels.3mf) for a workflow without voxel printing. `finforge export --format voxel` and the
// pipeline's export stage both call it.
#pragma once

#include <string>

#include "export/voxel_export.h"
#include "materials/material_database.h"

namespace finforge {

struct VoxelPart {
  VoxelStackOptions options;  // the printer's pitch and layer, the tab
  VoxelStackSummary stack;
  // Mean speeds from rest (the evolution's figure), cm/s: the design, the fin as its stack reads back,
  // and its discrete levels.
  double designed_cm_s = 0.0, printed_cm_s = 0.0, levelled_cm_s = 0.0;
  std::size_t level_bands = 0;
  double level_step = 0.0;  // the levels' step in rigid fraction
};

// InputError naming the field when the printer has no voxel printing (`printer_field`) or a field resin
// is not loaded.
// Writes DIR/layer_*.png, DIR/manifest.json and DIR/levels.3mf.
VoxelPart export_voxel_part(const FinDesign& design, const MaterialDatabase& db, const TabDef& tab,
                            const std::string& dir, const std::string& printer_field);

// InputError naming `field` unless the printer prints voxels (a J-series profile).
void check_voxel_printer(const PrinterProfile& printer, const std::string& field);

// The field's two resins must be loaded (the printer's state): the stack and the levels both print them.
void check_voxel_resins(const FinDesign& design, const MaterialDatabase& db);

}  // namespace finforge
