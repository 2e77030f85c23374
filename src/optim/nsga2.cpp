#include "optim/nsga2.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "optim/pareto.h"

namespace finforge {
namespace {

constexpr double kSameValue = 1e-14;  // Deb's EPS: parents this close are not crossed

// SBX's spread factor for one side: beta from the distance to the bound (Deb's realcross).
double spread_factor(double beta, double eta, double u) {
  const double alpha = 2.0 - std::pow(beta, -(eta + 1.0));
  return u <= 1.0 / alpha ? std::pow(u * alpha, 1.0 / (eta + 1.0))
                          : std::pow(1.0 / (2.0 - u * alpha), 1.0 / (eta + 1.0));
}

}  // namespace

ParetoRanks pareto_ranks(const std::vector<Individual>& members) {
  std::vector<ObjectiveVector> points;
  std::vector<std::size_t> valid, invalid;
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (members[i].evaluation.valid) {
      valid.push_back(i);
      points.push_back(members[i].evaluation.objectives);
    } else {
      invalid.push_back(i);
    }
  }
  ParetoRanks out{std::vector<int>(members.size(), 0), std::vector<double>(members.size(), 0.0)};
  const auto fronts = non_dominated_fronts(points);
  for (std::size_t f = 0; f < fronts.size(); ++f) {
    const std::vector<double> crowding = crowding_distances(points, fronts[f]);
    for (std::size_t k = 0; k < fronts[f].size(); ++k) {
      out.rank[valid[fronts[f][k]]] = static_cast<int>(f);
      out.crowding[valid[fronts[f][k]]] = crowding[k];
    }
  }
  for (const std::size_t i : invalid) out.rank[i] = static_cast<int>(fronts.size());  // crowding 0
  return out;
}

std::vector<Individual> first_front(const Population& population) {
  const ParetoRanks ranks = pareto_ranks(population.members);
  std::vector<Individual> out;
  for (std::size_t i = 0; i < population.members.size(); ++i)
    if (ranks.rank[i] == 0 && population.members[i].evaluation.valid) out.push_back(population.members[i]);
  return out;
}

std::vector<Genes> Nsga2::initial(const std::vector<GeneBounds>& bounds) {
  std::vector<Genes> out;
  for (int k = 0; k < params_.population; ++k) {
    Genes g(bounds.size());
    for (std::size_t i = 0; i < bounds.size(); ++i) g[i] = engine_.uniform(bounds[i].lower, bounds[i].upper);
    out.push_back(std::move(g));
  }
  return out;
}

// Binary tournament with the crowded-comparison operator; ties go to the first drawn.
std::size_t Nsga2::tournament(const ParetoRanks& ranks) {
  const std::size_t a = engine_.index(ranks.rank.size()), b = engine_.index(ranks.rank.size());
  if (ranks.rank[b] < ranks.rank[a] ||
      (ranks.rank[b] == ranks.rank[a] && ranks.crowding[b] > ranks.crowding[a]))
    return b;
  return a;
}

void Nsga2::crossover(Genes& a, Genes& b, const std::vector<GeneBounds>& bounds) {
  if (engine_.uniform() > params_.crossover_rate) return;
  const double eta = params_.crossover_eta;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (engine_.uniform() > 0.5 || std::fabs(a[i] - b[i]) <= kSameValue) continue;
    const double y1 = std::min(a[i], b[i]), y2 = std::max(a[i], b[i]);
    const double lo = bounds[i].lower, hi = bounds[i].upper;
    const double u = engine_.uniform();
    const double c1 =
        0.5 * ((y1 + y2) - spread_factor(1.0 + 2.0 * (y1 - lo) / (y2 - y1), eta, u) * (y2 - y1));
    const double c2 =
        0.5 * ((y1 + y2) + spread_factor(1.0 + 2.0 * (hi - y2) / (y2 - y1), eta, u) * (y2 - y1));
    const double k1 = std::clamp(c1, lo, hi), k2 = std::clamp(c2, lo, hi);
    if (engine_.uniform() <= 0.5) {
      a[i] = k2;
      b[i] = k1;
    } else {
      a[i] = k1;
      b[i] = k2;
    }
  }
}

void Nsga2::mutate(Genes& g, const std::vector<GeneBounds>& bounds) {
  const double rate =
      params_.mutation_rate >= 0 ? params_.mutation_rate : 1.0 / static_cast<double>(g.size());
  const double power = 1.0 / (params_.mutation_eta + 1.0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (engine_.uniform() > rate) continue;
    const double lo = bounds[i].lower, hi = bounds[i].upper;
    const double d1 = (g[i] - lo) / (hi - lo), d2 = (hi - g[i]) / (hi - lo);
    const double u = engine_.uniform();
    double dq = 0;
    if (u <= 0.5) {
      const double v = 2.0 * u + (1.0 - 2.0 * u) * std::pow(1.0 - d1, params_.mutation_eta + 1.0);
      dq = std::pow(v, power) - 1.0;
    } else {
      const double v = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * std::pow(1.0 - d2, params_.mutation_eta + 1.0);
      dq = 1.0 - std::pow(v, power);
    }
    g[i] = std::clamp(g[i] + dq * (hi - lo), lo, hi);
  }
}

std::vector<Genes> Nsga2::propose(const Population& current, const std::vector<GeneBounds>& bounds) {
  const ParetoRanks ranks = pareto_ranks(current.members);
  std::vector<Genes> out;
  while (static_cast<int>(out.size()) < params_.population) {
    Genes a = current.members[tournament(ranks)].genes;
    Genes b = current.members[tournament(ranks)].genes;
    crossover(a, b, bounds);
    mutate(a, bounds);
    mutate(b, bounds);
    out.push_back(std::move(a));
    if (static_cast<int>(out.size()) < params_.population) out.push_back(std::move(b));
  }
  return out;
}

Population Nsga2::accept(const Population& current, std::vector<Individual> evaluated) const {
  Population next;
  next.generation = current.members.empty() ? 0 : current.generation + 1;
  std::vector<Individual> all = current.members;
  for (auto& child : evaluated) all.push_back(std::move(child));
  const ParetoRanks ranks = pareto_ranks(all);
  std::vector<std::size_t> order(all.size());
  std::iota(order.begin(), order.end(), 0);
  // Front by front, the last one cut by crowding distance; stable, so ties keep parents first.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (ranks.rank[a] != ranks.rank[b]) return ranks.rank[a] < ranks.rank[b];
    return ranks.crowding[a] > ranks.crowding[b];
  });
  order.resize(std::min(order.size(), static_cast<std::size_t>(params_.population)));
  std::sort(order.begin(), order.end());  // member order: survivors in the order they arrived
  for (const std::size_t i : order) next.members.push_back(std::move(all[i]));
  return next;
}

}  // namespace finforge
