// CMA-ES on the standard test functions: it reaches 1e-8 within the evaluations published for the
// reference implementation, handles bounds and integer genes, restarts, and is exactly reproducible.
#include "optim/cmaes.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "optim/batch_evaluator.h"
#include "optim/lockstep.h"
#include "test_functions.h"

namespace finforge {
namespace {

using testing::evaluations_to_target;
using testing::TestFunction;
using testing::TestProblem;

long median_evaluations(TestFunction f, int n, int generations) {
  std::vector<long> counts;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    CmaesParams p;
    p.generations = generations;
    Cmaes cmaes(p, seed);
    const long count = evaluations_to_target(cmaes, TestProblem(f, n), 1e-8);
    counts.push_back(count < 0 ? 1L << 40 : count);
  }
  std::sort(counts.begin(), counts.end());
  return counts[2];
}

// Ranges around the reference implementation's medians: pagmo2's cmaes (2.18, default lambda,
// sigma0 0.3, 11 seeds, [-5, 5]^n) needs 246 / 1400 evaluations on the 2-D / 10-D sphere, 5840 on the
// 10-D ellipsoid and 696 / 6180 on 2-D / 10-D Rosenbrock to reach 1e-8 (cmaes_pagmo_test checks
// the comparison itself); Hansen and Ostermeier (2001, ECJ 9(2)) report the same orders.
TEST(Cmaes, SolvesTheSphereWithinThePublishedEvaluations) {
  const long two = median_evaluations(TestFunction::kSphere, 2, 400);
  const long ten = median_evaluations(TestFunction::kSphere, 10, 400);
  EXPECT_GT(two, 150);
  EXPECT_LT(two, 450);
  EXPECT_GT(ten, 1000);
  EXPECT_LT(ten, 2000);
}

TEST(Cmaes, SolvesTheIllConditionedEllipsoidWithinThePublishedEvaluations) {
  const long ten = median_evaluations(TestFunction::kEllipsoid, 10, 2000);
  EXPECT_GT(ten, 4500);
  EXPECT_LT(ten, 7500);
}

TEST(Cmaes, SolvesRosenbrockWithinThePublishedEvaluations) {
  const long two = median_evaluations(TestFunction::kRosenbrock, 2, 1000);
  const long ten = median_evaluations(TestFunction::kRosenbrock, 10, 2000);
  EXPECT_GT(two, 300);
  EXPECT_LT(two, 1000);
  EXPECT_GT(ten, 4500);
  EXPECT_LT(ten, 8500);
}

TEST(Cmaes, FindsAnOptimumOnABound) {
  // The sphere's optimum at x = 1 with bounds [1, 3]: the folded landscape is symmetric about it.
  CmaesParams p;
  p.generations = 300;
  Cmaes cmaes(p, 3);
  EXPECT_GT(evaluations_to_target(cmaes, TestProblem(TestFunction::kSphere, 3, 1.0, 3.0), 1e-8), 0);
}

// An integer gene on a plateau landscape: fitness depends only on floor(x); the best cell is 7 of 10.
class StepProblem : public Problem {
 public:
  std::vector<GeneBounds> bounds() const override { return {{0, 10, true}, {-1, 1}}; }
  Evaluation evaluate(const Genes& g) const override {
    const double cell = std::floor(g[0]);
    return {-std::abs(cell - 7) - g[1] * g[1], true};
  }
};

TEST(Cmaes, KeepsSearchingAnIntegerGeneWithTheMargin) {
  CmaesParams p;
  p.generations = 200;
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Cmaes cmaes(p, seed);
    const Population end = run_to_end(cmaes, StepProblem());
    found += std::floor(end.members.front().genes[0]) == 7 ? 1 : 0;
  }
  EXPECT_EQ(found, 5);
}

TEST(Cmaes, FinishesEarlyWithoutRestartsAndRestartsWithTwiceThePopulation) {
  CmaesParams p;
  p.generations = 2000;
  p.tolerance_x = 1e-6;
  const TestProblem sphere(TestFunction::kSphere, 2);
  Cmaes plain(p, 1);
  const Population a = run_to_end(plain, sphere);
  const CmaesSummary sa = summarize_cmaes(a, sphere.bounds());
  EXPECT_TRUE(sa.finished);
  EXPECT_EQ(sa.last_stop, CmaesStop::kToleranceX);
  EXPECT_EQ(sa.restarts, 0);

  p.max_restarts = 2;
  Cmaes ipop(p, 1);
  const CmaesSummary sb = summarize_cmaes(run_to_end(ipop, sphere), sphere.bounds());
  EXPECT_TRUE(sb.finished);
  EXPECT_EQ(sb.restarts, 2);
  EXPECT_EQ(sb.lambda, 4 * default_cmaes_population(2));
}

TEST(Cmaes, GivesTheSameRunForOneAndThreeThreads) {
  const TestProblem rosen(TestFunction::kRosenbrock, 4);
  std::vector<Population> ends;
  for (const int threads : {1, 3}) {
    CmaesParams p;
    p.generations = 60;
    Cmaes cmaes(p, 9);
    BatchEvaluator evaluator(rosen, threads);
    std::vector<LockstepRun> runs{{&cmaes, {}}};
    for (int gen = 0; gen <= p.generations; ++gen) step_generation(runs, gen, rosen.bounds(), evaluator);
    ends.push_back(runs[0].population);
  }
  EXPECT_EQ(ends[0].strategy, ends[1].strategy);
  EXPECT_EQ(ends[0].members.front().genes, ends[1].members.front().genes);
}

TEST(Cmaes, ResumesFromASavedStrategyAndEngineExactly) {
  const TestProblem rosen(TestFunction::kRosenbrock, 3);
  CmaesParams p;
  p.generations = 40;
  Cmaes whole(p, 5);
  const Population straight = run_to_end(whole, rosen);

  Cmaes first(p, 5);
  BatchEvaluator evaluator(rosen, 1);
  std::vector<LockstepRun> runs{{&first, {}}};
  for (int gen = 0; gen <= 20; ++gen) step_generation(runs, gen, rosen.bounds(), evaluator);
  Cmaes second(p, 0);  // a fresh object, as after a restart of the program
  second.engine().set_state(first.engine().state());
  std::vector<LockstepRun> resumed{{&second, runs[0].population}};
  for (int gen = 21; gen <= p.generations; ++gen) step_generation(resumed, gen, rosen.bounds(), evaluator);
  EXPECT_EQ(resumed[0].population.strategy, straight.strategy);
  EXPECT_EQ(resumed[0].population.members.front().genes, straight.members.front().genes);
}

}  // namespace
}  // namespace finforge
