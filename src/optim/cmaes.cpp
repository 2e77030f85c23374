#include "optim/cmaes.h"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace finforge {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kMaxCondition = 1e14;  // Hansen's ConditionCov stop

// The adapted state, and its flat encoding in Population::strategy.
struct State {
  int n = 0;
  int lambda = 0;
  int restarts = 0;
  int iteration = 0;  // generations since the last (re)start
  bool restart_pending = false;
  bool finished = false;
  CmaesStop last_stop = CmaesStop::kNone;
  double sigma = 0.0;
  VectorXd mean, ps, pc, margin;  // margin: Hamano's A, 1 for continuous genes
  MatrixXd cov;
  std::vector<double> best_history;  // the recent generations' best valid fitness, oldest first
};

std::vector<double> encode(const State& s) {
  std::vector<double> out = {static_cast<double>(s.n),         static_cast<double>(s.lambda),
                             static_cast<double>(s.restarts),  static_cast<double>(s.iteration),
                             s.restart_pending ? 1.0 : 0.0,    s.finished ? 1.0 : 0.0,
                             static_cast<double>(s.last_stop), s.sigma};
  for (const VectorXd* v : {&s.mean, &s.ps, &s.pc, &s.margin}) out.insert(out.end(), v->begin(), v->end());
  out.insert(out.end(), s.cov.data(), s.cov.data() + s.cov.size());
  out.push_back(static_cast<double>(s.best_history.size()));
  out.insert(out.end(), s.best_history.begin(), s.best_history.end());
  return out;
}

State decode(const std::vector<double>& in, int n) {
  const std::size_t fixed = 8 + 4 * static_cast<std::size_t>(n) + static_cast<std::size_t>(n) * n + 1;
  if (in.size() < fixed || static_cast<int>(in[0]) != n)
    throw std::invalid_argument("not a CMA-ES strategy for " + std::to_string(n) + " genes");
  State s;
  s.n = n;
  s.lambda = static_cast<int>(in[1]);
  s.restarts = static_cast<int>(in[2]);
  s.iteration = static_cast<int>(in[3]);
  s.restart_pending = in[4] != 0.0;
  s.finished = in[5] != 0.0;
  s.last_stop = static_cast<CmaesStop>(static_cast<int>(in[6]));
  s.sigma = in[7];
  std::size_t at = 8;
  for (VectorXd* v : {&s.mean, &s.ps, &s.pc, &s.margin}) {
    *v = Eigen::Map<const VectorXd>(in.data() + at, n);
    at += static_cast<std::size_t>(n);
  }
  s.cov = Eigen::Map<const MatrixXd>(in.data() + at, n, n);
  at += static_cast<std::size_t>(n) * n;
  const auto history = static_cast<std::size_t>(in[at++]);
  if (in.size() != at + history || s.lambda < 2 || !(s.sigma > 0))
    throw std::invalid_argument("a malformed CMA-ES strategy");
  s.best_history.assign(in.begin() + static_cast<std::ptrdiff_t>(at), in.end());
  return s;
}

// The strategy parameters of Hansen's tutorial, Table 1, for n genes and population lambda.
struct Weights {
  std::vector<double> w;  // positive recombination weights, sum 1
  double mu_eff = 0, c_sigma = 0, d_sigma = 0, c_c = 0, c_1 = 0, c_mu = 0, chi_n = 0;
};

Weights strategy_parameters(int n, int lambda) {
  Weights p;
  const int mu = lambda / 2;
  for (int i = 1; i <= mu; ++i) p.w.push_back(std::log((lambda + 1) / 2.0) - std::log(i));
  const double sum = std::accumulate(p.w.begin(), p.w.end(), 0.0);
  double sum_sq = 0;
  for (double& w : p.w) {
    w /= sum;
    sum_sq += w * w;
  }
  p.mu_eff = 1.0 / sum_sq;
  const double nd = n;
  p.c_sigma = (p.mu_eff + 2) / (nd + p.mu_eff + 5);
  p.d_sigma = 1 + 2 * std::max(0.0, std::sqrt((p.mu_eff - 1) / (nd + 1)) - 1) + p.c_sigma;
  p.c_c = (4 + p.mu_eff / nd) / (nd + 4 + 2 * p.mu_eff / nd);
  p.c_1 = 2 / ((nd + 1.3) * (nd + 1.3) + p.mu_eff);
  p.c_mu = std::min(1 - p.c_1, 2 * (p.mu_eff - 2 + 1 / p.mu_eff) / ((nd + 2) * (nd + 2) + p.mu_eff));
  p.chi_n = std::sqrt(nd) * (1 - 1 / (4 * nd) + 1 / (21 * nd * nd));
  return p;
}

// A fresh distribution at `mean` (scaled coordinates).
State fresh_state(int n, int lambda, double sigma0, VectorXd mean) {
  State s;
  s.n = n;
  s.lambda = lambda;
  s.sigma = sigma0;
  s.mean = std::move(mean);
  s.ps = s.pc = VectorXd::Zero(n);
  s.margin = VectorXd::Ones(n);
  s.cov = MatrixXd::Identity(n, n);
  return s;
}

