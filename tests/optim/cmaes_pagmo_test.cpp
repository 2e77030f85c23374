// finforge's CMA-ES against the reference: pagmo2's cmaes (Debian libpagmo-dev 2.18) on the same
// functions, bounds, population and initial step, one generation per evolve() with memory on. Both
// must need a comparable number of evaluations to reach 1e-8 (medians over 11 seeds).
#include <gtest/gtest.h>

#include <algorithm>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "optim/cmaes.h"
#include "test_functions.h"

namespace finforge {
namespace {

using testing::TestFunction;

struct PagmoFunction {
  TestFunction f = TestFunction::kSphere;
  unsigned n = 2;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return {testing::test_function(f, x)}; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(n, -5.0), pagmo::vector_double(n, 5.0)};
  }
};

long median(std::vector<long> counts) {
  std::sort(counts.begin(), counts.end());
  return counts[counts.size() / 2];
}

long pagmo_median(TestFunction f, unsigned n) {
  std::vector<long> counts;
  for (unsigned seed = 1; seed <= 11; ++seed) {
    pagmo::population pop{pagmo::problem{PagmoFunction{f, n}},
                          static_cast<unsigned>(default_cmaes_population(static_cast<int>(n))), seed};
    const pagmo::algorithm algo{pagmo::cmaes(1, -1, -1, -1, -1, 0.3, 1e-30, 1e-30, true, true, seed)};
    long hit = 1L << 40;
    for (int gen = 0; gen < 5000; ++gen) {
      pop = algo.evolve(pop);
      if (pop.champion_f()[0] <= 1e-8) {
        hit = static_cast<long>(pop.get_problem().get_fevals());
        break;
      }
    }
    counts.push_back(hit);
  }
  return median(counts);
}

long finforge_median(TestFunction f, int n) {
  std::vector<long> counts;
  for (std::uint64_t seed = 1; seed <= 11; ++seed) {
    CmaesParams p;
    p.generations = 5000;
    Cmaes cmaes(p, seed);
    const long hit = testing::evaluations_to_target(cmaes, testing::TestProblem(f, n), 1e-8);
    counts.push_back(hit < 0 ? 1L << 40 : hit);
  }
  return median(counts);
}

class AgainstPagmo : public ::testing::TestWithParam<std::pair<TestFunction, int>> {};

TEST_P(AgainstPagmo, NeedsComparableEvaluationsToReachTheTarget) {
  const auto [f, n] = GetParam();
  const double ours = static_cast<double>(finforge_median(f, n));
  const double reference = static_cast<double>(pagmo_median(f, static_cast<unsigned>(n)));
  RecordProperty("finforge_evaluations", static_cast<int>(ours));
  RecordProperty("pagmo_evaluations", static_cast<int>(reference));
  EXPECT_GT(ours, 0.7 * reference);
  EXPECT_LT(ours, 1.3 * reference);
}

INSTANTIATE_TEST_SUITE_P(TestFunctions, AgainstPagmo,
                         ::testing::Values(std::pair{TestFunction::kSphere, 2},
                                           std::pair{TestFunction::kSphere, 10},
                                           std::pair{TestFunction::kEllipsoid, 10},
                                           std::pair{TestFunction::kRosenbrock, 2},
                                           std::pair{TestFunction::kRosenbrock, 10}));

}  // namespace
}  // namespace finforge
