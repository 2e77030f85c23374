// Choosing which experiments to run next over a finite candidate set, greedily (Fedorov 1972; Atkinson,
// Donev & Tobias 2007, ch. 9, 10 and 12). Knows nothing of fins.
//
// Each candidate k, if run, observes an outcome with sensitivity g_k to the p parameters and variance v_k.
// Two criteria:
// - D-optimal: each run adds g_k g_k^T / v_k to the information matrix (the inverse of the parameters'
//   covariance); each step takes the candidate that most increases its log det, the one that most
//   shrinks the joint confidence region of the parameters.
// - Prediction (V- or I-optimal, Atkinson et al. ch. 10.6): each step takes the candidate that most
//   reduces the weighted sum of the prediction variances h^T Cov h over a set of targets (the outcomes
//   one wants to predict), Cov updated after each pick by the rank-one Kalman (Sherman-Morrison) step
//   Cov - Cov g g^T Cov / (v + g^T Cov g). It spends runs where they inform the predictions that matter,
//   not on parameters (or combinations) no target depends on.
#pragma once

#include <cstddef>
#include <vector>

namespace finforge {

struct DesignCandidate {
  std::vector<double> gradient;  // d outcome / d parameter, p values
  double variance = 1.0;         // of the outcome when run; > 0
};

struct PredictionTarget {
  std::vector<double> gradient;  // d prediction / d parameter, p values
  double weight = 1.0;           // of its variance in the sum (1 / prediction^2: relative variances)
};

struct DesignChoice {
  std::vector<std::size_t> picks;  // candidate indices, in the order chosen
  // Per pick: log det after minus before (D-optimal), or the weighted prediction variance before minus
  // after (prediction).
  std::vector<double> gain;
};

// Picks `count` distinct candidates (fewer if there are fewer that are not `excluded`: a vector of one
// flag a candidate, or empty). `prior`: the information, p x p row-major, symmetric; may be singular (a
// small ridge keeps log det finite). The forced picks come first; ties go to the lower index.
DesignChoice greedy_d_optimal(const std::vector<double>& prior,
                              const std::vector<DesignCandidate>& candidates, std::size_t count,
                              const std::vector<std::size_t>& forced = {},
                              const std::vector<bool>& excluded = {});

// The same choice by the prediction criterion. `covariance`: p x p row-major, symmetric, positive
// semi-definite (a parameter it leaves at 0 is known, and no run informs it).
DesignChoice greedy_prediction_optimal(const std::vector<double>& covariance,
                                       const std::vector<DesignCandidate>& candidates,
                                       const std::vector<PredictionTarget>& targets, std::size_t count,
                                       const std::vector<std::size_t>& forced = {},
                                       const std::vector<bool>& excluded = {});

// The weighted sum of the targets' prediction variances under `covariance`.
double prediction_variance(const std::vector<double>& covariance,
                           const std::vector<PredictionTarget>& targets);

// log det of a p x p symmetric positive-definite matrix (row-major); -inf if it is not.
double log_det(const std::vector<double>& matrix, std::size_t p);

}  // namespace finforge
