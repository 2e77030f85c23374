// `finforge run` on a voxel-graded fin for a J850: nothing matched, the fastest Connex fin of the same
// planform and gait beside it, a layer stack read back within the bounds, the reference fin as a
// part of its own, the plan and a report that says all of it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/json_reader.h"
#include "export/mesh_files.h"
#include "pipeline/pipeline.h"
#include "sim/design_io.h"
#include "support/test_files.h"

namespace finforge {
namespace {

using testing_support::read_text;
using testing_support::scratch_dir;

TEST(PipelineVoxel, EndsWithAReadBackStackAConnexComparisonAPlanAndAReport) {
  const auto dir = scratch_dir("pipeline_voxel");
  // The example's fin on a short, coarse chain: the test checks the stages, not the figures.
  nlohmann::json design = read_json_file(FINFORGE_SOURCE_DIR "/examples/voxel_graded_fin.json");
  design["fin"]["segments"] = 4;
  design["simulation"]["duration_s"] = 4.0;
  const std::filesystem::path design_path = dir.string() + "_design.json";  // not in the run's folder
  write_file_atomically(design_path.string(), design.dump());
  nlohmann::json experiment = read_json_file(FINFORGE_SOURCE_DIR "/examples/voxel_ga.json");
  experiment["design_file"] = design_path.string();
  experiment["runs"] = 1;
  experiment["population"] = 6;
  experiment["generations"] = 2;
  const nlohmann::json pipeline = {{"experiment", experiment},
                                   {"export", {{"holes", "2x2mm@10mm"}}},
                                   {"trials", {{"replicates", 2}}},
                                   {"threads", 2}};
  const auto j850 = std::make_shared<const MaterialDatabase>(
      read_material_database("", FINFORGE_SOURCE_DIR "/materials/j850_printer.json"));
  PipelineOptions o;
  o.out_dir = dir.string();
  run_pipeline(pipeline_from_json(pipeline, "pipeline.json", j850, FINFORGE_SOURCE_DIR "/examples"), o);

  const nlohmann::json matches = read_json_file((dir / "match" / "matches.json").string());
  ASSERT_TRUE(matches.at("voxel").get<bool>());
  EXPECT_EQ(matches["field"].size(), 3u);
  EXPECT_EQ(matches["resins"], nlohmann::json::array({"FLX2040", "RGD835"}));
  const nlohmann::json& connex = matches["connex"];
  EXPECT_NE(connex["printer"].get<std::string>().find("Connex"), std::string::npos);
  // A grade the Connex jets from its loaded TangoPlus and VeroWhitePlus, not a J-series resin.
  const MaterialDatabase& connex_db = default_material_database();
  ASSERT_NE(connex_db.find(connex["code"].get<std::string>()), nullptr);
  EXPECT_TRUE(connex_db.unjettable_reason(connex_db.at(connex["code"].get<std::string>())).empty());
  EXPECT_GT(connex["speed_cm_s"].get<double>(), 0.0);
  EXPECT_GT(matches["speed_cm_s"].get<double>(), 0.0);

  // The stack: one PNG per layer, the thickness over the layer height, read back near the design.
  const nlohmann::json back = read_json_file((dir / "export" / "voxel_readback.json").string());
  const FinDesign printable =
      read_design_file((dir / "match" / "printable_design.json").string(), j850.get());
  int layers = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "export" / "voxel"))
    if (e.path().extension() == ".png") ++layers;
  EXPECT_EQ(layers, back["layers"].get<int>());
  // The part's height is the tab's 3 mm (thicker than the blade), in whole layers.
  EXPECT_EQ(layers, static_cast<int>(std::ceil(
                        std::max(printable.fin.thickness_m, 3e-3) / j850->printer().voxel_layer_m - 1e-9)));
  EXPECT_LT(back["max_fraction_error"].get<double>(), 0.02);
  EXPECT_NEAR(back["printed_cm_s"].get<double>(), back["designed_cm_s"].get<double>(),
              0.01 * back["designed_cm_s"].get<double>());
  EXPECT_GE(read_3mf((dir / "export" / "fin.3mf").string()).objects.size(), 2u);  // levels and the tab
  EXPECT_TRUE(std::filesystem::exists(dir / "export" / "reference.3mf"));
  EXPECT_FALSE(std::filesystem::exists(dir / "export" / "trial_set.3mf"));  // two jobs, said so

  const nlohmann::json plan = read_json_file((dir / "trials" / "plan.json").string());
  ASSERT_EQ(plan["fins"].size(), 2u);
  EXPECT_NE(plan["fins"][0]["part"].get<std::string>().find("voxels"), std::string::npos);
  const std::string report = read_text(dir / "report.html");
  EXPECT_NE(report.find("the evolved voxel field"), std::string::npos);
  EXPECT_NE(report.find("Against a Connex"), std::string::npos);
  EXPECT_NE(report.find("stiffness profile EI(s)"), std::string::npos);
}

}  // namespace
}  // namespace finforge
