// The constraint forces of a planar open chain (body, then fin segments, each joined to the next by a pin
// and a one-axis angular row) in time linear in the chain's length.
//
// It solves the equations ODE's dense step (dWorldStep) solves for the same joints, restricted to the
// plane: per joint a pin's two in-plane rows (ODE's ball joint, whose third row carries no force while
// every body stays in the plane) and the angular motor's row (the servo's velocity row, or a passive
// joint's spring as a zero-width stop):
//   (J M^-1 J^T + CFM / h) lambda = c / h - J (v / h + M^-1 f_ext),   lo <= lambda <= hi,
// with the same Jacobians, ERP and CFM (ode/src/step.cpp, joints/ball.cpp and joint.cpp's addLimot, ODE
// 0.16). A chain's J M^-1 J^T is block tridiagonal (joint i touches only joints i-1 and i+1 through a
// shared body), so a block LDL^T factorisation solves it in O(N) 3x3 blocks, where ODE factorises the
// dense 4N x 4N matrix in O(N^3) (Baraff, "Linear-time dynamics using Lagrange multipliers", SIGGRAPH
// 1996). One row may be bounded (the servo's torque limit): the solution of a positive-definite problem
// with one boxed unknown is the free solution moved along A^-1 e_k until that unknown meets its bound.
//
// No ODE here: the rollout (simulation.cpp) gathers the bodies' state, calls solve(), and applies the
// forces before ODE integrates the bodies.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace finforge {

// One body of the chain in the world frame, SI: what the solve needs of its state.
struct ChainBodyState {
  double inverse_mass = 0.0, inverse_yaw_inertia = 0.0;
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double angular_velocity = 0.0;
  Eigen::Vector2d force = Eigen::Vector2d::Zero();  // external, this step
  double torque = 0.0;                              // external, about z
};

// Joint i between body i (the parent) and body i + 1 (the child).
struct ChainJointRows {
  Eigen::Vector2d parent_arm = Eigen::Vector2d::Zero();  // from the parent's centre to the pin, m
  Eigen::Vector2d child_arm = Eigen::Vector2d::Zero();   // from the child's centre to the pin, m
  Eigen::Vector2d pin_gap = Eigen::Vector2d::Zero();     // the child's pin point minus the parent's, m
  double pin_erp = 0.2, pin_cfm = 0.0;
  // The angular row: the relative rate w_parent - w_child is driven to angle_rhs (rad/s, ODE's c:
  // a motor's velocity, or a stop's -ERP/h times its angle), softened by angle_cfm.
  double angle_rhs = 0.0, angle_cfm = 0.0;
  double angle_lo = -1e300, angle_hi = 1e300;  // N m; only joint 0's row may be bounded
};

// Per joint: the pin's force on the parent (N; minus that on the child) and the angular row's torque on
// the parent (N m; minus that on the child).
struct ChainJointForce {
  Eigen::Vector2d pin_force = Eigen::Vector2d::Zero();
  double torque = 0.0;
};

class ChainConstraintSolver {
 public:
  // Sized once for a chain of `joints` joints (joints + 1 bodies): solve() allocates nothing.
  explicit ChainConstraintSolver(int joints);

  // The constraint forces for one step of `step_s`; bodies.size() == joints + 1. Bodies' arms and
  // state as at the start of the step (ODE's).
  void solve(const std::vector<ChainBodyState>& bodies, const std::vector<ChainJointRows>& joints,
             double step_s, std::vector<ChainJointForce>& forces);

 private:
  using Mat3 = Eigen::Matrix3d;
  using Vec3 = Eigen::Vector3d;
  void assemble(const std::vector<ChainBodyState>& bodies, const std::vector<ChainJointRows>& joints,
                double step_s);
  void factorise();
  void substitute(const std::vector<Vec3>& rhs, std::vector<Vec3>& x);

  std::vector<Mat3> parent_jacobian_, child_jacobian_;  // 3 rows x (vx, vy, w) of each body
  std::vector<Mat3> diagonal_, upper_;                  // A's blocks: A(i,i), A(i,i+1)
  std::vector<Mat3> pivot_inverse_, lower_;             // the LDL^T factors' D^-1 and L
  std::vector<Vec3> rhs_, lambda_, unit_response_, scratch_;
};

}  // namespace finforge
