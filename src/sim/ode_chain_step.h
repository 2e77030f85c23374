// The chain step's side in ODE: the fish's body and its fin segments are ODE bodies that no ODE joint
// connects; each step this adds to them the constraint forces ODE's dense step would have applied for the
// rollout's joints (a pin and an angular row each, sim/chain_constraints.h), and dWorldStep then
// integrates each body alone, in time linear in the chain.
#pragma once

#include <ode/ode.h>

#include <Eigen/Core>
#include <vector>

#include "sim/chain_constraints.h"

namespace finforge {

// What the rollout's joints would have been: ODE-local pin anchors and the angular rows' parameters.
struct OdeChainJoint {
  Eigen::Vector2d parent_anchor_local, child_anchor_local;  // in each body's frame, as ODE's ball keeps them
  double stop_erp = 0.0, stop_cfm = 0.0;                    // a passive joint's spring (unused for joint 0)
};

class OdeChainStep {
 public:
  // bodies: the fish's body, then the segments base to tip; joints.size() == bodies.size() - 1.
  // pin_erp, pin_cfm, servo_cfm: the world's ERP and CFM, as ODE's joints take them at creation.
  OdeChainStep(std::vector<dBodyID> bodies, std::vector<OdeChainJoint> joints, double pin_erp, double pin_cfm,
               double servo_cfm, double servo_torque_limit_n_m);

  // Adds the constraint forces of the step to the bodies (after every other force of the step).
  // servo_rate: the servo row's velocity target (ODE's motor velocity, rad/s); ode_angles: each joint's
  // angle as ODE's angular motor would have been given it (rad). Returns the servo's torque on the
  // first segment about z (ODE's feedback t2[2]), N m.
  double add_constraint_forces(double servo_rate, const std::vector<double>& ode_angles, double step_s);

 private:
  std::vector<dBodyID> bodies_;
  std::vector<OdeChainJoint> joints_;
  double pin_erp_, pin_cfm_, servo_cfm_, servo_torque_limit_;
  std::vector<ChainBodyState> states_;
  std::vector<ChainJointRows> rows_;
  std::vector<ChainJointForce> forces_;
  ChainConstraintSolver solver_;
};

}  // namespace finforge
