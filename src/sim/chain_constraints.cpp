#include "sim/chain_constraints.h"

#include <Eigen/LU>
#include <algorithm>
#include <stdexcept>

namespace finforge {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// The rows (pin x, pin y, angle) against a body's (vx, vy, w): ODE's J1 for the parent (J1l = I,
// J1a = -[a]x, angular +z) and J2 for the child (J2l = -I, J2a = +[a]x, angular -z), in the plane.
Mat3 parent_rows(const Eigen::Vector2d& arm) {
  Mat3 j;
  j << 1, 0, -arm.y(), 0, 1, arm.x(), 0, 0, 1;
  return j;
}
Mat3 child_rows(const Eigen::Vector2d& arm) {
  Mat3 j;
  j << -1, 0, arm.y(), 0, -1, -arm.x(), 0, 0, -1;
  return j;
}

Vec3 inverse_mass_times(const ChainBodyState& b, const Vec3& u) {
  return Vec3(b.inverse_mass * u.x(), b.inverse_mass * u.y(), b.inverse_yaw_inertia * u.z());
}

// J W J'^T for one body, W its diagonal inverse mass: the body's share of a block of A. Both Jacobians are
// s [[1, 0, -a_y], [0, 1, a_x], [0, 0, 1]] (s = +1 for the parent's rows, -1 for the child's), so the
// product is written out on their non-zero entries: the same sums in the same order as the dense
// (J W) J'^T, so the same bits, for a quarter of its work.
Mat3 through_body(const Mat3& j, const ChainBodyState& b, const Mat3& j_other) {
  const double m = b.inverse_mass, i = b.inverse_yaw_inertia;
  const double jx = j(0, 2) * i, jy = j(1, 2) * i, jz = j(2, 2) * i;        // J's third column times 1/I
  const double lx = j(0, 0) * m, ly = j(1, 1) * m;                          // J's diagonal times 1/m
  const double ox = j_other(0, 2), oy = j_other(1, 2), oz = j_other(2, 2);  // J''s third column
  Mat3 out;
  out << lx * j_other(0, 0) + jx * ox, jx * oy, jx * oz,  //
      jy * ox, ly * j_other(1, 1) + jy * oy, jy * oz,     //
      jz * ox, jz * oy, jz * oz;
  return out;
}

}  // namespace

ChainConstraintSolver::ChainConstraintSolver(int joints)
    : parent_jacobian_(joints),
      child_jacobian_(joints),
      diagonal_(joints),
      upper_(joints),
      pivot_inverse_(joints),
      lower_(joints),
      rhs_(joints),
      lambda_(joints),
      unit_response_(joints),
      scratch_(joints) {}

void ChainConstraintSolver::assemble(const std::vector<ChainBodyState>& bodies,
                                     const std::vector<ChainJointRows>& joints, double h) {
  const std::size_t n = joints.size();
  for (std::size_t i = 0; i < n; ++i) {
    parent_jacobian_[i] = parent_rows(joints[i].parent_arm);
    child_jacobian_[i] = child_rows(joints[i].child_arm);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const ChainJointRows& r = joints[i];
    const ChainBodyState &parent = bodies[i], &child = bodies[i + 1];
    diagonal_[i] = through_body(parent_jacobian_[i], parent, parent_jacobian_[i]) +
                   through_body(child_jacobian_[i], child, child_jacobian_[i]);
    diagonal_[i].diagonal() += Vec3(r.pin_cfm, r.pin_cfm, r.angle_cfm) / h;
    if (i + 1 < n) upper_[i] = through_body(child_jacobian_[i], child, parent_jacobian_[i + 1]);
    // c / h - J (v / h + M^-1 f_ext); ODE's c for the pin is ERP / h times its gap.
    const Vec3 c(r.pin_erp / h * r.pin_gap.x(), r.pin_erp / h * r.pin_gap.y(), r.angle_rhs);
    const Vec3 u_parent = Vec3(parent.velocity.x(), parent.velocity.y(), parent.angular_velocity) / h +
                          inverse_mass_times(parent, Vec3(parent.force.x(), parent.force.y(), parent.torque));
    const Vec3 u_child = Vec3(child.velocity.x(), child.velocity.y(), child.angular_velocity) / h +
                         inverse_mass_times(child, Vec3(child.force.x(), child.force.y(), child.torque));
    rhs_[i] = c / h - parent_jacobian_[i] * u_parent - child_jacobian_[i] * u_child;
  }
}

// A = L D L^T with L unit lower block-bidiagonal: D_0 = A_00, L_i = A_(i-1,i)^T D_(i-1)^-1,
// D_i = A_ii - L_i A_(i-1,i).
void ChainConstraintSolver::factorise() {
  const std::size_t n = diagonal_.size();
  pivot_inverse_[0] = diagonal_[0].inverse();
  for (std::size_t i = 1; i < n; ++i) {
    lower_[i] = upper_[i - 1].transpose() * pivot_inverse_[i - 1];
    pivot_inverse_[i] = (diagonal_[i] - lower_[i] * upper_[i - 1]).inverse();
  }
}

void ChainConstraintSolver::substitute(const std::vector<Vec3>& rhs, std::vector<Vec3>& x) {
  const std::size_t n = diagonal_.size();
  scratch_[0] = rhs[0];
  for (std::size_t i = 1; i < n; ++i) scratch_[i] = rhs[i] - lower_[i] * scratch_[i - 1];
  x[n - 1] = pivot_inverse_[n - 1] * scratch_[n - 1];
  for (std::size_t i = n - 1; i-- > 0;)
    x[i] = pivot_inverse_[i] * scratch_[i] - lower_[i + 1].transpose() * x[i + 1];
}

void ChainConstraintSolver::solve(const std::vector<ChainBodyState>& bodies,
                                  const std::vector<ChainJointRows>& joints, double step_s,
                                  std::vector<ChainJointForce>& forces) {
  const std::size_t n = joints.size();
  if (n != diagonal_.size() || bodies.size() != n + 1)
    throw std::logic_error("ChainConstraintSolver: the chain's size changed");
  for (std::size_t i = 1; i < n; ++i)
    if (joints[i].angle_lo > -1e300 || joints[i].angle_hi < 1e300)
      throw std::logic_error("ChainConstraintSolver: only joint 0's angular row may be bounded");
  assemble(bodies, joints, step_s);
  factorise();
  substitute(rhs_, lambda_);
  // The servo's torque limit: the one boxed unknown, moved to its bound along A^-1 e.
  const double free_torque = lambda_[0].z();
  const double bounded = std::clamp(free_torque, joints[0].angle_lo, joints[0].angle_hi);
  if (bounded != free_torque) {
    for (std::size_t i = 0; i < n; ++i) rhs_[i].setZero();
    rhs_[0].z() = 1.0;
    substitute(rhs_, unit_response_);
    const double t = (bounded - free_torque) / unit_response_[0].z();
    for (std::size_t i = 0; i < n; ++i) lambda_[i] += t * unit_response_[i];
    lambda_[0].z() = bounded;  // exactly at the bound, as ODE's LCP leaves it
  }
  forces.resize(n);
  for (std::size_t i = 0; i < n; ++i) forces[i] = {lambda_[i].head<2>(), lambda_[i].z()};
}

}  // namespace finforge
