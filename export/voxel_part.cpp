#include "export/voxel_part.h"

#include <filesystem>

#include "core/error.h"
#include "export/voxel_levels.h"
#include "sim/simulation.h"

namespace finforge {

void check_voxel_resins(const FinDesign& design, const MaterialDatabase& db) {
  for (const std::string& code : {design.fin.voxel_field.soft.code, design.fin.voxel_field.rigid.code})
    db.check_jettable(db.at(code, "fin.voxel_field.resins"), "fin.voxel_field.resins");
}

void check_voxel_printer(const PrinterProfile& printer, const std::string& field) {
  if (!printer.voxel_print)
    throw InputError(
        field + ": the printer '" + printer.name +
        "' has no voxel printing (expected a J-series profile: --printer materials/j850_printer.json)");
}

VoxelPart export_voxel_part(const FinDesign& design, const MaterialDatabase& db, const TabDef& tab,
                            const std::string& dir, const std::string& printer_field) {
  const PrinterProfile& printer = db.printer();
  check_voxel_printer(printer, printer_field);
  check_voxel_resins(design, db);
  VoxelPart part;
  VoxelStackOptions& o = part.options;
  o.pitch_x_m = printer.voxel_x_m, o.pitch_y_m = printer.voxel_y_m, o.layer_m = printer.voxel_layer_m;
  o.tab = tab;
  o.printer_name = printer.name;
  part.stack = export_voxel_stack(design, o, dir);
  const VoxelStackReadBack back = read_voxel_stack(dir);
  const auto speed = [](const FinDesign& d) { return simulate(make_model(d)).mean_speed_m_s * 100.0; };
  part.designed_cm_s = speed(design);
  part.printed_cm_s = speed(design_from_stack(design, back));
  const VoxelLevels levels = voxel_levels(design);
  export_voxel_levels_3mf(levels, tab, (std::filesystem::path(dir) / "levels.3mf").string());
  part.levelled_cm_s = speed(levels.design);
  part.level_bands = levels.design.fin.bands.size();
  part.level_step = levels.step;
  return part;
}

}  // namespace finforge
