// A real consumer of the files: PrusaSlicer's command line (Debian package prusa-slicer, installed by
// scripts/setup.sh). Without it these tests fail loudly; FINFORGE_SKIP_SLICER=1 turns that into a skip.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "export/fin_export.h"
#include "support/export_designs.h"
#include "support/test_files.h"

namespace finforge {
namespace {

using testing_support::run_shell;
using testing_support::scratch_dir;

bool slicer_present() {
  return run_shell("command -v prusa-slicer").status == 0;
}

#define REQUIRE_SLICER()                                                                                   \
  do {                                                                                                     \
    if (!slicer_present()) {                                                                               \
      if (std::getenv("FINFORGE_SKIP_SLICER") != nullptr) GTEST_SKIP() << "PRUSA-SLICER NOT INSTALLED";    \
      FAIL() << "prusa-slicer is not installed: run scripts/setup.sh (or FINFORGE_SKIP_SLICER=1 to skip)"; \
    }                                                                                                      \
  } while (0)

void expect_sliceable(const std::filesystem::path& file) {
  const testing_support::CommandResult info = run_shell("timeout 120 prusa-slicer --info " + file.string());
  EXPECT_EQ(info.status, 0) << info.out;
  EXPECT_NE(info.out.find("manifold = yes"), std::string::npos) << info.out;
  EXPECT_EQ(info.out.find("manifold = no"), std::string::npos) << info.out;
  const auto gcode = file.parent_path() / (file.stem().string() + ".gcode");
  const testing_support::CommandResult slice =
      run_shell("timeout 300 prusa-slicer --export-gcode " + file.string() + " -o " + gcode.string());
  EXPECT_EQ(slice.status, 0) << slice.out;
  ASSERT_TRUE(std::filesystem::exists(gcode)) << slice.out;
  EXPECT_GT(std::filesystem::file_size(gcode), 10000u);
}

FinDesign printed_fin() {
  FinDesign d;
  d.fin.material.code = "FLX9885-DM";
  return d;
}

TEST(Slicer, AcceptsAndSlicesTheStl) {
  REQUIRE_SLICER();
  const auto dir = scratch_dir("slicer_stl");
  ExportOptions o;
  parse_holes("2x2mm@10mm", "--holes", o.tab);
  export_stl(printed_fin(), o, default_material_database(), (dir / "fin.stl").string(), false);
  expect_sliceable(dir / "fin.stl");
}

TEST(Slicer, AcceptsAndSlicesThe3mf) {
  REQUIRE_SLICER();
  const auto dir = scratch_dir("slicer_3mf");
  ExportOptions o;
  parse_holes("2x2mm@10mm", "--holes", o.tab);
  export_3mf({printed_fin()}, o, default_material_database(), (dir / "fin.3mf").string());
  expect_sliceable(dir / "fin.3mf");
}

// A graded fin: every file manifold and sliceable. PrusaSlicer's command line loads a 3MF components
// object as separate objects (prusa3d/PrusaSlicer#11474: no option to load it as one multi-part
// object); the part structure itself is checked by reading the file back (graded_export_test).
TEST(Slicer, AcceptsAndSlicesAGradedFinsFiles) {
  REQUIRE_SLICER();
  const auto dir = scratch_dir("slicer_graded");
  const ExportOptions o = testing_support::with_holes();
  export_3mf({testing_support::graded_fin()}, o, default_material_database(), (dir / "fin.3mf").string());
  export_stl(testing_support::graded_fin(), o, default_material_database(), (dir / "fin.stl").string(),
             false);
  expect_sliceable(dir / "fin.3mf");
  for (const char* name :
       {"fin.stl", "fin_FLX9895-DM.stl", "fin_FLX9885-DM.stl", "fin_FLX9870-DM.stl", "fin_tab_RGD835.stl"}) {
    const testing_support::CommandResult info =
        run_shell("timeout 120 prusa-slicer --info " + (dir / name).string());
    EXPECT_NE(info.out.find("manifold = yes"), std::string::npos) << name << info.out;
    EXPECT_EQ(info.out.find("manifold = no"), std::string::npos) << name << info.out;
  }
  expect_sliceable(dir / "fin.stl");
}

}  // namespace
}  // namespace finforge
