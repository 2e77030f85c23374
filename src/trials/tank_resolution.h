// Lab predictions on a chain that has converged. The paper's 3 lumped segments reproduce its figures but
// not a real fin: a soft fin's speed moves by tens of percent between 3 and 24 segments, and a tank
// measures the real fin. So a plan can predict each fin on the coarsest chain at which its own speed has
// settled, the test the multi-fidelity refinement uses (evolve/refinement.h): 3, 6, 12, ... segments
// with distributed forces until two doublings in a row each move the speed over the tank's timed window
// by at most kTankConvergenceTolerance. The ladder starts at the paper's 3 whatever N the design had, so
// a fin's chain is its own (a candidate made from a fin on 48 segments climbs again from 3). The chain step
// (sim/chain_constraints.h) makes the fine rungs affordable: 24 segments cost about what 6 cost with ODE's
// dense step.
#pragma once

#include <functional>
#include <vector>

#include "core/thread_pool.h"
#include "sim/fin_design.h"

namespace finforge {

inline constexpr double kTankConvergenceTolerance = 0.01;
inline constexpr int kTankFirstSegments = 3;
inline constexpr int kTankMaxSegments = 48;

// Each design (already timed as in the tank: trial_plan.h) on its converged chain, with distributed
// forces and the chain step. A design still moving at kTankMaxSegments is returned there; a design that
// diverges on a rung stays on the last rung it swam. Same designs, same result, whatever the pool.
std::vector<FinDesign> converged_for_the_tank(std::vector<FinDesign> designs, ThreadPool& pool,
                                              const std::function<void()>* interrupt = nullptr);

}  // namespace finforge
