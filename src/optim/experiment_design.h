// Choosing which experiments to run next: greedy D-optimal design over a finite candidate set
// (Fedorov 1972; Atkinson, Donev & Tobias 2007, ch. 9 and 12). Knows nothing of fins.
//
// Each candidate k, if run, adds the information g_k g_k^T / v_k to a p x p information matrix (g_k: the
// sensitivity of its outcome to the p parameters; v_k: its outcome's variance). Starting from `prior`
// (the inverse of the parameters' covariance) and the forced picks, each step takes the candidate that
// most increases log det of the information: the one that most shrinks the joint confidence region.
#pragma once

#include <cstddef>
#include <vector>

namespace finforge {

struct DesignCandidate {
  std::vector<double> gradient;  // d outcome / d parameter, p values
  double variance = 1.0;         // of the outcome when run; > 0
};

struct DesignChoice {
  std::vector<std::size_t> picks;    // candidate indices, in the order chosen
  std::vector<double> log_det_gain;  // log det after the pick minus before, per pick
};

// Picks `count` distinct candidates (fewer if there are fewer). `prior`: p x p row-major, symmetric;
// may be singular (a small ridge keeps log det finite). Ties go to the lower index.
DesignChoice greedy_d_optimal(const std::vector<double>& prior,
                              const std::vector<DesignCandidate>& candidates, std::size_t count,
                              const std::vector<std::size_t>& forced = {});

// log det of a p x p symmetric positive-definite matrix (row-major); -inf if it is not.
double log_det(const std::vector<double>& matrix, std::size_t p);

}  // namespace finforge
