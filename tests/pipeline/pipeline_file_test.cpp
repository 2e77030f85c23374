#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <set>

#include "core/error.h"
#include "core/json_reader.h"
#include "pipeline/fin_figures.h"
#include "pipeline/pipeline.h"
#include "sim/simulation.h"
#include "sim/trajectory.h"
#include "support/test_files.h"

namespace finforge {
namespace {

// The keys of docs/commands.md's pipeline table: `section.key` in the first column.
std::set<std::string> documented_keys() {
  const std::string doc = testing_support::read_text(FINFORGE_SOURCE_DIR "/docs/commands.md");
  const auto begin = doc.find("## The pipeline file"), end = doc.find("## The design file");
  const std::string section = doc.substr(begin, end - begin);
  std::set<std::string> keys;
  const std::regex row(R"(\n\| `([a-z_.]+)` \|)");
  for (auto it = std::sregex_iterator(section.begin(), section.end(), row); it != std::sregex_iterator();
       ++it)
    keys.insert((*it)[1]);
  return keys;
}

TEST(PipelineFile, EveryKeyTheReaderKnowsIsDocumentedAndNoOther) {
  // Every section present, so that the reader asks for every key it knows.
  const nlohmann::json doc = {{"description", "keys"},
                              {"experiment_file", "paper_ga.json"},
                              {"database", nlohmann::json::object()},
                              {"match", nlohmann::json::object()},
                              {"export", nlohmann::json::object()},
                              {"trials", nlohmann::json::object()}};
  std::set<std::string> known;
  {
    const KnownKeyRecorder recorder;
    pipeline_from_json(doc, "P", shared_default_material_database(), FINFORGE_SOURCE_DIR "/examples");
    for (const std::string& k : recorder.keys())
      if (k.rfind("P.", 0) == 0) known.insert(k.substr(2));  // the experiment file's own keys aside
  }
  // A section ("trials") is documented by its keys.
  for (auto it = known.begin(); it != known.end();)
    it = known.lower_bound(*it + ".") != known.end() && known.lower_bound(*it + ".")->rfind(*it + ".", 0) == 0
             ? known.erase(it)
             : std::next(it);
  EXPECT_GT(known.size(), 20u);
  EXPECT_EQ(known, documented_keys());
}

PipelineDef graded_pipeline_with_holes(const std::string& holes) {
  const nlohmann::json doc = {{"experiment_file", "shaped_graded_ga.json"}, {"export", {{"holes", holes}}}};
  return pipeline_from_json(doc, "P", shared_default_material_database(), FINFORGE_SOURCE_DIR "/examples");
}

// The tab's holes against the roots the genome can evolve: a row no root can hold is refused before any
// evolution; one that some roots can hold makes the narrower ones infeasible.
TEST(PipelineFile, TheHoleRowBoundsTheRootsTheEvolutionMayChoose) {
  const PipelineDef p = graded_pipeline_with_holes("2x2mm@10mm");
  EXPECT_NEAR(p.experiment.min_root_span_m, 13.2e-3, 1e-12);  // 10 mm apart, 2 mm holes, 0.6 mm walls
  EXPECT_EQ(graded_pipeline_with_holes("").experiment.min_root_span_m, 0.0);
  try {
    graded_pipeline_with_holes("8x2mm@10mm");  // a 73.2 mm row; the widest root is 62.5 mm
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("P: export.holes: '8x2mm@10mm': a row of 8 holes spans 72 mm", 0), 0u) << m;
    EXPECT_NE(m.find("62.5 mm"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
}

// The tail-beat one can watch: the midline moves at the beat's own period (SMIL, no script), with a scale
// and the trailing edge's sweep and lag.
TEST(TailBeatFigure, AnimatesTheMidlineAtTheBeatPeriodWithAScale) {
  FinDesign d;
  d.fin.material.youngs_modulus_pa = 0.3e9;  // flexible: the tip lags the root
  FrameRecorder recorder;
  SimulationOptions o;
  o.observer = &recorder;
  simulate(make_model(d), o);
  const std::string svg = render_tail_beat_svg(recorder.frames(), d, 12, "beat");
  EXPECT_NE(svg.find("<animate attributeName=\"points\" dur=\"1.1111s\" repeatCount=\"indefinite\""),
            std::string::npos);
  const auto values = svg.find("values=\"");
  ASSERT_NE(values, std::string::npos);
  const std::string list = svg.substr(values, svg.find('"', values + 8) - values);
  EXPECT_EQ(std::count(list.begin(), list.end(), ';'), 12);  // 12 instants and back to the first
  EXPECT_NE(svg.find(">1 cm</text>"), std::string::npos);
  EXPECT_NE(svg.find("deg behind the root"), std::string::npos) << svg.substr(svg.find("trailing edge"), 80);
}

}  // namespace
}  // namespace finforge
