#include "trials/tank_resolution.h"

#include <algorithm>
#include <cmath>

#include "sim/batch.h"
#include "sim/converged_chain.h"

namespace finforge {
namespace {

// One design's ladder so far: the speeds of its rungs, coarse to fine.
struct Climb {
  std::vector<int> segments;
  std::vector<double> speeds;
  bool done = false;

  bool settled(double tolerance) const {
    const std::size_t n = speeds.size();
    if (n < 3) return false;
    return doubling_settled(speeds[n - 3], speeds[n - 2], tolerance) &&
           doubling_settled(speeds[n - 2], speeds[n - 1], tolerance);
  }
};

}  // namespace

std::vector<FinDesign> converged_for_the_tank(std::vector<FinDesign> designs, ThreadPool& pool,
                                              const std::function<void()>* interrupt) {
  std::vector<Climb> climbs(designs.size());
  for (Climb& c : climbs) c.segments.push_back(kTankFirstSegments);
  while (true) {
    std::vector<FinDesign> rung;
    std::vector<std::size_t> who;
    for (std::size_t i = 0; i < designs.size(); ++i)
      if (!climbs[i].done) {
        rung.push_back(on_converging_chain(designs[i], climbs[i].segments.back()));
        who.push_back(i);
      }
    if (rung.empty()) break;
    const std::vector<SimulationResult> r = simulate_all(rung, pool, interrupt);
    for (std::size_t k = 0; k < who.size(); ++k) {
      Climb& c = climbs[who[k]];
      if (!r[k].valid) {  // stays on the last rung it swam (or its own chain if none)
        c.segments.pop_back();
        c.done = true;
        continue;
      }
      c.speeds.push_back(r[k].steady_speed_m_s);
      const int next = std::min(2 * c.segments.back(), kTankMaxSegments);
      c.done = c.settled(kTankConvergenceTolerance) || next == c.segments.back();
      if (!c.done) c.segments.push_back(next);
    }
  }
  for (std::size_t i = 0; i < designs.size(); ++i)
    if (!climbs[i].segments.empty()) designs[i] = on_converging_chain(designs[i], climbs[i].segments.back());
  return designs;
}

}  // namespace finforge
