// Multi-fidelity evolution: the best designs re-simulated on finer chains until converged, the reported
// figure is the converged one and best_design.json reproduces it, the same bytes for any thread count and
// after a resume, and an experiment without "refine" keeps its form.
#include "evolve/refinement.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "core/json_reader.h"
#include "evolve/evolution_runner.h"
#include "evolve/evolution_test_support.h"
#include "evolve/objectives.h"
#include "materials/material_database.h"
#include "optim/pareto.h"
#include "sim/design_io.h"
#include "sim/simulation.h"
#include "support/test_files.h"

namespace finforge {
namespace {

using testing_support::evolution_options;
using testing_support::evolution_outputs;
using testing_support::read_text;
using testing_support::scratch_dir;

// A soft fin on 3 segments: the coarse chain is far from converged, so refinement has work to do.
ExperimentDef small_refined_ga() {
  ExperimentDef e;
  GeneticParams ga;
  ga.population = 8;
  ga.generations = 2;
  e.algorithm = ga;
  e.runs = 2;
  e.seed = 5;
  e.genes = {{"youngs_modulus_gpa", 0.05, 2.0, 0.05}, {"frequency_hz", 0.8, 2.0, 0.02}};
  e.design.fin.segments = 3;
  e.design.fin.thickness_m = 0.0003;
  e.design.simulation.duration_s = 3.0;
  e.refine = {2, 0.01, 24};
  return e;
}

TEST(Refinement, TheLadderDoublesTheChainUpToTheFinest) {
  EXPECT_EQ(refinement_ladder(6, 48), (std::vector<int>{6, 12, 24, 48}));
  EXPECT_EQ(refinement_ladder(10, 48), (std::vector<int>{10, 20, 40, 48}));
  EXPECT_EQ(refinement_ladder(48, 48), (std::vector<int>{48}));
}

TEST(Refinement, TheReportedBestIsTheConvergedFigureAndItsDesignReproducesIt) {
  const auto dir = scratch_dir("refine_best");
  const ExperimentDef e = small_refined_ga();
  const EvolutionResult r = run_evolution(e, evolution_options(dir, 2));
  ASSERT_EQ(r.refined.size(), 4u);  // 2 a run
  for (const RefinedCandidate& c : r.refined) {
    ASSERT_FALSE(c.ladder.empty());
    EXPECT_EQ(c.ladder.front().segments, 3);
    EXPECT_GE(c.ladder.size(), 2u);  // 3 segments is never converged for these soft fins
    EXPECT_EQ(c.segments, c.ladder.back().segments);
    // The converged test is the rule that stopped the ladder: the last two doublings each moved it <= 1 %.
    if (c.converged) {
      ASSERT_GE(c.ladder.size(), 3u);
      for (std::size_t k = c.ladder.size() - 2; k < c.ladder.size(); ++k) {
        const double a = c.ladder[k - 1].evaluation.fitness, b = c.ladder[k].evaluation.fitness;
        EXPECT_LE(std::abs(b - a), 0.01 * b);
      }
    } else {
      EXPECT_EQ(c.segments, 24);
    }
    EXPECT_LE(c.refined.fitness, r.best.best.evaluation.fitness);  // the best is the best converged one
  }
  const nlohmann::json results = read_json_file((dir / "results.json").string());
  EXPECT_EQ(results.at("best").at("fitness_cm_s").get<double>(), r.best.best.evaluation.fitness);
  EXPECT_EQ(results.at("refinement").at("candidates").size(), 4u);
  // best_design.json is the fin on its converged chain: simulating it gives the reported figure exactly.
  const FinDesign best = read_design_file((dir / "best_design.json").string(), &default_material_database());
  EXPECT_EQ(best.fin.segments, results.at("best").at("segments").get<int>());
  EXPECT_GT(best.fin.segments, 3);
  EXPECT_EQ(best.simulation.hydro_distribution, HydroDistribution::kDistributed);
  EXPECT_EQ(best.simulation.constraint_solver, ConstraintSolver::kChain);  // the ladder's linear-time step
  EXPECT_EQ(simulate(make_model(best)).mean_speed_m_s * 100.0, r.best.best.evaluation.fitness);
  EXPECT_GT(r.simulations, r.evaluations);  // the refinement's runs are counted
}

TEST(Refinement, IdenticalForAnyThreadCountAndAfterAResume) {
  const auto one = scratch_dir("refine_t1"), three = scratch_dir("refine_t3"),
             cut = scratch_dir("refine_cut");
  run_evolution(small_refined_ga(), evolution_options(one, 1));
  run_evolution(small_refined_ga(), evolution_options(three, 3));
  EXPECT_EQ(evolution_outputs(one), evolution_outputs(three));
  EvolutionOptions first = evolution_options(cut, 2);
  first.stop_after = [](int gen) { return gen == 2; };  // killed after the last generation, before refining
  EXPECT_FALSE(run_evolution(small_refined_ga(), first).completed);
  EvolutionOptions again = evolution_options(cut, 1);
  again.resume = true;
  EXPECT_TRUE(run_evolution(small_refined_ga(), again).completed);
  EXPECT_EQ(evolution_outputs(cut), evolution_outputs(one));
}

TEST(Refinement, IsWrittenOnlyWhenOnAndRefusedWhereItCannotRun) {
  ExperimentDef e = small_refined_ga();
  EXPECT_EQ(experiment_to_json(e).at("refine").at("top").get<int>(), 2);
  const auto db = shared_default_material_database();
  EXPECT_EQ(experiment_from_json(experiment_to_json(e), "e", db).refine.max_segments, 24);
  e.refine.top = 0;
  EXPECT_FALSE(experiment_to_json(e).contains("refine"));
  const auto refused = [&](const std::string& refine, const std::string& expected) {
    nlohmann::json j = experiment_to_json(small_refined_ga());
    j["refine"] = nlohmann::json::parse(refine);
    try {
      experiment_from_json(j, "e.json", db);
      ADD_FAILURE() << refine << " was accepted";
    } catch (const InputError& err) {
      EXPECT_NE(std::string(err.what()).find(expected), std::string::npos) << err.what();
    }
  };
  refused(R"({"max_segments": 2})", "refine.max_segments: 2 is out of range (expected 3 (the design's");
  refused(R"({"max_segments": 64})", "refine.max_segments: 64");
  refused(R"({"tolerance": 0})", "refine.tolerance: 0 is out of range");
  refused(R"({"top": -1})", "refine.top: -1");
  refused(R"({"segments": 4})", "segments");
}

ExperimentDef small_refined_nsga2() {
  ExperimentDef e = small_refined_ga();
  e.algorithm = Nsga2Params{8, 2, 0.0, 20.0, 20.0, 1.0};  // the GA's population, generations and rates
  e.objectives = {ObjectiveKind::kMeanSpeed, ObjectiveKind::kMeanServoPower};
  e.refine = {3, 0.01, 24};
  return e;
}

// NSGA-II: each run's candidates come from its coarse first front; every objective must settle; the
// refined candidates are ranked again by dominance; the bytes do not depend on the thread count.
TEST(Refinement, RefinesEachRunsFirstFrontUntilEveryObjectiveSettles) {
  const auto dir = scratch_dir("refine_nsga2"), three = scratch_dir("refine_nsga2_t3");
  const ExperimentDef e = small_refined_nsga2();
  const EvolutionResult r = run_evolution(e, evolution_options(dir, 1));
  ASSERT_FALSE(r.refined.empty());
  for (const RefinedCandidate& c : r.refined) {
    ASSERT_EQ(c.coarse.evaluation.objectives.size(), 2u);
    for (const RefinedCandidate& other : r.refined) {  // candidates are non-dominated on the coarse chain
      if (other.run == c.run) {
        EXPECT_FALSE(dominates(other.coarse.evaluation.objectives, c.coarse.evaluation.objectives));
      }
    }
    if (c.converged) {
      for (std::size_t k = c.ladder.size() - 2; k < c.ladder.size(); ++k)
        for (std::size_t j = 0; j < 2; ++j) {
          const double a = c.ladder[k - 1].evaluation.objectives[j], b = c.ladder[k].evaluation.objectives[j];
          EXPECT_LE(std::abs(b - a), 0.01 * std::abs(b)) << "objective " << j;
        }
    }
    bool dominated = false;
    for (const RefinedCandidate& other : r.refined)
      dominated = dominated || (other.run == c.run && &other != &c &&
                                dominates(other.refined.objectives, c.refined.objectives));
    EXPECT_EQ(c.on_refined_front, c.refined.valid && !dominated);
  }
  const nlohmann::json results = read_json_file((dir / "results.json").string());
  const nlohmann::json& first = results.at("refinement").at("candidates").at(0);
  EXPECT_TRUE(first.at("objectives").contains("mean_servo_power_w")) << first.dump();
  EXPECT_TRUE(first.at("ladder").at(0).at("objectives").contains("mean_speed_cm_s")) << first.dump();
  EXPECT_TRUE(results.at("refinement").contains("left_the_front"));
  // The reported best is the converged first objective; its design reproduces it.
  const FinDesign best = read_design_file((dir / "best_design.json").string(), &default_material_database());
  EXPECT_EQ(simulate(make_model(best)).mean_speed_m_s * 100.0, r.best.best.evaluation.fitness);
  run_evolution(e, evolution_options(three, 3));
  EXPECT_EQ(evolution_outputs(dir, true), evolution_outputs(three, true));
}

// The reported front is the refined one: front.json's "front" holds the refined candidates that no other
// refined candidate dominates, with their figures on their own chains, and the coarse front is kept as
// "coarse_front"; the figure draws both, the coarse one in grey, with axes in units a person reads.
TEST(Refinement, TheReportedFrontIsTheRefinedCandidatesFront) {
  const auto dir = scratch_dir("refine_front");
  const ExperimentDef e = small_refined_nsga2();
  const EvolutionResult r = run_evolution(e, evolution_options(dir, 2));
  const nlohmann::json file = read_json_file((dir / "front.json").string());
  const nlohmann::json results = read_json_file((dir / "results.json").string());
  EXPECT_EQ(file.at("front"), results.at("front"));
  EXPECT_EQ(file.at("coarse_front"), results.at("coarse_front"));
  EXPECT_EQ(file.at("coarse_segments"), 3);
  ASSERT_FALSE(file.at("front").empty());
  std::vector<std::vector<double>> shown;
  for (const nlohmann::json& m : file.at("front")) {
    const double speed = m.at("objectives").at("mean_speed_cm_s").get<double>();
    const double power = m.at("objectives").at("mean_servo_power_w").get<double>();
    const auto c = std::find_if(r.refined.begin(), r.refined.end(), [&](const RefinedCandidate& k) {
      return k.coarse.genes[0] == m.at("genes").at("youngs_modulus_gpa").get<double>();
    });
    ASSERT_NE(c, r.refined.end()) << m.dump();
    EXPECT_EQ(speed, c->refined.fitness);  // the refined figure, not the coarse one
    EXPECT_EQ(m.at("segments"), c->segments);
    EXPECT_GT(c->segments, 3);
    EXPECT_EQ(m.at("converged"), c->converged);
    EXPECT_EQ(m.at("coarse_objectives").at("mean_speed_cm_s").get<double>(), c->coarse.evaluation.fitness);
    shown.push_back({speed, -power});
  }
  for (const RefinedCandidate& c : r.refined) {  // nothing refined dominates a member shown
    if (!c.refined.valid) continue;
    const std::vector<double> p = {c.refined.fitness, -objectives_in_units(e, c.refined)[1]};
    for (const auto& m : shown) EXPECT_FALSE(dominates(p, m));
  }
  EXPECT_LE(file.at("front").size(), r.refined.size());
  EXPECT_TRUE(results.contains("coarse_hypervolume"));
  const std::string svg = read_text(dir / "front.svg");
  EXPECT_NE(svg.find("coarse front, 3 segments"), std::string::npos);
  EXPECT_NE(svg.find("mean servo power, mW"), std::string::npos);
  EXPECT_NE(svg.find("refined on finer chains ("), std::string::npos);
}

}  // namespace
}  // namespace finforge
