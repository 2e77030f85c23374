#include "sim/root_strain.h"

#include <algorithm>
#include <cmath>

#include "sim/simulation.h"

namespace finforge {
namespace {

class PeakRootAngle : public TrajectoryObserver {
 public:
  void on_frame(const FrameView& frame) override {
    if (frame.joint_angles.size() > 1) peak = std::max(peak, std::abs(frame.joint_angles[1]));
  }
  double peak = 0.0;
};

}  // namespace

RootStrain peak_root_strain(const FinDesign& design) {
  PeakRootAngle observer;
  SimulationOptions options;
  options.observer = &observer;
  options.sample_interval_s = 0.0;  // every step: the peak, not a sample of it
  simulate(make_model(design), options);
  RootStrain r;
  r.peak_joint_angle_rad = observer.peak;
  r.segment_length_m = design.fin.length_m / std::max(1, design.fin.segments);
  // A plate bent to curvature kappa strains kappa h / 2 at its surface; the joint's angle over one
  // segment is the chain's curvature there.
  r.strain = r.peak_joint_angle_rad * design.fin.thickness_m / (2.0 * r.segment_length_m);
  return r;
}

}  // namespace finforge
