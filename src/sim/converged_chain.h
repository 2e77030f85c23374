// The resolution ladder two callers climb: the multi-fidelity refinement of an evolution's winners
// (evolve/refinement.h) and the tank's converged predictions (trials/tank_resolution.h). A design is put
// on N segments with distributed forces (which converge faster in N than the paper's lumped ones;
// docs/shaped-fins.md) and the chain step (the dense step's equations in linear time, so a 48-segment
// rung costs about 5x a 6-segment one, not 50x; docs/results.md), and a doubling has settled when it
// moved a figure by at most a tolerance of the finer one.
#pragma once

#include <cmath>

#include "sim/fin_design.h"

namespace finforge {

inline FinDesign on_converging_chain(FinDesign design, int segments) {
  design.fin.segments = segments;
  design.simulation.hydro_distribution = HydroDistribution::kDistributed;
  design.simulation.constraint_solver = ConstraintSolver::kChain;
  return design;
}

inline bool doubling_settled(double coarser, double finer, double tolerance) {
  return std::abs(finer - coarser) <= tolerance * std::abs(finer);
}

}  // namespace finforge
