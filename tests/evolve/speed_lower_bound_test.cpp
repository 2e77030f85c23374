// The lower-confidence-bound fitness: the low end of the calibrated 95 % steady-speed interval, so that a
// fast but uncertain fin ranks below one the tank is likely to confirm.
#include <gtest/gtest.h>

#include "evolve/experiment.h"
#include "materials/speed_interval.h"
#include "sim/design_io.h"

namespace finforge {
namespace {

// A printable experiment (material and thickness genes) on the paper fin, calibrated with a drag
// uncertainty of `log_sd` and a model gap of `gap`.
ExperimentDef lcb_experiment(double log_sd, double gap, const std::string& fitness = "speed_lower_bound") {
  FinDesign base;
  base.simulation.duration_s = 6.0;
  base.calibration = CalibrationDef{{"surge_drag_coefficient"}, {log_sd * log_sd}, gap, 6, "test"};
  nlohmann::json j{{"algorithm", "genetic"},
                   {"runs", 1},
                   {"population", 4},
                   {"generations", 1},
                   {"fitness", fitness},
                   {"printable", true},
                   {"genes",
                    {{{"name", "material"}, {"mutation_variance", 1.0}},
                     {{"name", "thickness_mm"}, {"min", 0.6}, {"max", 2.5}, {"mutation_variance", 0.04}}}},
                   {"design", design_to_json(base)}};
  return experiment_from_json(j, "test", shared_default_material_database());
}

TEST(SpeedLowerBound, IsTheLowEndOfTheCalibratedIntervalOfTheDesign) {
  const ExperimentDef e = lcb_experiment(0.2, 0.03);
  const FinProblem problem(e);
  const Genes genes{static_cast<double>(e.materials.size() / 2), 1.2};
  const Evaluation lcb = problem.evaluate(genes);
  ASSERT_TRUE(lcb.valid);
  const FinDesign design = apply_genes(e, genes);
  const SpeedInterval s = predict_speed_interval(default_material_database(), design);
  EXPECT_EQ(lcb.fitness, s.low_cm_s);
  EXPECT_LT(lcb.fitness, s.nominal_cm_s);
  // The same genes ranked by steady speed: the nominal.
  const Evaluation steady = FinProblem(lcb_experiment(0.2, 0.03, "steady_speed")).evaluate(genes);
  EXPECT_DOUBLE_EQ(steady.fitness, s.nominal_cm_s);
}

TEST(SpeedLowerBound, FallsAsTheCalibrationGrowsLessCertain) {
  const Genes genes{3.0, 1.0};
  double previous = 1e9;
  for (const double log_sd : {0.0, 0.1, 0.3, 0.6}) {
    const double v = FinProblem(lcb_experiment(log_sd, 0.0)).evaluate(genes).fitness;
    EXPECT_LT(v, previous) << log_sd;
    previous = v;
  }
}

TEST(SpeedLowerBound, PrefersTheFinWithTheNarrowerIntervalWhenTheNominalsAreClose) {
  // Over every material at 1 mm: the LCB's best is never faster nominally than the steady-speed best,
  // and when they differ, the LCB's has the narrower interval.
  const ExperimentDef e = lcb_experiment(0.15, 0.05);
  const FinProblem lcb(e);
  std::size_t best_lcb = 0, best_nominal = 0;
  std::vector<SpeedInterval> s;
  for (std::size_t m = 0; m < e.materials.size(); ++m) {
    s.push_back(predict_speed_interval(default_material_database(), apply_genes(e, {double(m), 1.0})));
    if (s[m].low_cm_s > s[best_lcb].low_cm_s) best_lcb = m;
    if (s[m].nominal_cm_s > s[best_nominal].nominal_cm_s) best_nominal = m;
  }
  EXPECT_EQ(lcb.evaluate({double(best_lcb), 1.0}).fitness, s[best_lcb].low_cm_s);
  EXPECT_LE(s[best_lcb].nominal_cm_s, s[best_nominal].nominal_cm_s);
  if (best_lcb != best_nominal) {
    EXPECT_LT(s[best_lcb].high_cm_s - s[best_lcb].low_cm_s,
              s[best_nominal].high_cm_s - s[best_nominal].low_cm_s);
  }
}

TEST(SpeedLowerBound, IsAnObjectiveNsgaIiCanTake) {
  nlohmann::json j = experiment_to_json(lcb_experiment(0.2, 0.03));
  nlohmann::json n{{"algorithm", "nsga2"},
                   {"runs", 1},
                   {"population", 8},
                   {"generations", 1},
                   {"objectives", {"steady_speed", "speed_lower_bound"}},
                   {"printable", true},
                   {"genes", j["genes"]},
                   {"design", j["design"]}};
  for (auto& g : n["genes"]) g.erase("mutation_variance");
  const ExperimentDef e = experiment_from_json(n, "test", shared_default_material_database());
  const Evaluation v = FinProblem(e).evaluate({2.0, 1.0});
  ASSERT_TRUE(v.valid);
  ASSERT_EQ(v.objectives.size(), 2u);
  EXPECT_LT(v.objectives[1], v.objectives[0]);
}

}  // namespace
}  // namespace finforge
