#include "optim/pareto.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace finforge {

bool dominates(const ObjectiveVector& a, const ObjectiveVector& b) {
  bool strictly = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] < b[i]) return false;
    if (a[i] > b[i]) strictly = true;
  }
  return strictly;
}

std::vector<std::vector<std::size_t>> non_dominated_fronts(const std::vector<ObjectiveVector>& points) {
  const std::size_t n = points.size();
  std::vector<std::vector<std::size_t>> dominated_by_me(n);
  std::vector<int> domination_count(n, 0);
  std::vector<std::vector<std::size_t>> fronts(1);
  for (std::size_t p = 0; p < n; ++p) {
    for (std::size_t q = 0; q < n; ++q) {
      if (dominates(points[p], points[q])) {
        dominated_by_me[p].push_back(q);
      } else if (dominates(points[q], points[p])) {
        ++domination_count[p];
      }
    }
    if (domination_count[p] == 0) fronts[0].push_back(p);
  }
  while (!fronts.back().empty()) {
    std::vector<std::size_t> next;
    for (const std::size_t p : fronts.back())
      for (const std::size_t q : dominated_by_me[p])
        if (--domination_count[q] == 0) next.push_back(q);
    std::sort(next.begin(), next.end());
    fronts.push_back(std::move(next));
  }
  fronts.pop_back();
  return fronts;
}

std::vector<double> crowding_distances(const std::vector<ObjectiveVector>& points,
                                       const std::vector<std::size_t>& front) {
  const std::size_t size = front.size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> distance(size, 0.0);
  if (size <= 2) return std::vector<double>(size, kInf);
  std::vector<std::size_t> order(size);
  for (std::size_t m = 0; m < points[front[0]].size(); ++m) {
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return points[front[a]][m] < points[front[b]][m]; });
    const double lo = points[front[order.front()]][m], hi = points[front[order.back()]][m];
    distance[order.front()] = distance[order.back()] = kInf;
    if (!(hi > lo)) continue;
    for (std::size_t k = 1; k + 1 < size; ++k)
      distance[order[k]] += (points[front[order[k + 1]]][m] - points[front[order[k - 1]]][m]) / (hi - lo);
  }
  return distance;
}

namespace {

// Hypervolume of points (all strictly better than the reference) in their first `dims` objectives.
double slice_volume(std::vector<ObjectiveVector> points, const ObjectiveVector& reference, std::size_t dims) {
  if (points.empty()) return 0.0;
  const std::size_t last = dims - 1;
  if (dims == 1) {
    double best = reference[0];
    for (const auto& p : points) best = std::max(best, p[0]);
    return best - reference[0];
  }
  // Sweep the last objective from best to worst: each slab is covered by the points at least that good.
  std::sort(points.begin(), points.end(), [&](const auto& a, const auto& b) { return a[last] > b[last]; });
  double volume = 0.0;
  std::vector<ObjectiveVector> covering;
  for (std::size_t i = 0; i < points.size(); ++i) {
    covering.push_back(points[i]);
    const double lower = i + 1 < points.size() ? points[i + 1][last] : reference[last];
    const double depth = points[i][last] - lower;
    if (depth > 0) volume += depth * slice_volume(covering, reference, last);
  }
  return volume;
}

}  // namespace

double hypervolume(const std::vector<ObjectiveVector>& points, const ObjectiveVector& reference) {
  std::vector<ObjectiveVector> better_than_reference;
  for (const auto& p : points) {
    bool all = true;
    for (std::size_t i = 0; i < reference.size(); ++i) all = all && p[i] > reference[i];
    if (all) better_than_reference.push_back(p);
  }
  // Only the non-dominated points matter, and fewer points make the slicing faster.
  if (better_than_reference.empty()) return 0.0;
  const auto fronts = non_dominated_fronts(better_than_reference);
  std::vector<ObjectiveVector> front;
  for (const std::size_t i : fronts.front()) front.push_back(better_than_reference[i]);
  return slice_volume(std::move(front), reference, reference.size());
}

}  // namespace finforge
