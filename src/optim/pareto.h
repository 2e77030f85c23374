// Pareto tools for multi-objective search (every objective maximised): Deb et al.'s fast
// non-dominated sort and crowding distance (IEEE TEC 6(2), 2002), and the exact hypervolume.
#pragma once

#include <cstddef>
#include <vector>

namespace finforge {

using ObjectiveVector = std::vector<double>;

// a dominates b: no worse in every objective and better in at least one.
bool dominates(const ObjectiveVector& a, const ObjectiveVector& b);

// The fronts, best first, each a list of indices into `points` in increasing order.
std::vector<std::vector<std::size_t>> non_dominated_fronts(const std::vector<ObjectiveVector>& points);

// Crowding distance of each member of one front (indices into `points`), in the front's order: the
// sum over objectives of the normalised gap between each point's neighbours; the extremes of every
// objective get +infinity. A front of one or two points is all infinite.
std::vector<double> crowding_distances(const std::vector<ObjectiveVector>& points,
                                       const std::vector<std::size_t>& front);

// The volume dominated by `points` and dominating `reference` (maximisation: the reference is worse
// than the points in every objective; points not better than it in every objective add nothing).
// Exact, by slicing along the last objective (HSO, While et al. 2006): fine for the fronts of a few
// hundred points in 2-4 objectives that an evolution produces.
double hypervolume(const std::vector<ObjectiveVector>& points, const ObjectiveVector& reference);

}  // namespace finforge
