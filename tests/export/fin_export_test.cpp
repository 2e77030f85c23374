// Printability against the printer profile.
#include "export/fin_export.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>

#include "core/error.h"
#include "core/json_reader.h"
#include "export/mesh_files.h"
#include "sim/design_io.h"
#include "support/export_designs.h"
#include "support/test_files.h"

namespace finforge {
namespace {

using testing_support::no_tab;
using testing_support::printed_fin;
using testing_support::read_text;
using testing_support::scratch_dir;
using testing_support::with_holes;

TEST(Printability, ViolationsAreErrorsUnlessForcedAndNothingIsWritten) {
  const MaterialDatabase& db = default_material_database();
  const auto dir = scratch_dir("printability");
  const std::string path = (dir / "f.3mf").string();
  FinDesign thin = printed_fin();
  thin.fin.thickness_m = 0.0003;
  EXPECT_THROW(export_3mf({thin}, ExportOptions{}, db, path), InputError);
  ExportOptions tall;
  tall.tab.thickness_m = 0.25;
  EXPECT_THROW(export_3mf({printed_fin()}, tall, db, path), InputError);
  EXPECT_THROW(export_3mf({printed_fin("NOPE")}, ExportOptions{}, db, path), InputError);
  EXPECT_THROW(export_3mf({printed_fin("")}, ExportOptions{}, db, path), InputError);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  ExportOptions forced;
  forced.force = true;
  const ExportSummary s = export_3mf({thin}, forced, db, path);
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings.front().find("minimum feature"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(path));
}

// The Connex350 jets two resins at once: a plate that needs three is refused before anything is
// written, with the resins and a split into jobs that each print.
TEST(ResinRule, APlateNeedingThreeResinsIsRefusedWithASplitIntoJobs) {
  // No printer state (cartridges changed between jobs): the resin rule splits a plate into jobs.
  const MaterialDatabase db = default_material_database().with_loaded_resins({"any"}, "resins");
  const auto dir = scratch_dir("resins");
  const std::string path = (dir / "plate.3mf").string();
  ExportOptions o;  // tab in VeroWhitePlus RGD835
  // RGD835 + Tango (FLX980 or FLX930) and RGD835 tabs: two resins, one job.
  EXPECT_NO_THROW(export_3mf({printed_fin("RGD8510-DM"), printed_fin("FLX9885-DM")}, o, db, path));
  EXPECT_EQ(split_into_jobs({printed_fin("RGD8510-DM"), printed_fin("FLX9885-DM")}, o, db).size(), 1u);
  std::filesystem::remove(path);
  // Without tabs, add a VeroClear blend: RGD810 makes three.
  o.tab = no_tab();
  const std::vector<FinDesign> three{printed_fin("RGD8510-DM"), printed_fin("RGD8710-DM"),
                                     printed_fin("FLX9885-DM")};
  try {
    export_3mf(three, o, db, path);
    ADD_FAILURE() << "three resins accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("plate: needs 3 resins (FLX980, RGD810, RGD835)"), std::string::npos) << m;
    EXPECT_NE(m.find("job 1: fins 1, 3 (FLX980 + RGD835); job 2: fin 2 (FLX930 + RGD810)"), std::string::npos)
        << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  // A blend whose rigid resin is not the tab's: the fin alone needs three, and the error says so.
  o = ExportOptions{};
  try {
    export_3mf({printed_fin("FLX9585-DM")}, o, db, path);
    ADD_FAILURE() << "three resins accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--tab-material: RGD835 with the blade's FLX9585-DM needs 3 resins"),
              std::string::npos)
        << e.what();
  }
  o.tab.material_code = "RGD525";
  EXPECT_NO_THROW(export_3mf({printed_fin("FLX9585-DM")}, o, db, path));
  // The profile's state, FLX930 + RGD835 loaded: the VeroClear blend is refused before any job is planned.
  try {
    export_3mf(three, ExportOptions{}, default_material_database(), (dir / "loaded.3mf").string());
    ADD_FAILURE() << "a blend of an unloaded resin accepted";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("design 2: fin.material: 'RGD8710-DM' needs RGD810 + FLX930 or FLX980"),
        std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "loaded.3mf"));
}

TEST(Determinism, TheSameDesignExportsToTheSameBytes) {
  const MaterialDatabase& db = default_material_database();
  const auto dir = scratch_dir("same_bytes");
  const ExportOptions o = with_holes();
  export_3mf({printed_fin(), printed_fin("RGD8510-DM")}, o, db, (dir / "a.3mf").string());
  export_3mf({printed_fin(), printed_fin("RGD8510-DM")}, o, db, (dir / "b.3mf").string());
  export_stl(printed_fin(), o, db, (dir / "a.stl").string(), false);
  export_stl(printed_fin(), o, db, (dir / "b.stl").string(), false);
  EXPECT_EQ(read_text(dir / "a.3mf"), read_text(dir / "b.3mf"));
  EXPECT_EQ(read_text(dir / "a.stl"), read_text(dir / "b.stl"));
  // A different plate gets different UUIDs.
  export_3mf({printed_fin()}, o, db, (dir / "c.3mf").string());
  EXPECT_NE(read_text(dir / "a.3mf"), read_text(dir / "c.3mf"));
}

}  // namespace
}  // namespace finforge
