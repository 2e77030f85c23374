// A voxel-graded fin as discrete levels: phi rounded to 10 % steps, band boundaries where phi crosses a
// level's midpoint, a 3MF part of one body per level and the rigid tab, and a speed near the field's.
#include "export/voxel_levels.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "export/mesh_files.h"
#include "materials/material_database.h"
#include "sim/design_io.h"
#include "sim/simulation.h"
#include "sim/voxel_field.h"
#include "support/test_files.h"

namespace finforge {
namespace {

using testing_support::scratch_dir;

FinDesign voxel_fin() {
  static const MaterialDatabase db =
      read_material_database("", FINFORGE_SOURCE_DIR "/materials/j850_printer.json");
  return read_design_file(FINFORGE_SOURCE_DIR "/examples/voxel_graded_fin.json", &db);
}

// The example's field: 0.9 at the root, 0.6 at mid-chord, 0.3 at the trailing edge, linear between.
TEST(VoxelLevels, TheFieldRoundsToTenPercentStepsWithBoundariesAtTheLevelsMidpoints) {
  const VoxelLevels levels = voxel_levels(voxel_fin());
  EXPECT_EQ(levels.step, 0.1);
  ASSERT_EQ(levels.band_fraction.size(), 7u);  // 0.9, 0.8, ..., 0.3
  for (std::size_t b = 0; b < 7; ++b) EXPECT_NEAR(levels.band_fraction[b], 0.9 - 0.1 * b, 1e-12);
  // 0.9 -> 0.6 over the first half: phi = 0.85 at s = 1/12, 0.75 at 3/12, 0.65 at 5/12; then 0.55 at 7/12.
  const std::vector<FinBand>& bands = levels.design.fin.bands;
  for (const auto& [b, end] : std::vector<std::pair<int, double>>{
           {0, 1.0 / 12}, {1, 3.0 / 12}, {2, 5.0 / 12}, {3, 7.0 / 12}, {6, 1.0}})
    EXPECT_NEAR(bands[b].end_fraction, end, 1e-12) << "band " << b;
  EXPECT_EQ(bands[2].material.code, "FLX2040+RGD835 70 %");
  EXPECT_EQ(bands[2].material.youngs_modulus_pa,
            blend_material(voxel_fin().fin.voxel_field, 0.7).youngs_modulus_pa);
  EXPECT_TRUE(levels.design.fin.voxel_field.empty());
  // Ten-percent levels change the speed little: the field is between each band's neighbours.
  const double field = simulate(make_model(voxel_fin())).mean_speed_m_s;
  const double stepped = simulate(make_model(levels.design)).mean_speed_m_s;
  EXPECT_NEAR(stepped / field, 1.0, 0.05);
}

TEST(VoxelLevels, AFieldNeedingMoreThanEightBandsTakesACoarserStep) {
  FinDesign d = voxel_fin();
  d.fin.voxel_field.points = {{0.0, 0.0}, {0.5, 1.0}, {1.0, 0.0}};  // up and down: 21 levels at 0.1
  const VoxelLevels levels = voxel_levels(d);
  EXPECT_GT(levels.step, 0.1);
  EXPECT_LE(levels.design.fin.bands.size(), 8u);
  EXPECT_THROW(voxel_levels(FinDesign{}), InputError);
}

TEST(VoxelLevels, The3mfIsOnePartOfABodyPerLevelAndTheRigidTab) {
  const auto dir = scratch_dir("voxel_levels");
  const VoxelLevels levels = voxel_levels(voxel_fin());
  TabDef tab;
  export_voxel_levels_3mf(levels, tab, (dir / "levels.3mf").string());
  const ReadThreeMf r = read_3mf((dir / "levels.3mf").string());
  ASSERT_EQ(r.parts.size(), 1u);
  ASSERT_EQ(r.objects.size(), 8u);  // seven levels and the tab
  EXPECT_EQ(r.objects.front().material_name, "FLX2040+RGD835 90 %");
  EXPECT_EQ(r.objects.back().name, "fin1 tab");
  EXPECT_EQ(r.objects.back().material_name, "RGD835");
  double blade = 0.0;
  for (std::size_t i = 0; i + 1 < r.objects.size(); ++i) {
    EXPECT_TRUE(r.objects[i].lib3mf_manifold_and_oriented) << r.objects[i].name;
    blade += mesh_volume(r.objects[i].mesh);
  }
  EXPECT_NEAR(blade, 0.08 * 0.025 * 0.0006, 1e-3 * 0.08 * 0.025 * 0.0006);  // the levels fill the blade
  // The stiffer levels are darker, as a graded fin's bands are.
  EXPECT_LT(r.objects[0].display_rgba[0], r.objects[6].display_rgba[0]);
}

}  // namespace
}  // namespace finforge
