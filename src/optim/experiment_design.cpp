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

Eigen::MatrixXd matrix(const std::vector<double>& m, std::size_t p) {
  Eigen::MatrixXd a(p, p);
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = 0; j < p; ++j) a(i, j) = m[i * p + j];
  return a;
}

Eigen::VectorXd vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// The greedy loop both criteria share: `value(k)` scores candidate k against the current state and
// `take(k)` moves the state on, returning the pick's gain.
template <class Value, class Take>
DesignChoice greedy(std::size_t n, std::size_t count, const std::vector<std::size_t>& forced,
                    const std::vector<bool>& excluded, Value value, Take take) {
  DesignChoice choice;
  std::vector<bool> taken(n, false);
  for (std::size_t k = 0; k < excluded.size() && k < n; ++k) taken[k] = excluded[k];
  std::size_t open = 0;
  for (std::size_t k = 0; k < n; ++k) open += taken[k] ? 0 : 1;
  const auto pick = [&](std::size_t k) {
    choice.gain.push_back(take(k));
    choice.picks.push_back(k);
    taken[k] = true;
  };
  const std::size_t total = std::min(count, open);
  for (const std::size_t k : forced)
    if (k < n && !taken[k] && choice.picks.size() < total) pick(k);
  while (choice.picks.size() < total) {
    std::size_t best = n;
    double best_value = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n; ++k) {
      if (taken[k]) continue;
      const double v = value(k);
      if (best == n || v > best_value) best = k, best_value = v;
    }
    pick(best);
  }
  return choice;
}

}  // namespace

double log_det(const std::vector<double>& m, std::size_t p) {
  const Eigen::LLT<Eigen::MatrixXd> llt(matrix(m, p));
  if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (std::size_t i = 0; i < p; ++i) sum += 2.0 * std::log(llt.matrixL()(i, i));
  return sum;
}

DesignChoice greedy_d_optimal(const std::vector<double>& prior,
                              const std::vector<DesignCandidate>& candidates, std::size_t count,
                              const std::vector<std::size_t>& forced, const std::vector<bool>& excluded) {
  const std::size_t p = candidates.empty() ? 0 : candidates.front().gradient.size();
  std::vector<double> info = prior;
  // A ridge far below any real information, so that a singular prior still ranks candidates.
  double scale = 0.0;
  for (std::size_t i = 0; i < p; ++i) scale = std::max(scale, std::abs(prior[i * p + i]));
  for (std::size_t i = 0; i < p; ++i) info[i * p + i] += 1e-9 * (scale > 0 ? scale : 1.0);
  double current = log_det(info, p);
  const auto value = [&](std::size_t k) {
    std::vector<double> trial = info;
    add_information(trial, candidates[k]);
    return log_det(trial, p);
  };
  const auto take = [&](std::size_t k) {
    add_information(info, candidates[k]);
    const double before = current;
    current = log_det(info, p);
    return current - before;
  };
  return greedy(candidates.size(), count, forced, excluded, value, take);
}

double prediction_variance(const std::vector<double>& covariance,
                           const std::vector<PredictionTarget>& targets) {
  if (targets.empty()) return 0.0;
  const Eigen::MatrixXd cov = matrix(covariance, targets.front().gradient.size());
  double sum = 0.0;
  for (const PredictionTarget& t : targets) {
    const Eigen::VectorXd h = vector(t.gradient);
    sum += t.weight * h.dot(cov * h);
  }
  return sum;
}

DesignChoice greedy_prediction_optimal(const std::vector<double>& covariance,
                                       const std::vector<DesignCandidate>& candidates,
                                       const std::vector<PredictionTarget>& targets, std::size_t count,
                                       const std::vector<std::size_t>& forced,
                                       const std::vector<bool>& excluded) {
  const std::size_t p = candidates.empty() ? 0 : candidates.front().gradient.size();
  Eigen::MatrixXd cov = matrix(covariance, p);
  Eigen::MatrixXd h(p, static_cast<Eigen::Index>(targets.size()));  // the targets' gradients, a column each
  Eigen::VectorXd w(static_cast<Eigen::Index>(targets.size()));
  for (std::size_t t = 0; t < targets.size(); ++t) {
    h.col(static_cast<Eigen::Index>(t)) = vector(targets[t].gradient);
    w(static_cast<Eigen::Index>(t)) = targets[t].weight;
  }
  // Running candidate k lowers target t's variance by (h_t^T Cov g_k)^2 / (v_k + g_k^T Cov g_k).
  const auto value = [&](std::size_t k) {
    const Eigen::VectorXd g = vector(candidates[k].gradient);
    const Eigen::VectorXd cg = cov * g;
    const double denominator = candidates[k].variance + g.dot(cg);
    return (w.array() * (h.transpose() * cg).array().square()).sum() / denominator;
  };
  const auto take = [&](std::size_t k) {
    const double gain = value(k);
    const Eigen::VectorXd g = vector(candidates[k].gradient);
    const Eigen::VectorXd cg = cov * g;
    cov -= cg * cg.transpose() / (candidates[k].variance + g.dot(cg));
    return gain;
  };
  return greedy(candidates.size(), count, forced, excluded, value, take);
}

}  // namespace finforge
