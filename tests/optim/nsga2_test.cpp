// NSGA-II and its Pareto tools: the sort, crowding distance and hypervolume against hand-computed
// cases, the ZDT1 front, and exact reproducibility across thread counts and a resume.
#include "optim/nsga2.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "optim/batch_evaluator.h"
#include "optim/lockstep.h"
#include "optim/pareto.h"

namespace finforge {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(NonDominatedFronts, SortsAHandComputedSet) {
  // Maximised: (2,2), (3,1), (1,3) and the duplicate (2,2) are non-dominated; (1,1) is dominated by
  // three of them; (0,0) by everything.
  const std::vector<ObjectiveVector> points = {{1, 1}, {2, 2}, {3, 1}, {1, 3}, {0, 0}, {2, 2}};
  const auto fronts = non_dominated_fronts(points);
  ASSERT_EQ(fronts.size(), 3u);
  EXPECT_EQ(fronts[0], (std::vector<std::size_t>{1, 2, 3, 5}));
  EXPECT_EQ(fronts[1], (std::vector<std::size_t>{0}));
  EXPECT_EQ(fronts[2], (std::vector<std::size_t>{4}));
}

TEST(CrowdingDistance, MatchesAHandComputedFront) {
  // Objective 0 spans 4: B gets (4-1)/4, C (5-2)/4. Objective 1 spans 4: B (5-2)/4, C (3-1)/4.
  const std::vector<ObjectiveVector> points = {{1, 5}, {2, 3}, {4, 2}, {5, 1}};
  const std::vector<double> d = crowding_distances(points, {0, 1, 2, 3});
  EXPECT_EQ(d[0], kInf);
  EXPECT_DOUBLE_EQ(d[1], 1.5);
  EXPECT_DOUBLE_EQ(d[2], 1.25);
  EXPECT_EQ(d[3], kInf);
  EXPECT_EQ(crowding_distances(points, {1, 2}), (std::vector<double>{kInf, kInf}));
}

TEST(Hypervolume, MatchesHandComputedAreasAndVolumes) {
  EXPECT_DOUBLE_EQ(hypervolume({{1, 3}, {2, 2}, {3, 1}}, {0, 0}), 6.0);
  EXPECT_DOUBLE_EQ(hypervolume({{1, 3}, {2, 2}, {3, 1}, {1, 1}}, {0, 0}), 6.0);  // dominated adds nothing
  EXPECT_DOUBLE_EQ(hypervolume({{1, 2, 3}}, {0, 0, 0}), 6.0);
  EXPECT_DOUBLE_EQ(hypervolume({{2, 1, 1}, {1, 2, 1}}, {0, 0, 0}), 3.0);
  EXPECT_DOUBLE_EQ(hypervolume({{-1, 5}}, {0, 0}), 0.0);  // not better than the reference
}

// ZDT1 (Zitzler, Deb and Thiele 2000), 10 genes in [0, 1], both objectives minimised (maximised
// negated here). Its front is f2 = 1 - sqrt(f1); hypervolume against (1.1, 1.1): 1.21 - 1/3.
class Zdt1 : public Problem {
 public:
  std::vector<GeneBounds> bounds() const override { return std::vector<GeneBounds>(10, {0, 1}); }
  Evaluation evaluate(const Genes& x) const override {
    double g = 0;
    for (std::size_t i = 1; i < x.size(); ++i) g += x[i];
    g = 1 + 9 * g / static_cast<double>(x.size() - 1);
    const double f1 = x[0], f2 = g * (1 - std::sqrt(f1 / g));
    return {-f1, true, {-f1, -f2}};
  }
};

double front_hypervolume(const Population& p) {
  std::vector<ObjectiveVector> points;
  for (const auto& m : first_front(p)) points.push_back(m.evaluation.objectives);
  return hypervolume(points, {-1.1, -1.1});
}

TEST(Nsga2, ConvergesToTheZdt1FrontWithGrowingHypervolume) {
  Nsga2Params params;
  params.population = 60;
  params.generations = 150;
  Nsga2 nsga2(params, 7);
  const Zdt1 zdt1;
  BatchEvaluator evaluator(zdt1, 1);
  std::vector<LockstepRun> runs{{&nsga2, {}}};
  double first = 0, last = 0;
  for (int gen = 0; gen <= params.generations; ++gen) {
    step_generation(runs, gen, zdt1.bounds(), evaluator);
    last = front_hypervolume(runs[0].population);
    if (gen == 0) first = last;
  }
  const double optimum = 1.21 - 1.0 / 3.0;
  EXPECT_LT(first, 0.8 * optimum);
  EXPECT_GT(last, 0.98 * optimum);
  EXPECT_LE(last, optimum + 1e-12);
  EXPECT_EQ(runs[0].population.members.size(), 60u);
  EXPECT_GE(first_front(runs[0].population).size(), 55u);  // the whole population on the front
}

Population run_zdt1(int threads, int stop_at, const Population* resume_from, std::string* engine_state) {
  Nsga2Params params;
  params.population = 20;
  params.generations = 30;
  Nsga2 nsga2(params, 11);
  const Zdt1 zdt1;
  BatchEvaluator evaluator(zdt1, threads);
  std::vector<LockstepRun> runs{{&nsga2, {}}};
  int start = 0;
  if (resume_from != nullptr) {
    runs[0].population = *resume_from;
    nsga2.engine().set_state(*engine_state);
    start = resume_from->generation + 1;
  }
  for (int gen = start; gen <= std::min(stop_at, params.generations); ++gen)
    step_generation(runs, gen, zdt1.bounds(), evaluator);
  if (engine_state != nullptr) *engine_state = nsga2.engine().state();
  return runs[0].population;
}

bool same_members(const Population& a, const Population& b) {
  if (a.members.size() != b.members.size()) return false;
  for (std::size_t i = 0; i < a.members.size(); ++i)
    if (a.members[i].genes != b.members[i].genes ||
        a.members[i].evaluation.objectives != b.members[i].evaluation.objectives)
      return false;
  return true;
}

TEST(Nsga2, GivesTheSameFrontForOneAndThreeThreadsAndAcrossAResume) {
  const Population one = run_zdt1(1, 1000, nullptr, nullptr);
  const Population three = run_zdt1(3, 1000, nullptr, nullptr);
  EXPECT_TRUE(same_members(one, three));
  std::string engine;
  const Population half = run_zdt1(1, 12, nullptr, &engine);
  EXPECT_EQ(half.generation, 12);
  const Population resumed = run_zdt1(1, 1000, &half, &engine);
  EXPECT_TRUE(same_members(one, resumed));
}

TEST(Nsga2, RanksInvalidEvaluationsBehindEveryValidOne) {
  std::vector<Individual> members = {{{0.0}, {0, false, {}}}, {{1.0}, {-5, true, {-5, -5}}}};
  const ParetoRanks r = pareto_ranks(members);
  EXPECT_EQ(r.rank[1], 0);
  EXPECT_EQ(r.rank[0], 1);
}

}  // namespace
}  // namespace finforge
