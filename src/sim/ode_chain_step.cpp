#include "sim/ode_chain_step.h"

#include <utility>

namespace finforge {
namespace {

using Vec2 = Eigen::Vector2d;

// R * local for a body held in the plane (ODE's rotation is row-major 3x4).
Vec2 to_world(dBodyID b, const Vec2& local) {
  const dReal* r = dBodyGetRotation(b);
  return Vec2(r[0] * local.x() + r[1] * local.y(), r[4] * local.x() + r[5] * local.y());
}

// The body's velocity and this step's external force; its inverse masses are kept from the start.
void read_state(dBodyID b, ChainBodyState& s) {
  const dReal* v = dBodyGetLinearVel(b);
  s.velocity = Vec2(v[0], v[1]);
  s.angular_velocity = dBodyGetAngularVel(b)[2];
  const dReal* f = dBodyGetForce(b);
  s.force = Vec2(f[0], f[1]);
  s.torque = dBodyGetTorque(b)[2];
}

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

OdeChainStep::OdeChainStep(std::vector<dBodyID> bodies, std::vector<OdeChainJoint> joints, double pin_erp,
                           double pin_cfm, double servo_cfm, double servo_torque_limit_n_m)
    : bodies_(std::move(bodies)),
      joints_(std::move(joints)),
      pin_erp_(pin_erp),
      pin_cfm_(pin_cfm),
      servo_cfm_(servo_cfm),
      servo_torque_limit_(servo_torque_limit_n_m),
      states_(bodies_.size()),
      rows_(joints_.size()),
      forces_(joints_.size()),
      solver_(static_cast<int>(joints_.size())) {
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    dMass m;
    dBodyGetMass(bodies_[b], &m);
    states_[b].inverse_mass = 1.0 / m.mass;
    states_[b].inverse_yaw_inertia = 1.0 / m.I[10];  // I is 3x4 row-major: I_zz
  }
}

double OdeChainStep::add_constraint_forces(double servo_rate, const std::vector<double>& ode_angles,
                                           double step_s) {
  for (std::size_t b = 0; b < bodies_.size(); ++b) read_state(bodies_[b], states_[b]);
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const dBodyID parent = bodies_[i], child = bodies_[i + 1];
    ChainJointRows& r = rows_[i];
    r.parent_arm = to_world(parent, joints_[i].parent_anchor_local);
    r.child_arm = to_world(child, joints_[i].child_anchor_local);
    const dReal *pp = dBodyGetPosition(parent), *pc = dBodyGetPosition(child);
    r.pin_gap = (r.child_arm + Vec2(pc[0], pc[1])) - (r.parent_arm + Vec2(pp[0], pp[1]));
    r.pin_erp = pin_erp_;
    r.pin_cfm = pin_cfm_;
    if (i == 0) {  // the servo: a velocity motor within its torque limit
      r.angle_rhs = servo_rate;
      r.angle_cfm = servo_cfm_;
      r.angle_lo = -servo_torque_limit_;
      r.angle_hi = servo_torque_limit_;
    } else {  // a spring: a zero-width stop at the joint's angle
      r.angle_rhs = -joints_[i].stop_erp / step_s * ode_angles[i];
      r.angle_cfm = joints_[i].stop_cfm;
    }
  }
  solver_.solve(states_, rows_, step_s, forces_);
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const ChainJointForce& f = forces_[i];
    const double parent_torque = cross(rows_[i].parent_arm, f.pin_force) + f.torque;
    const double child_torque = -cross(rows_[i].child_arm, f.pin_force) - f.torque;
    dBodyAddForce(bodies_[i], f.pin_force.x(), f.pin_force.y(), 0.0);
    dBodyAddTorque(bodies_[i], 0.0, 0.0, parent_torque);
    dBodyAddForce(bodies_[i + 1], -f.pin_force.x(), -f.pin_force.y(), 0.0);
    dBodyAddTorque(bodies_[i + 1], 0.0, 0.0, child_torque);
  }
  return -forces_[0].torque;  // the angular row's J2 is -z
}

}  // namespace finforge
