// One STL per material, for every fin and every plate: the files a printer's software takes one material
// each, in the frame of the united fin or of the 3MF plate.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "core/error.h"
#include "export/fin_export.h"
#include "export/mesh_files.h"
#include "support/export_designs.h"
#include "support/test_files.h"

namespace finforge {
namespace {

using testing_support::graded_fin;
using testing_support::printed_fin;
using testing_support::scratch_dir;
using testing_support::with_holes;

double volume_of(const std::filesystem::path& file) {
  return mesh_volume(read_stl(file.string()));
}

TEST(MaterialStl, AUniformFinGetsABladeAndATabFileThatMakeUpTheWhole) {
  const auto dir = scratch_dir("uniform_material_stl");
  const ExportSummary s =
      export_stl(printed_fin(), with_holes(), default_material_database(), (dir / "fin.stl").string(), false);
  const TriangleMesh blade = read_stl((dir / "fin_FLX9885-DM.stl").string());
  const TriangleMesh tab = read_stl((dir / "fin_tab_RGD835.stl").string());
  EXPECT_EQ(check_solid(blade).failure(), "");
  EXPECT_EQ(check_solid(tab).failure(), "");
  // The blade is 80 x 25 x 1 mm behind the 10 mm tab, in the united file's frame.
  const auto b = mesh_bounds(blade);
  EXPECT_NEAR(b[0], 0.010, 1e-7);
  EXPECT_NEAR(b[3], 0.090, 1e-7);
  EXPECT_NEAR(mesh_volume(blade), 0.08 * 0.025 * 0.001, 1e-3 * 0.08 * 0.025 * 0.001);
  EXPECT_NEAR(mesh_bounds(tab)[3], 0.010, 1e-7);
  const double whole = volume_of(dir / "fin.stl");
  EXPECT_NEAR(mesh_volume(blade) + mesh_volume(tab), whole, 1e-6 * whole);
  EXPECT_EQ(s.bodies.size(), 3u);  // the whole fin and its two files
}

TEST(MaterialStl, AFinWithoutAMaterialGetsOnlyTheWholeSolid) {
  const auto dir = scratch_dir("bare_material_stl");
  export_stl(printed_fin(""), ExportOptions{}, default_material_database(), (dir / "fin.stl").string(),
             false);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
}

TEST(MaterialStl, APlateGetsOneFilePerFinAndMaterialWhereThe3mfPlacesThem) {
  const auto dir = scratch_dir("plate_material_stl");
  ExportOptions o = with_holes();
  o.object_names = {"K", "Q"};  // a blind plan's codes
  const std::vector<FinDesign> plate{printed_fin(), graded_fin()};
  const MaterialDatabase& db = default_material_database();
  export_3mf(plate, o, db, (dir / "plate.3mf").string());
  export_plate_stl(plate, o, db, (dir / "plate.stl").string(), false);
  EXPECT_FALSE(std::filesystem::exists(dir / "plate.stl"));
  const ReadThreeMf r = read_3mf((dir / "plate.3mf").string());
  // Every 3MF body lies inside the STL of its fin and material; the STLs hold nothing else.
  std::map<std::string, double> expected;
  for (const auto& object : r.objects) {
    const std::string fin = object.name.substr(0, object.name.find(' '));
    const bool tab = object.name.find(" tab") != std::string::npos;
    expected[fin + (tab ? "_tab_" : "_") + object.material_name] += mesh_volume(object.mesh);
  }
  ASSERT_EQ(expected.size(), 6u);  // K: blade, tab; Q: three bands, tab
  for (const auto& [name, volume] : expected) {
    const auto file = dir / ("plate_" + name + ".stl");
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    EXPECT_NEAR(volume_of(file), volume, 1e-6 * volume) << file;
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 7);  // with plate.3mf
  // The second fin stands beside the first on the tray, as in the 3MF.
  const auto k = mesh_bounds(read_stl((dir / "plate_K_FLX9885-DM.stl").string()));
  const auto q = mesh_bounds(read_stl((dir / "plate_Q_FLX9870-DM.stl").string()));
  EXPECT_GT(q[1], k[4]);
}

TEST(MaterialStl, APlateWithAResinThePrinterHasNotLoadedWritesNothing) {
  const auto dir = scratch_dir("plate_material_stl_resins");
  const FinDesign third = printed_fin("FLX9595-DM");  // Tango + RGD525: the printer has RGD835 loaded
  try {
    export_plate_stl({printed_fin(), third}, ExportOptions{}, default_material_database(),
                     (dir / "plate.stl").string(), false);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("design 2: fin.material: 'FLX9595-DM' needs"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace finforge