// Reflection at 0 and 1, period 2: the fold that maps a sample into the scaled bounds.
double fold(double x) {
  const double y = x - 2.0 * std::floor(x / 2.0);  // [0, 2)
  return y <= 1.0 ? y : 2.0 - y;
}

int history_length(int n, int lambda) {
  return 10 + static_cast<int>(std::ceil(30.0 * n / lambda));
}

// Hansen's stop criteria; kNone while none holds.
CmaesStop stop_criterion(const State& s, const CmaesParams& p, const Eigen::VectorXd& eigenvalues) {
  const double spread = s.sigma * (s.margin.array() * s.cov.diagonal().array().sqrt()).maxCoeff();
  if (spread < p.tolerance_x && s.sigma * s.pc.cwiseAbs().maxCoeff() < p.tolerance_x)
    return CmaesStop::kToleranceX;
  if (static_cast<int>(s.best_history.size()) >= history_length(s.n, s.lambda)) {
    const auto [lo, hi] = std::minmax_element(s.best_history.begin(), s.best_history.end());
    if (*hi - *lo < p.tolerance_fun) return CmaesStop::kToleranceFun;
  }
  if (eigenvalues.minCoeff() <= 0 || eigenvalues.maxCoeff() > kMaxCondition * eigenvalues.minCoeff())
    return CmaesStop::kConditionCov;
  return CmaesStop::kNone;
}

// Hamano et al.'s margin: for each integer gene, widen A so that the probability of sampling beyond
// the cell edge nearest the mean is at least alpha.
void apply_margin(State& s, const std::vector<bool>& integer, const std::vector<double>& cell_width) {
  const double alpha = 1.0 / (static_cast<double>(s.n) * s.lambda);
  const double z = boost::math::quantile(boost::math::normal(), 1.0 - alpha);
  for (int j = 0; j < s.n; ++j) {
    if (!integer[j]) continue;
    const double w = cell_width[j];
    const double offset = s.mean[j] - w * std::floor(s.mean[j] / w);
    const double to_edge = std::min(offset, w - offset);
    const double sd = s.sigma * std::sqrt(s.cov(j, j));
    if (sd > 0 && s.margin[j] * sd * z < to_edge) s.margin[j] = to_edge / (sd * z);
  }
}

// Rank order of the evaluated samples, best first; ties keep sample order.
std::vector<std::size_t> ranking(const std::vector<Individual>& evaluated) {
  std::vector<std::size_t> order(evaluated.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return better(evaluated[a].evaluation, evaluated[b].evaluation);
  });
  return order;
}

}  // namespace

std::string to_string(CmaesStop stop) {
  switch (stop) {
    case CmaesStop::kToleranceX:
      return "tolerance_x";
    case CmaesStop::kToleranceFun:
      return "tolerance_fun";
    case CmaesStop::kConditionCov:
      return "condition_cov";
    case CmaesStop::kNone:
      break;
  }
  return "none";
}

int default_cmaes_population(int genes) {
  return 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(genes))));
}

CmaesSummary summarize_cmaes(const Population& population, const std::vector<GeneBounds>& bounds) {
  const State s = decode(population.strategy, static_cast<int>(bounds.size()));
  CmaesSummary out{s.lambda, s.restarts, s.finished, s.last_stop, s.sigma, {}};
  for (int i = 0; i < s.n; ++i)
    out.mean.push_back(bounds[i].lower + (bounds[i].upper - bounds[i].lower) * fold(s.mean[i]));
  return out;
}

std::vector<Genes> Cmaes::initial(const std::vector<GeneBounds>& bounds) {
  const int n = static_cast<int>(bounds.size());
  integer_.clear();
  cell_width_.clear();
  for (const auto& b : bounds) {
    integer_.push_back(b.integer);
    cell_width_.push_back(1.0 / (b.upper - b.lower));
  }
  VectorXd mean(n);
  for (int i = 0; i < n; ++i) mean[i] = engine_.uniform();
  const int lambda = params_.population > 0 ? params_.population : default_cmaes_population(n);
  State s = fresh_state(n, lambda, params_.initial_step, mean);
  apply_margin(s, integer_, cell_width_);
  sampled_strategy_ = encode(s);
  return sample(bounds);
}

std::vector<Genes> Cmaes::propose(const Population& current, const std::vector<GeneBounds>& bounds) {
  const int n = static_cast<int>(bounds.size());
  if (integer_.empty()) {
    for (const auto& b : bounds) {
      integer_.push_back(b.integer);
      cell_width_.push_back(1.0 / (b.upper - b.lower));
    }
  }
  State s = decode(current.strategy, n);
  if (s.finished) {
    samples_.clear();
    return {};
  }
  if (s.restart_pending) {  // IPOP: a new uniform start, twice the population
    VectorXd mean(n);
    for (int i = 0; i < n; ++i) mean[i] = engine_.uniform();
    const int restarts = s.restarts + 1;
    const CmaesStop why = s.last_stop;
    s = fresh_state(n, 2 * s.lambda, params_.initial_step, mean);
    s.restarts = restarts;
    s.last_stop = why;
    apply_margin(s, integer_, cell_width_);
  }
  sampled_strategy_ = encode(s);
  return sample(bounds);
}

