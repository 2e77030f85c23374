#include "optim/experiment_design.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace finforge {
namespace {

void add_information(std::vector<double>& info, const DesignCandidate& c) {
  const std::size_t p = c.gradient.size();
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = 0; j < p; ++j) info[i * p + j] += c.gradient[i] * c.gradient[j] / c.variance;
}

}  // namespace

double log_det(const std::vector<double>& m, std::size_t p) {
  Eigen::MatrixXd a(p, p);
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = 0; j < p; ++j) a(i, j) = m[i * p + j];
  const Eigen::LLT<Eigen::MatrixXd> llt(a);
  if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (std::size_t i = 0; i < p; ++i) sum += 2.0 * std::log(llt.matrixL()(i, i));
  return sum;
}

DesignChoice greedy_d_optimal(const std::vector<double>& prior,
                              const std::vector<DesignCandidate>& candidates, std::size_t count,
                              const std::vector<std::size_t>& forced) {
  const std::size_t p = candidates.empty() ? 0 : candidates.front().gradient.size();
  std::vector<double> info = prior;
  // A ridge far below any real information, so that a singular prior still ranks candidates.
  double scale = 0.0;
  for (std::size_t i = 0; i < p; ++i) scale = std::max(scale, std::abs(prior[i * p + i]));
  for (std::size_t i = 0; i < p; ++i) info[i * p + i] += 1e-9 * (scale > 0 ? scale : 1.0);
  DesignChoice choice;
  std::vector<bool> taken(candidates.size(), false);
  double current = log_det(info, p);
  auto take = [&](std::size_t k) {
    add_information(info, candidates[k]);
    const double after = log_det(info, p);
    choice.picks.push_back(k);
    choice.log_det_gain.push_back(after - current);
    current = after;
    taken[k] = true;
  };
  for (const std::size_t k : forced)
    if (k < candidates.size() && !taken[k] && choice.picks.size() < count) take(k);
  while (choice.picks.size() < std::min(count, candidates.size())) {
    std::size_t best = candidates.size();
    double best_value = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (taken[k]) continue;
      std::vector<double> trial = info;
      add_information(trial, candidates[k]);
      const double v = log_det(trial, p);
      if (best == candidates.size() || v > best_value) best = k, best_value = v;
    }
    take(best);
  }
  return choice;
}

}  // namespace finforge
