// A voxel-graded fin as discrete levels, for a workflow without voxel printing (issue: "a 3MF of the same
// part with the field as discrete levels"): the rigid fraction phi(s) rounded to a step (0.1: the levels
// 0, 10 %, ..., 100 %), each run of one level a band in the blend of that level (blend_material), lofted
// and written as one 3MF part the way a graded fin's bands are. GrabCAD Print assigns each body its mix.
#pragma once

#include <string>
#include <vector>

#include "export/fin_export.h"
#include "sim/fin_design.h"

namespace finforge {

struct VoxelLevels {
  FinDesign source;                   // the voxel-graded design
  FinDesign design;                   // the fin as levels: bands of blend materials, no voxel field
  std::vector<double> band_fraction;  // phi of each band, root to tip
  double step = 0.1;                  // the rounding step used
};

// The design's field as levels: the finest of 0.1, 0.125, 1/6, 0.2, 0.25, 1/3, 0.5 (from `step` up)
// that needs at most 8 bands (a design's limit). Each band boundary is where phi crosses a level's
// midpoint, found exactly on the field's linear pieces. InputError naming fin.voxel_field for a design
// without one.
VoxelLevels voxel_levels(const FinDesign& design, double step = 0.1);

// "FLX2040+RGD835 60 %": a level's name in the 3MF and in the outputs.
std::string level_name(const VoxelField& field, double phi);

// One 3MF part: a body per level band ("fin1 level1" ..., in its level's base material, coloured by
// stiffness as a graded fin's bands are) and the tab in the rigid resin.
ExportSummary export_voxel_levels_3mf(const VoxelLevels& levels, const TabDef& tab, const std::string& path);

}  // namespace finforge
