// Shaped, graded fins on the printer: one lofted body per band that shares its boundary faces with its
// neighbours, volumes equal to the analytic ones, one multi-body part in the 3MF, an STL per material,
// and the two-resin rule over every band.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "core/error.h"
#include "export/fin_export.h"
#include "export/mesh_files.h"
#include "support/export_designs.h"
#include "support/test_files.h"

namespace finforge {
namespace {

using testing_support::graded_fin;
using testing_support::scratch_dir;

// L x the integral of d h over [a, b] for the linear flare and taper: Simpson is exact for d h.
double analytic_volume(const FinDef& fin, double a, double b) {
  const auto area = [&](double s) { return span_at(fin, s) * thickness_at(fin, s); };
  return (b - a) * fin.length_m * (area(a) + 4 * area(0.5 * (a + b)) + area(b)) / 6.0;
}

std::set<std::array<double, 3>> vertices_at_x(const TriangleMesh& m, double x) {
  std::set<std::array<double, 3>> out;
  for (const auto& v : m.vertices)
    if (std::abs(v[0] - x) < 1e-12) out.insert(v);
  return out;
}

TEST(GradedSolids, BandVolumesAreAnalyticSumToTheBladeAndNeighboursShareTheirFaces) {
  const FinDef fin = graded_fin().fin;
  const GradedSolids g = build_graded_solids(fin, TabDef{});
  ASSERT_EQ(g.bands.size(), 3u);
  double sum = 0;
  for (const BandSolid& b : g.bands) {
    EXPECT_NEAR(mesh_volume(b.mesh), analytic_volume(fin, b.start_fraction, b.end_fraction), 1e-12);
    EXPECT_TRUE(check_solid(b.mesh).failure().empty());
    sum += mesh_volume(b.mesh);
  }
  EXPECT_NEAR(sum, mesh_volume(g.whole.blade), 1e-15);
  EXPECT_NEAR(mesh_volume(g.whole.blade), analytic_volume(fin, 0, 1), 1e-12);
  for (std::size_t i = 0; i + 1 < g.bands.size(); ++i) {
    const double x = g.bands[i].end_fraction * fin.length_m;
    const auto here = vertices_at_x(g.bands[i].mesh, x), next = vertices_at_x(g.bands[i + 1].mesh, x);
    EXPECT_EQ(here.size(), 4u);
    EXPECT_EQ(here, next);  // the same four corners: no gap, no overlap
  }
  EXPECT_EQ(g.bands[0].material_code, "FLX9895-DM");
  EXPECT_TRUE(g.whole.tab.has_value());
}

TEST(GradedSolids, ConsecutiveBandsOfOneMaterialAreOneBody) {
  FinDef fin = graded_fin().fin;
  fin.bands[1].material.code = fin.bands[0].material.code;
  fin.bands[1].material.youngs_modulus_pa = fin.bands[0].material.youngs_modulus_pa;
  const GradedSolids g = build_graded_solids(fin, TabDef{});
  ASSERT_EQ(g.bands.size(), 2u);
  EXPECT_DOUBLE_EQ(g.bands[0].end_fraction, 0.7);
}

TEST(GradedExport, The3mfIsOnePartOfABodyPerBandAndTheTab) {
  const auto dir = scratch_dir("graded_3mf");
  const auto path = (dir / "fin.3mf").string();
  export_3mf({graded_fin()}, testing_support::with_holes(), default_material_database(), path);
  const ReadThreeMf read = read_3mf(path);
  EXPECT_EQ(read.build_items, 1);
  ASSERT_EQ(read.parts.size(), 1u);
  EXPECT_EQ(read.parts[0].first, "fin1");
  EXPECT_EQ(read.parts[0].second,
            (std::vector<std::string>{"fin1 band1", "fin1 band2", "fin1 band3", "fin1 tab"}));
  std::vector<std::string> materials;
  for (const ReadObject& o : read.objects) {
    EXPECT_TRUE(o.lib3mf_manifold_and_oriented) << o.name;
    materials.push_back(o.material_name);
  }
  EXPECT_EQ(materials, (std::vector<std::string>{"FLX9895-DM", "FLX9885-DM", "FLX9870-DM", "RGD835"}));
  // Display colours by stiffness: the stiff root band (16.9 MPa) darker than the soft tip band (5.3 MPa).
  EXPECT_LT(read.objects[0].display_rgba[0], read.objects[2].display_rgba[0]);
  EXPECT_LT(read.objects[0].display_rgba[1], read.objects[2].display_rgba[1]);
  EXPECT_NE(read.metadata.at("Description").find("span_profile"), std::string::npos);
}

TEST(GradedExport, TheStlIsTheWholeFinAndOneFilePerMaterial) {
  const auto dir = scratch_dir("graded_stl");
  export_stl(graded_fin(), ExportOptions{}, default_material_database(), (dir / "fin.stl").string(), false);
  double bands = 0;
  for (const char* code : {"FLX9895-DM", "FLX9885-DM", "FLX9870-DM"}) {
    const auto file = dir / ("fin_" + std::string(code) + ".stl");
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    bands += mesh_volume(read_stl(file.string()));
  }
  const double tab = mesh_volume(read_stl((dir / "fin_tab_RGD835.stl").string()));
  EXPECT_NEAR(mesh_volume(read_stl((dir / "fin.stl").string())), bands + tab, 1e-3 * (bands + tab));
}

TEST(GradedExport, BandsOfTwoResinPairsAreRefusedNamingTheResins) {
  FinDesign mixed = graded_fin();
  mixed.fin.bands[2].material.code = "FLX9595-DM";  // Tango + RGD525: a third resin
  const auto dir = scratch_dir("graded_resins");
  try {
    export_3mf({mixed}, ExportOptions{}, default_material_database(), (dir / "fin.3mf").string());
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    // The printer has FLX930 + RGD835 loaded: the band needs RGD525, and the message says so.
    EXPECT_NE(
        std::string(e.what()).find("fin.bands[2].material: 'FLX9595-DM' needs FLX930 or FLX980 + RGD525"),
        std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  FinDesign unknown = graded_fin();
  unknown.fin.bands[1].material.code = "NOPE";
  try {
    export_3mf({unknown}, ExportOptions{}, default_material_database(), (dir / "fin.3mf").string());
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fin.bands[1].material"), std::string::npos) << e.what();
  }
}

TEST(GradedExport, APlateOfGradedFinsFromTwoResinPairsSplitsIntoJobs) {
  FinDesign other = graded_fin();
  for (auto& b : other.fin.bands) b.material.code = "FLX9585-DM";  // Tango + RGD525
  other.fin.bands[0].material.code = "FLX9595-DM";
  // Cartridges changed between jobs (no printer state): the plate splits by resin pair.
  const MaterialDatabase any = default_material_database().with_loaded_resins({"any"}, "resins");
  const auto jobs = split_into_jobs({graded_fin(), other, graded_fin()}, ExportOptions{}, any);
  EXPECT_EQ(jobs, (std::vector<std::vector<std::size_t>>{{0, 2}, {1}}));
}

}  // namespace
}  // namespace finforge
