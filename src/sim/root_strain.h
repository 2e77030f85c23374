// The bending strain a fin's root sees while it swims: what a print must survive at the clamp.
#pragma once

#include "sim/fin_design.h"

namespace finforge {

// The root joint's largest bend over a run of `design`, and the surface strain it means.
struct RootStrain {
  double peak_joint_angle_rad = 0.0;  // the first passive joint's largest |angle|
  double segment_length_m = 0.0;      // the bend is spread over the root segment
  double strain = 0.0;                // eps = theta h / (2 l_segment): the plate's surface, a fraction
};

// One simulation of `design` (every step observed). A rigid chain (no passive joint) strains 0.
RootStrain peak_root_strain(const FinDesign& design);

}  // namespace finforge
