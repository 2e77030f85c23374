// The fin's segment chain, the one thing built here: per-segment masses, inertias, joint stiffnesses and
// damping from the chord queries of fin_design.h (the planform d(s), the thickness h(s) and the bands
// under each segment; docs/shaped-fins.md).
// A uniform fin gets exactly the scalar formulas of fin_design.h, so the paper's rectangle is unchanged.
#pragma once

#include <vector>

#include "sim/fin_design.h"

namespace finforge {

struct FinChain {
  std::vector<double> plate_mass_kg;        // per segment: integral of rho d h ds
  std::vector<double> added_mass_kg;        // per segment: integral of (pi/4) c rho_w d^2 ds
  std::vector<double> yaw_inertia_kg_m2;    // per segment, about its centre: rho d h ((s - s_c)^2 + h^2/12)
  std::vector<double> added_inertia_kg_m2;  // per segment: integral of m(s) (s - s_c)^2 ds (distributed)
  std::vector<double> joint_stiffness_n_m;  // per passive joint (N - 1): 1 / integral of ds / (E I) over
                                            // its share, an (N - 1)-th of the chord
  std::vector<double> joint_damping_n_m_s;  // per passive joint: tau k, tau of the band under the joint
  double tip_added_mass_per_length = 0.0;   // kg/m, of the trailing-edge span
};

FinChain fin_chain(const FinDesign& design);

}  // namespace finforge
