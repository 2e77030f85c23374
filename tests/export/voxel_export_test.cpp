// Voxel-graded fins: the blend model's ends and percolation, a field simulated like any graded fin, the
// layer stack at the printer's pitch (one PNG a layer, the part's box, the rigid fraction per chord bin
// within 2 % of the target), read back to a fin within 1 % of the design's speed, the same bytes for a seed.
#include "export/voxel_export.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/json_reader.h"
#include "materials/material_database.h"
#include "sim/design_io.h"
#include "sim/simulation.h"
#include "support/test_files.h"

namespace finforge {
namespace {

using testing_support::read_text;
using testing_support::scratch_dir;

const MaterialDatabase& j850() {
  static const MaterialDatabase db =
      read_material_database("", FINFORGE_SOURCE_DIR "/materials/j850_printer.json");
  return db;
}

FinDesign voxel_fin() {
  return read_design_file(FINFORGE_SOURCE_DIR "/examples/voxel_graded_fin.json", &j850());
}

TEST(VoxelBlend, EndsAreTheResinsTheMiddlePercolatesAndTheRangeHoldsTheNominal) {
  const VoxelField& f = voxel_fin().fin.voxel_field;
  EXPECT_EQ(blend_material(f, 0.0).youngs_modulus_pa, f.soft.youngs_modulus_pa);
  EXPECT_EQ(blend_material(f, 1.0).youngs_modulus_pa, f.rigid.youngs_modulus_pa);
  double last = 0;
  for (int k = 0; k <= 20; ++k) {
    const FinMaterial m = blend_material(f, k / 20.0);
    EXPECT_GT(m.youngs_modulus_pa, last);  // monotone
    EXPECT_LE(m.modulus_min_pa, m.youngs_modulus_pa);
    EXPECT_GE(m.modulus_max_pa, m.youngs_modulus_pa);
    last = m.youngs_modulus_pa;
  }
  // Below the percolation threshold the rigid resin barely stiffens the soft one; far above it the blend
  // approaches the rule of mixtures. So phi = 0.2 is far below (1 - phi) Es + phi Er.
  const double mixed = 0.8 * f.soft.youngs_modulus_pa + 0.2 * f.rigid.youngs_modulus_pa;
  EXPECT_LT(blend_material(f, 0.2).youngs_modulus_pa, 0.05 * mixed);
  EXPECT_EQ(blend_material(f, 0.5).density_kg_m3, 0.5 * (f.soft.density_kg_m3 + f.rigid.density_kg_m3));
}

TEST(VoxelBlend, AFieldOfOneFractionSwimsAsTheUniformFinOfThatBlend) {
  FinDesign field = voxel_fin();
  for (FieldPoint& p : field.fin.voxel_field.points) p.rigid_fraction = 0.7;
  FinDesign uniform = field;
  uniform.fin.voxel_field = {};
  uniform.fin.material = blend_material(field.fin.voxel_field, 0.7);
  EXPECT_EQ(simulate(make_model(field)).mean_speed_m_s, simulate(make_model(uniform)).mean_speed_m_s);
}

TEST(VoxelBlend, AFractionOutsideZeroToOneAndAResinOffThePrinterAreRefusedNamingTheField) {
  nlohmann::json d = read_json_file(FINFORGE_SOURCE_DIR "/examples/voxel_graded_fin.json");
  d["fin"]["voxel_field"]["points"][1]["rigid_fraction"] = 1.2;
  try {
    design_from_json(d, "d.json", &j850());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fin.voxel_field.points[1].rigid_fraction: 1.2 is out of range"),
              std::string::npos)
        << e.what();
  }
  // The Connex350 is loaded with Tango, not Agilus30.
  EXPECT_THROW(
      read_design_file(FINFORGE_SOURCE_DIR "/examples/voxel_graded_fin.json", &default_material_database()),
      InputError);
}

// A control point given by the modulus it should have: the blend model inverted, so the fin is the one
// of that fraction; a modulus the two resins cannot blend to, or both keys, is refused naming the field.
TEST(VoxelBlend, APointGivenByItsModulusIsTheFractionWhoseBlendHasIt) {
  const FinDesign by_fraction = voxel_fin();
  const VoxelField& f = by_fraction.fin.voxel_field;
  nlohmann::json d = read_json_file(FINFORGE_SOURCE_DIR "/examples/voxel_graded_fin.json");
  const double target_mpa = blend_material(f, 0.6).youngs_modulus_pa / 1e6;
  d["fin"]["voxel_field"]["points"][1].erase("rigid_fraction");
  d["fin"]["voxel_field"]["points"][1]["modulus_mpa"] = target_mpa;
  const FinDesign by_modulus = design_from_json(d, "d.json", &j850());
  const double phi = by_modulus.fin.voxel_field.points[1].rigid_fraction;
  EXPECT_NEAR(phi, 0.6, 1e-9);
  EXPECT_NEAR(blend_material(f, phi).youngs_modulus_pa / 1e6, target_mpa, 1e-9 * target_mpa);
  EXPECT_NEAR(simulate(make_model(by_modulus)).mean_speed_m_s,
              simulate(make_model(by_fraction)).mean_speed_m_s,
              1e-6 * simulate(make_model(by_fraction)).mean_speed_m_s);
  const auto error_of = [&](const nlohmann::json& point) {
    nlohmann::json bad = d;
    bad["fin"]["voxel_field"]["points"][1] = point;
    try {
      design_from_json(bad, "d.json", &j850());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string above = error_of({{"chord_fraction", 0.5}, {"modulus_mpa", 5000}});
  EXPECT_NE(above.find("fin.voxel_field.points[1].modulus_mpa: 5000 is out of range"), std::string::npos)
      << above;
  EXPECT_NE(above.find("MPa: the blend of FLX2040 and RGD835 from phi 0 to 1"), std::string::npos) << above;
  const std::string both = error_of({{"chord_fraction", 0.5}, {"modulus_mpa", 50}, {"rigid_fraction", 0.5}});
  EXPECT_NE(both.find("points[1].modulus_mpa: given beside rigid_fraction"), std::string::npos) << both;
  const std::string neither = error_of({{"chord_fraction", 0.5}});
  EXPECT_NE(neither.find("points[1].rigid_fraction: missing"), std::string::npos) << neither;
}

TEST(VoxelStack, OneLayerAPngAtThePitchTheFractionWrittenAndTheFinReadBack) {
  const FinDesign d = voxel_fin();
  VoxelStackOptions o;
  o.tab.hole_count = 2, o.tab.hole_diameter_m = 1.5e-3, o.tab.hole_spacing_m = 7e-3;
  const auto dir = scratch_dir("voxel_stack");
  const VoxelStackSummary s = export_voxel_stack(d, o, (dir / "a").string());
  EXPECT_EQ(s.width_px, static_cast<int>(std::ceil((0.08 + 0.010) / o.pitch_x_m - 1e-9)));  // tab + chord
  EXPECT_EQ(s.height_px, static_cast<int>(std::ceil(0.025 / o.pitch_y_m - 1e-9)));
  EXPECT_EQ(s.layers, static_cast<int>(std::ceil(0.003 / o.layer_m - 1e-9)));  // the 3 mm tab is the thickest
  EXPECT_EQ(s.files.size(), static_cast<std::size_t>(s.layers) + 1);
  const VoxelStackReadBack back = read_voxel_stack((dir / "a").string());
  EXPECT_EQ(back.layers, s.layers);
  ASSERT_EQ(back.bin_fraction.size(), s.bin_target.size());
  for (std::size_t b = 0; b < back.bin_fraction.size(); ++b)
    EXPECT_NEAR(back.bin_fraction[b], s.bin_target[b], 0.02) << "chord bin " << b;
  const double designed = simulate(make_model(d)).mean_speed_m_s;
  const double printed = simulate(make_model(design_from_stack(d, back))).mean_speed_m_s;
  EXPECT_NEAR(printed / designed, 1.0, 0.01);
  // The same seed writes the same bytes; another seed another dither.
  export_voxel_stack(d, o, (dir / "b").string());
  EXPECT_EQ(read_text(dir / "a" / "layer_0056.png"), read_text(dir / "b" / "layer_0056.png"));
  o.seed = 2;
  export_voxel_stack(d, o, (dir / "c").string());
  EXPECT_NE(read_text(dir / "a" / "layer_0056.png"), read_text(dir / "c" / "layer_0056.png"));
}

TEST(VoxelStack, ADesignWithoutAFieldIsRefused) {
  const auto dir = scratch_dir("voxel_none");
  EXPECT_THROW(export_voxel_stack(FinDesign{}, VoxelStackOptions{}, dir.string()), InputError);
}

}  // namespace
}  // namespace finforge
