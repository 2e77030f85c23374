// STL and 3MF files, written and read back.
#include "export/mesh_files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>

#include "core/error.h"
#include "core/json_reader.h"
#include "export/fin_export.h"
#include "sim/design_io.h"
#include "support/export_designs.h"
#include "support/test_files.h"

namespace finforge {
namespace {

using testing_support::printed_fin;
using testing_support::read_text;
using testing_support::scratch_dir;
using testing_support::with_holes;

TEST(StlFile, BinaryReadsBackWithRightNormalsSizeAndVolume) {
  const auto dir = scratch_dir("stl");
  const std::string path = (dir / "fin.stl").string();
  const ExportSummary s = export_stl(printed_fin(), with_holes(), default_material_database(), path, false);
  const std::string bytes = read_text(path);
  std::uint32_t facets = 0;
  std::memcpy(&facets, bytes.data() + 80, 4);
  ASSERT_EQ(bytes.size(), 84u + 50u * facets);
  for (std::uint32_t i = 0; i < facets; ++i) {
    float f[12];
    std::memcpy(f, bytes.data() + 84 + 50 * i, sizeof f);
    const double e1[3] = {f[6] - f[3], f[7] - f[4], f[8] - f[5]},
                 e2[3] = {f[9] - f[3], f[10] - f[4], f[11] - f[5]};
    double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                   e1[0] * e2[1] - e1[1] * e2[0]};
    const double len = std::hypot(n[0], n[1], n[2]);
    ASSERT_GT(len, 0.0) << "degenerate facet " << i;
    EXPECT_NEAR(f[0] * n[0] / len + f[1] * n[1] / len + f[2] * n[2] / len, 1.0, 1e-4) << "facet " << i;
  }
  const TriangleMesh back = read_stl(path);
  EXPECT_EQ(back.triangles.size(), facets);
  const auto b = mesh_bounds(back);  // mm on disk, m here: 90 x 25 x 3 mm with the tab
  EXPECT_NEAR(b[3] - b[0], 0.09, 1e-6);
  EXPECT_NEAR(b[4] - b[1], 0.025, 1e-6);
  EXPECT_NEAR(b[5] - b[2], 0.003, 1e-6);
  EXPECT_NEAR(b[0], 0.0, 1e-9);
  const double analytic = 0.08 * 0.025 * 0.001 + 0.01 * 0.025 * 0.003 - 2 * std::numbers::pi * 1e-6 * 0.003;
  EXPECT_NEAR(mesh_volume(back) / analytic, 1.0, 1e-3);
  EXPECT_EQ(check_solid(back).failure(), "");
  EXPECT_FALSE(s.warnings.empty());  // an STL carries no material, and says so
}

TEST(StlFile, AsciiReadsBackToTheSameSolid) {
  const auto dir = scratch_dir("stl_ascii");
  const std::string path = (dir / "fin.stl").string();
  export_stl(printed_fin(), ExportOptions{}, default_material_database(), path, true);
  EXPECT_EQ(read_text(path).rfind("solid", 0), 0u);
  const TriangleMesh back = read_stl(path);
  EXPECT_NEAR(mesh_volume(back) / (0.08 * 0.025 * 0.001 + 0.01 * 0.025 * 0.003), 1.0, 1e-3);
}

TEST(ThreeMfFile, ReadsBackWithUnitsMaterialsObjectsAndMetadata) {
  const auto dir = scratch_dir("3mf");
  const std::string path = (dir / "fin.3mf").string();
  const MaterialDatabase& db = default_material_database();
  export_3mf({printed_fin()}, with_holes(), db, path);
  const ReadThreeMf r = read_3mf(path);
  EXPECT_EQ(r.unit, 1);  // millimetre
  ASSERT_EQ(r.objects.size(), 2u);
  EXPECT_EQ(r.build_items, 2);
  EXPECT_EQ(r.objects[0].name, "fin1 blade");
  EXPECT_EQ(r.objects[0].material_name, "FLX9885-DM");
  EXPECT_EQ(r.objects[1].name, "fin1 tab");
  EXPECT_EQ(r.objects[1].material_name, "RGD835");
  for (const auto& o : r.objects) {
    EXPECT_TRUE(o.lib3mf_manifold_and_oriented) << o.name;
    EXPECT_EQ(check_solid(o.mesh).failure(), "") << o.name;
    EXPECT_EQ(o.display_rgba[3], 255) << o.name;
    const Material& m = db.at(o.material_name);
    EXPECT_EQ(o.display_rgba[0], std::lround(m.display_rgb[0] * 255)) << o.name;
  }
  EXPECT_NEAR(mesh_volume(r.objects[0].mesh), 0.08 * 0.025 * 0.001, 1e-10);
  EXPECT_NE(r.metadata.at("Application").find(FINFORGE_VERSION), std::string::npos);
  const auto designs = parse_json_text(r.metadata.at("Description"), "metadata");
  ASSERT_EQ(designs.size(), 1u);
  EXPECT_EQ(designs[0]["fin"]["material"], "FLX9885-DM");
  EXPECT_DOUBLE_EQ(designs[0]["fin"]["length_cm"].get<double>(), 8.0);
}

TEST(ThreeMfFile, PlateLaysEveryFinOnTheTrayWithoutOverlap) {
  // The paper's six fins, on a printer loaded as the paper's was: TangoBlackPlus and VeroWhitePlus.
  const MaterialDatabase db = default_material_database().with_loaded_resins({"FLX980", "RGD835"}, "resins");
  std::vector<FinDesign> set;
  for (const char* code : {"FLX980", "FLX9850-DM", "FLX9870-DM", "FLX9885-DM", "RGD8530-DM", "RGD835"}) {
    FinDesign d = printed_fin(code);
    d.fin.length_m = 0.14;  // long fins force more than one column
    set.push_back(d);
  }
  const auto dir = scratch_dir("plate");
  const std::string path = (dir / "plate.3mf").string();
  export_3mf(set, ExportOptions{}, db, path);
  const ReadThreeMf r = read_3mf(path);
  ASSERT_EQ(r.objects.size(), 12u);
  std::vector<std::array<double, 6>> boxes;
  for (const auto& o : r.objects) boxes.push_back(mesh_bounds(o.mesh));
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    EXPECT_GE(boxes[i][0], 0.0);
    EXPECT_GE(boxes[i][1], 0.0);
    EXPECT_LE(boxes[i][3], db.printer().tray_x_m);
    EXPECT_LE(boxes[i][4], db.printer().tray_y_m);
    for (std::size_t j = 0; j < i; ++j) {
      const bool apart = boxes[i][3] <= boxes[j][0] + 1e-9 || boxes[j][3] <= boxes[i][0] + 1e-9 ||
                         boxes[i][4] <= boxes[j][1] + 1e-9 || boxes[j][4] <= boxes[i][1] + 1e-9;
      EXPECT_TRUE(apart) << r.objects[i].name << " overlaps " << r.objects[j].name;
    }
  }
  EXPECT_EQ(r.objects[10].material_name, "RGD835");
}

TEST(ThreeMfFile, TooManyFinsForTheTraySaysHowManyFit) {
  std::vector<FinDesign> many(100, printed_fin());
  const auto dir = scratch_dir("plate_full");
  try {
    export_3mf(many, ExportOptions{}, default_material_database(), (dir / "p.3mf").string());
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    // 90 mm footprints in 3 columns of 11 rows (25 mm + 5 mm gaps in 330 mm).
    EXPECT_NE(std::string(e.what()).find("100 fins do not fit"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("; 33 fit"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace finforge
