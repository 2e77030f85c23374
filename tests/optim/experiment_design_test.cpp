// Greedy D-optimal and prediction-optimal choices: cases where the best next experiment is known.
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
  EXPECT_NEAR(d.gain[0], std::log(1.01 / 0.01), 1e-4);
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
  for (const double g : d.gain) EXPECT_GT(g, 0.0);
}

TEST(GreedyDOptimal, ASingularPriorStillRanksCandidates) {
  // No information on either parameter yet: the two orthogonal experiments come before the redundant one.
  const std::vector<DesignCandidate> c{{{1.0, 0.0}, 1.0}, {{0.5, 0.0}, 1.0}, {{0.0, 1.0}, 1.0}};
  const DesignChoice d = greedy_d_optimal({0, 0, 0, 0}, c, 2);
  EXPECT_EQ(d.picks, (std::vector<std::size_t>{0, 2}));
}

TEST(GreedyDOptimal, AnExcludedCandidateIsNeverPicked) {
  const std::vector<DesignCandidate> c{{{1.0}, 1.0}, {{2.0}, 1.0}, {{3.0}, 1.0}};
  const DesignChoice d = greedy_d_optimal({1.0}, c, 5, {2}, {false, false, true});
  EXPECT_EQ(d.picks, (std::vector<std::size_t>{1, 0}));  // the forced one is excluded too; two remain
}

TEST(GreedyPrediction, SpendsTheRunOnWhatThePredictionsDependOn) {
  // Both parameters equally uncertain; the only prediction wanted depends on parameter 1 alone. D-optimal
  // takes the very informative run on parameter 0; the prediction criterion the one on parameter 1.
  const std::vector<double> cov{1, 0, 0, 1};
  const std::vector<DesignCandidate> c{{{10.0, 0.0}, 1.0}, {{0.0, 1.0}, 1.0}};
  const std::vector<PredictionTarget> targets{{{0.0, 1.0}, 1.0}};
  EXPECT_EQ(greedy_d_optimal({1, 0, 0, 1}, c, 1).picks[0], 0u);
  const DesignChoice d = greedy_prediction_optimal(cov, c, targets, 1);
  ASSERT_EQ(d.picks.size(), 1u);
  EXPECT_EQ(d.picks[0], 1u);
  EXPECT_NEAR(d.gain[0], 0.5, 1e-12);  // 1 / (1 + 1): the variance halves
}

TEST(GreedyPrediction, EachGainIsTheDropInTheWeightedVarianceFromTheInformationForm) {
  // The rank-one updates against the posterior from scratch: (Cov^-1 + sum g g^T / v)^-1.
  const std::vector<double> cov{2.0, 0.5, 0.5, 1.0};
  const std::vector<DesignCandidate> c{{{1.0, 0.3}, 0.5}, {{0.2, 1.0}, 2.0}, {{1.0, -1.0}, 1.0}};
  const std::vector<PredictionTarget> targets{{{1.0, 1.0}, 1.0}, {{0.5, -2.0}, 0.25}, {{0.0, 1.0}, 4.0}};
  const DesignChoice d = greedy_prediction_optimal(cov, c, targets, 3);
  ASSERT_EQ(d.picks.size(), 3u);
  const auto inverse = [](const std::vector<double>& m) {  // of a 2 x 2
    const double det = m[0] * m[3] - m[1] * m[2];
    return std::vector<double>{m[3] / det, -m[1] / det, -m[2] / det, m[0] / det};
  };
  std::vector<double> info = inverse(cov);
  double before = prediction_variance(cov, targets);
  for (std::size_t i = 0; i < d.picks.size(); ++i) {
    const std::vector<double>& g = c[d.picks[i]].gradient;
    for (std::size_t r = 0; r < 2; ++r)
      for (std::size_t k = 0; k < 2; ++k) info[r * 2 + k] += g[r] * g[k] / c[d.picks[i]].variance;
    const double after = prediction_variance(inverse(info), targets);
    EXPECT_NEAR(d.gain[i], before - after, 1e-12);
    EXPECT_GT(d.gain[i], 0.0);
    before = after;
  }
}

TEST(GreedyPrediction, AKnownParameterIsNotInformedAndExclusionsHold) {
  // Parameter 0 known exactly (covariance 0): a run on it gains nothing; the excluded run on parameter 1
  // is never taken, so the only informative one left is the weaker, noisier run on parameter 1.
  const std::vector<double> cov{0, 0, 0, 1};
  const std::vector<DesignCandidate> c{{{5.0, 0.0}, 1.0}, {{0.0, 1.0}, 1.0}, {{0.0, 1.0}, 4.0}};
  const std::vector<PredictionTarget> targets{{{1.0, 1.0}, 1.0}};
  const DesignChoice d = greedy_prediction_optimal(cov, c, targets, 1, {}, {false, true, false});
  EXPECT_EQ(d.picks, (std::vector<std::size_t>{2}));
  EXPECT_NEAR(d.gain[0], 1.0 / 5.0, 1e-12);
}

}  // namespace
}  // namespace finforge
