// Greedy D-optimal choice: cases where the best next experiment is known.
#include "optim/experiment_design.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace finforge {
namespace {

TEST(LogDet, OfADiagonalAndOfASingularMatrix) {
  EXPECT_NEAR(log_det({2, 0, 0, 8}, 2), std::log(16.0), 1e-12);
  EXPECT_NEAR(log_det({4, 2, 2, 3}, 2), std::log(8.0), 1e-12);
  EXPECT_EQ(log_det({1, 1, 1, 1}, 2), -std::numeric_limits<double>::infinity());
}

TEST(GreedyDOptimal, PicksTheExperimentThatInformsTheUnknownParameter) {
  // Parameter 0 is known well (information 100), parameter 1 hardly (0.01): a candidate sensitive to
  // parameter 1 beats one sensitive to parameter 0, however large the latter's sensitivity.
  const std::vector<double> prior{100, 0, 0, 0.01};
  const std::vector<DesignCandidate> c{{{3.0, 0.0}, 1.0}, {{0.0, 1.0}, 1.0}, {{0.1, 0.1}, 1.0}};
  const DesignChoice d = greedy_d_optimal(prior, c, 1);
  ASSERT_EQ(d.picks.size(), 1u);
  EXPECT_EQ(d.picks[0], 1u);
  // Its gain: log((0.01 + 1) / 0.01), to the ridge of 1e-9 x the largest prior information.
  EXPECT_NEAR(d.log_det_gain[0], std::log(1.01 / 0.01), 1e-4);
}

TEST(GreedyDOptimal, ANoisierExperimentIsWorthLess) {
  const std::vector<DesignCandidate> c{{{1.0}, 4.0}, {{1.0}, 1.0}};
  EXPECT_EQ(greedy_d_optimal({1.0}, c, 1).picks[0], 1u);
}

TEST(GreedyDOptimal, ForcedPicksComeFirstAndPicksAreDistinct) {
  const std::vector<DesignCandidate> c{{{1.0, 0.0}, 1.0}, {{0.0, 1.0}, 1.0}, {{1.0, 1.0}, 1.0}};
  const DesignChoice d = greedy_d_optimal({1, 0, 0, 1}, c, 5, {2});
  ASSERT_EQ(d.picks.size(), 3u);
  EXPECT_EQ(d.picks[0], 2u);
  EXPECT_NE(d.picks[1], d.picks[2]);
  for (const double g : d.log_det_gain) EXPECT_GT(g, 0.0);
}

TEST(GreedyDOptimal, ASingularPriorStillRanksCandidates) {
  // No information on either parameter yet: the two orthogonal experiments come before the redundant one.
  const std::vector<DesignCandidate> c{{{1.0, 0.0}, 1.0}, {{0.5, 0.0}, 1.0}, {{0.0, 1.0}, 1.0}};
  const DesignChoice d = greedy_d_optimal({0, 0, 0, 0}, c, 2);
  EXPECT_EQ(d.picks, (std::vector<std::size_t>{0, 2}));
}

}  // namespace
}  // namespace finforge
