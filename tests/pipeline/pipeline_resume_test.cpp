// `finforge run` in-process: a stage that fails keeps what the earlier stages wrote, and a resume
// skips them and ends with the same files as a run that never failed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/output_lock.h"
#include "pipeline/pipeline.h"
#include "support/test_files.h"

namespace finforge {
namespace {

using testing_support::read_text;
using testing_support::scratch_dir;

nlohmann::json quick_pipeline(double tab_thickness_mm) {
  return {{"experiment_file", FINFORGE_SOURCE_DIR "/examples/quick.json"},
          {"export", {{"tab_thickness_mm", tab_thickness_mm}}},
          {"trials", {{"replicates", 2}}},
          {"threads", 2}};
}

TEST(PipelineResume, AfterAFailedExportSkipsDoneStagesAndMatchesAnUninterruptedRun) {
  const auto dir = scratch_dir("pipeline_resume");
  PipelineOptions straight;
  straight.out_dir = (dir / "straight").string();
  run_pipeline(pipeline_from_json(quick_pipeline(3), "pipeline.json", shared_default_material_database()),
               straight);

  // Bad settings of a later stage are refused before the evolution.
  EXPECT_THROW(pipeline_from_json(quick_pipeline(250), "pipeline.json", shared_default_material_database()),
               InputError);
  // A fault in the middle: the export folder's name is taken by a file.
  PipelineOptions cut;
  cut.out_dir = (dir / "cut").string();
  { const OutputFolderLock mark(cut.out_dir, "--out"); }  // finforge's folder, as a first run leaves it
  std::ofstream(dir / "cut" / "export") << "in the way";
  EXPECT_THROW(
      run_pipeline(pipeline_from_json(quick_pipeline(3), "pipeline.json", shared_default_material_database()),
                   cut),
      std::runtime_error);
  EXPECT_TRUE(std::filesystem::exists(dir / "cut" / "match" / "printable_design.json"));
  EXPECT_EQ(read_text(dir / "cut" / "export"),
            "in the way");                          // a file finforge did not write is never deleted
  std::filesystem::remove(dir / "cut" / "export");  // the user moves it away

  cut.resume = true;
  const PipelineResult resumed = run_pipeline(
      pipeline_from_json(quick_pipeline(3), "pipeline.json", shared_default_material_database()), cut);
  EXPECT_EQ(resumed.stages_skipped, (std::vector<std::string>{"evolve", "match"}));
  EXPECT_EQ(resumed.stages_run, (std::vector<std::string>{"export", "trials", "report"}));
  for (const char* file : {"evolve/results.json", "evolve/history.csv", "match/matches.json",
                           "export/fin.stl", "trials/plan.csv"}) {
    const std::string expected = read_text(dir / "straight" / file);
    EXPECT_FALSE(expected.empty()) << file;
    EXPECT_EQ(read_text(dir / "cut" / file), expected) << file;
  }
  // A resume after the trial settings changed re-runs from the trials stage, and says so.
  std::vector<std::string> lines;
  cut.on_progress = [&](const std::string& line) { lines.push_back(line); };
  nlohmann::json changed = quick_pipeline(3);
  changed["trials"]["replicates"] = 3;
  const PipelineResult rerun =
      run_pipeline(pipeline_from_json(changed, "pipeline.json", shared_default_material_database()), cut);
  EXPECT_EQ(rerun.stages_run, (std::vector<std::string>{"trials", "report"}));
  EXPECT_EQ(lines.front(), "the pipeline changed since the last run: re-running from stage trials");
  EXPECT_NE(read_text(dir / "cut" / "trials" / "plan.csv"),
            read_text(dir / "straight" / "trials" / "plan.csv"));
}

TEST(PipelineLock, ASecondWriterOfTheSameFolderIsRefused) {
  const auto dir = scratch_dir("pipeline_lock");
  const OutputFolderLock first((dir / "out").string(), "--out");
  PipelineOptions o;
  o.out_dir = (dir / "out").string();
  try {
    run_pipeline(pipeline_from_json(quick_pipeline(3), "pipeline.json", shared_default_material_database()),
                 o);
    ADD_FAILURE() << "a second writer ran";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is being written by another finforge"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace finforge