// Draws lambda points x = m + sigma A B D z from the strategy in sampled_strategy_.
std::vector<Genes> Cmaes::sample(const std::vector<GeneBounds>& bounds) {
  const int n = static_cast<int>(bounds.size());
  const State s = decode(sampled_strategy_, n);
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(s.cov);
  const MatrixXd bd = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  samples_.assign(s.lambda, std::vector<double>(n));
  std::vector<Genes> out;
  VectorXd z(n);
  for (int k = 0; k < s.lambda; ++k) {
    for (int i = 0; i < n; ++i) z[i] = engine_.normal();
    const VectorXd x = s.mean + s.sigma * s.margin.cwiseProduct(bd * z);
    Genes g(n);
    for (int i = 0; i < n; ++i) {
      samples_[k][i] = x[i];
      g[i] = bounds[i].lower + (bounds[i].upper - bounds[i].lower) * fold(x[i]);
    }
    out.push_back(std::move(g));
  }
  return out;
}

Population Cmaes::accept(const Population& current, std::vector<Individual> evaluated) const {
  Population next = current;
  if (!current.members.empty()) ++next.generation;
  if (evaluated.empty()) return next;
  State s = decode(sampled_strategy_, static_cast<int>(samples_.front().size()));
  const int n = s.n;
  const Weights p = strategy_parameters(n, s.lambda);
  const std::vector<std::size_t> order = ranking(evaluated);

  // Recombination: the weighted mean step of the best mu samples, in A-scaled coordinates.
  VectorXd y_w = VectorXd::Zero(n);
  MatrixXd rank_mu = MatrixXd::Zero(n, n);
  for (std::size_t i = 0; i < p.w.size(); ++i) {
    const VectorXd y = ((Eigen::Map<const VectorXd>(samples_[order[i]].data(), n) - s.mean) / s.sigma)
                           .cwiseQuotient(s.margin);
    y_w += p.w[i] * y;
    rank_mu += p.w[i] * y * y.transpose();
  }
  s.mean += s.sigma * s.margin.cwiseProduct(y_w);

  // Cumulation: the conjugate evolution path uses C^(-1/2), the other one C itself.
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(s.cov);
  const VectorXd inv_sqrt_d = eig.eigenvalues().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const MatrixXd c_inv_sqrt = eig.eigenvectors() * inv_sqrt_d.asDiagonal() * eig.eigenvectors().transpose();
  s.ps = (1 - p.c_sigma) * s.ps + std::sqrt(p.c_sigma * (2 - p.c_sigma) * p.mu_eff) * (c_inv_sqrt * y_w);
  const double ps_norm = s.ps.norm();
  const double decay = 1 - std::pow(1 - p.c_sigma, 2.0 * (s.iteration + 1));
  const bool h_sigma = ps_norm / std::sqrt(decay) < (1.4 + 2.0 / (n + 1)) * p.chi_n;
  s.pc = (1 - p.c_c) * s.pc + (h_sigma ? std::sqrt(p.c_c * (2 - p.c_c) * p.mu_eff) : 0.0) * y_w;

  // Covariance: rank-one and rank-mu updates, then the step size from the path length.
  const double lost = h_sigma ? 0.0 : p.c_1 * p.c_c * (2 - p.c_c);
  s.cov = (1 - p.c_1 - p.c_mu + lost) * s.cov + p.c_1 * s.pc * s.pc.transpose() + p.c_mu * rank_mu;
  s.cov = 0.5 * (s.cov + s.cov.transpose()).eval();  // keep it exactly symmetric
  s.sigma *= std::exp(p.c_sigma / p.d_sigma * (ps_norm / p.chi_n - 1));
  ++s.iteration;

  const Individual& gen_best = evaluated[order.front()];
  if (gen_best.evaluation.valid) s.best_history.push_back(gen_best.evaluation.fitness);
  const auto keep = static_cast<std::size_t>(history_length(n, s.lambda));
  if (s.best_history.size() > keep)
    s.best_history.erase(s.best_history.begin(),
                         s.best_history.begin() + static_cast<std::ptrdiff_t>(s.best_history.size() - keep));
  apply_margin(s, integer_, cell_width_);
  if (const CmaesStop why =
          stop_criterion(s, params_, Eigen::SelfAdjointEigenSolver<MatrixXd>(s.cov).eigenvalues());
      why != CmaesStop::kNone) {
    s.last_stop = why;
    (s.restarts < params_.max_restarts ? s.restart_pending : s.finished) = true;
  }
  next.strategy = encode(s);
  if (current.members.empty() || better(gen_best.evaluation, current.members.front().evaluation))
    next.members = {gen_best};
  return next;
}

}  // namespace finforge
