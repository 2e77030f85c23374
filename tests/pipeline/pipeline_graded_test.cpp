// `finforge run` on a shaped, graded fin: the bands are recorded instead of matched, and the run ends
// with a one-part multi-material 3MF, per-material STLs, a trial plate in one job, the plan and a report
// with the stiffness profile.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/json_reader.h"
#include "export/mesh_files.h"
#include "pipeline/pipeline.h"
#include "support/test_files.h"

namespace finforge {
namespace {

using testing_support::read_text;
using testing_support::scratch_dir;

TEST(PipelineGraded, EndsWithAMultiMaterialPartPerMaterialStlsATrialPlanAndAReport) {
  nlohmann::json experiment = read_json_file(FINFORGE_SOURCE_DIR "/examples/shaped_graded_ga.json");
  experiment.erase("design");
  experiment["design_file"] = FINFORGE_SOURCE_DIR "/examples/shaped_graded_fin.json";  // 10 s, 10 segments
  experiment["runs"] = 1;
  experiment["population"] = 8;
  experiment["generations"] = 2;
  experiment["refine"] = {{"top", 1}, {"max_segments", 20}};  // the refined best flows on (cheaply: 10, 20)
  const nlohmann::json pipeline = {
      {"experiment", experiment}, {"trials", {{"replicates", 2}}}, {"threads", 2}};
  const auto dir = scratch_dir("pipeline_graded");
  PipelineOptions o;
  o.out_dir = dir.string();
  run_pipeline(pipeline_from_json(pipeline, "pipeline.json", shared_default_material_database(),
                                  FINFORGE_SOURCE_DIR "/examples"),
               o);

  const nlohmann::json matches = read_json_file((dir / "match" / "matches.json").string());
  EXPECT_TRUE(matches.at("graded").get<bool>());
  EXPECT_EQ(matches.at("bands").size(), 3u);
  // The resins it names are the ones loaded (FLX930 + RGD835), not the data sheet's first choice of a
  // slot either Tango fills (FLX980).
  const std::string said = read_json_file((dir / "match" / "printable_design.json").string())["description"];
  EXPECT_NE(said.find("FLX930 (TangoPlus)"), std::string::npos) << said;
  EXPECT_EQ(said.find("FLX980"), std::string::npos) << said;
  const ReadThreeMf fin = read_3mf((dir / "export" / "fin.3mf").string());
  ASSERT_EQ(fin.parts.size(), 1u);
  EXPECT_GE(fin.parts[0].second.size(), 2u);  // the bands (merged where one material) and the tab
  int per_material = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "export"))
    if (e.path().filename().string().rfind("fin_", 0) == 0 && e.path().extension() == ".stl") ++per_material;
  EXPECT_GE(per_material, 2);
  EXPECT_TRUE(
      std::filesystem::exists(dir / "export" / "trial_set.3mf"));  // graded fin and reference: one job
  EXPECT_TRUE(std::filesystem::exists(dir / "trials" / "sheet.html"));
  // The plate's objects carry the sheet's blind codes: the part on the tray is the row on the sheet.
  const nlohmann::json plan = read_json_file((dir / "trials" / "plan.json").string());
  const ReadThreeMf plate = read_3mf((dir / "export" / "trial_set.3mf").string());
  for (const auto& f : plan["fins"]) {
    const std::string code = f["code"].get<std::string>();
    EXPECT_TRUE(std::any_of(plate.objects.begin(), plate.objects.end(), [&](const ReadObject& o) {
      return o.name.rfind(code + " ", 0) == 0;
    })) << code;
    // and so do its per-material STLs: each of the fin's materials in a file named by the code.
    for (const auto& o : plate.objects) {
      if (o.name.rfind(code + " ", 0) != 0) continue;
      const bool tab = o.name.find(" tab") != std::string::npos;
      const std::string stl = "trial_set_" + code + (tab ? "_tab_" : "_") + o.material_name + ".stl";
      EXPECT_TRUE(std::filesystem::exists(dir / "export" / stl)) << stl;
    }
  }
  // The key describes the graded part: every band, both spans, both thicknesses, a non-zero range.
  const nlohmann::json& graded = plan["fins"][0];
  const std::string part = graded["part"].get<std::string>();
  EXPECT_EQ(std::count(part.begin(), part.end(), '%'), 3) << part;
  EXPECT_NE(part.find(" -> "), std::string::npos) << part;
  EXPECT_GT(graded["predicted_max_cm_s"].get<double>(), graded["predicted_min_cm_s"].get<double>());
  const std::string report = read_text(dir / "report.html");
  EXPECT_NE(report.find("the evolved bands"), std::string::npos);
  EXPECT_NE(report.find("stiffness profile EI(s)"), std::string::npos);
}

}  // namespace
}  // namespace finforge
