#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_support.h"

namespace finforge {
namespace {

using testing_support::read_text;
using testing_support::run_finforge;
using testing_support::scratch_dir;

// A design bound to FLX9885-DM in `dir`, with `edit` applied to its fin section.
std::string bound_design(const std::filesystem::path& dir, const std::string& name,
                         const nlohmann::json& edit) {
  auto d = nlohmann::json::parse(read_text(FINFORGE_SOURCE_DIR "/examples/printed_fin.json"));
  d["fin"]["material"] = "FLX9885-DM";
  d["fin"].erase("youngs_modulus_gpa");  // bound: the database's values
  for (const auto& [k, v] : edit.items()) d["fin"][k] = v;
  const auto path = (dir / name).string();
  std::ofstream(path) << d.dump(2);
  return path;
}

// A voxel stack needs a J-series printer: on the Connex it is refused naming the printer, exit 2, nothing
// written; on the J850 it is written and read back.
TEST(CliExport, AVoxelStackOnAPrinterWithoutVoxelsIsRefusedAndOnTheJ850Written) {
  const auto dir = scratch_dir("cli_voxel");
  const std::string design = FINFORGE_SOURCE_DIR "/examples/voxel_graded_fin.json";
  const std::string j850 = FINFORGE_SOURCE_DIR "/materials/j850_printer.json";
  const auto connex = run_finforge("export " + design + " --format voxel --resins FLX2040,RGD835 --out " +
                                   (dir / "connex").string());
  EXPECT_EQ(connex.status, 2) << connex.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "connex"));
  const auto ok = run_finforge("export " + design + " --format voxel --printer " + j850 + " --out " +
                               (dir / "j850").string());
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(ok.out.find("read back: the fin as printed swims"), std::string::npos) << ok.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "j850" / "manifest.json"));
  const auto unloaded = run_finforge("export " + design + " --format voxel --printer " + j850 +
                                     " --resins FLX2040,RGD875 --out " + (dir / "other").string());
  EXPECT_EQ(unloaded.status, 2);
  EXPECT_NE(unloaded.err.find("fin.voxel_field.resins"), std::string::npos) << unloaded.err;
  // The stack's folder has the same part as discrete levels; so does a 3MF of the fin on its own ...
  EXPECT_TRUE(std::filesystem::exists(dir / "j850" / "levels.3mf"));
  const auto levels = run_finforge("export " + design + " --format 3mf --printer " + j850 + " --out " +
                                   (dir / "v.3mf").string());
  ASSERT_EQ(levels.status, 0) << levels.err;
  EXPECT_NE(levels.out.find("as levels (7 bands, phi in steps of 0.1)"), std::string::npos) << levels.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "v.3mf"));
  // ... but a voxel blend is no catalogue grade: an STL of it is refused, naming the field.
  const auto mesh = run_finforge("export " + design + " --format stl --printer " + j850 + " --out " +
                                 (dir / "v.stl").string());
  EXPECT_EQ(mesh.status, 2);
  EXPECT_NE(mesh.err.find("fin.voxel_field: a voxel-graded fin prints as a voxel stack"), std::string::npos)
      << mesh.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "v.stl"));
}

TEST(CliExport, PlateOfSeveralDesignsIsOne3mf) {
  const auto dir = scratch_dir("cli_plate");
  const auto a = bound_design(dir, "a.json", nlohmann::json::object());
  const auto b = bound_design(dir, "b.json", {{"material", "FLX980"}, {"length_cm", 12.0}});
  // TangoBlackPlus FLX980 and VeroWhitePlus loaded, as the paper's printer was.
  const auto r = run_finforge("export " + a + " " + b +
                              " --format 3mf --resins FLX980,RGD835 --holes 2x2mm@10mm --out " +
                              (dir / "plate.3mf").string());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* s : {"fin1 blade: FLX9885-DM", "fin1 tab: RGD835", "fin2 blade: FLX980", "fin2 tab"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "plate.3mf"));
}

struct BadExport {
  nlohmann::json fin_edit;
  std::string flags;
  std::string names;
};

void PrintTo(const BadExport& b, std::ostream* os) {
  *os << b.fin_edit.dump() << ' ' << b.flags;
}

class CliExportBadInput : public testing::TestWithParam<BadExport> {};

TEST_P(CliExportBadInput, OneLineErrorExitTwoNothingWritten) {
  const auto dir = scratch_dir("cli_export_bad");
  const auto design = bound_design(dir, "d.json", GetParam().fin_edit);
  const auto out = dir / "out.file";
  const auto r = run_finforge("export " + design + " " + GetParam().flags + " --out " + out.string());
  EXPECT_ONE_LINE_ERROR(r, GetParam().names);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);  // only the design
}

INSTANTIATE_TEST_SUITE_P(
    EveryKind, CliExportBadInput,
    testing::Values(
        BadExport{{{"thickness_mm", 0.0}}, "--format stl", "fin.thickness_mm: 0"},
        BadExport{{{"thickness_mm", 0.3}}, "--format 3mf", "thinner than the printer's minimum feature"},
        BadExport{{}, "--tab-thickness 250mm", "--tab-thickness: 250 mm is taller"},
        BadExport{{}, "--holes 1x9.5mm@0mm", "--holes: 9.5 mm holes in a 10 mm long tab would cut it in two"},
        BadExport{{}, "--holes 2x4mm@4mm", "would join them"}, BadExport{{}, "--holes 2xmm@4mm", "--holes"},
        BadExport{{{"material", "NOPE"}}, "", "fin.material: 'NOPE' is not in the materials database"},
        BadExport{{}, "--format obj", "--format: 'obj'"},
        BadExport{{}, "--tab-material NOPE", "--tab-material: 'NOPE'"},
        BadExport{{{"length_cm", 40.0}}, "", "larger than the tray"}));

}  // namespace
}  // namespace finforge
