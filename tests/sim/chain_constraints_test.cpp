// The chain step: its linear-time solve against a dense solve of the same system, and whole rollouts
// against ODE's dense step on uniform, shaped, graded, soft and rigid fins.
#include "sim/chain_constraints.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "core/error.h"
#include "sim/design_io.h"
#include "sim/simulation.h"

namespace finforge {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;

// A chain of bodies of very different masses (a heavy body, light segments) with stiff rows: the case
// the iterative step fails on.
struct RandomChain {
  std::vector<ChainBodyState> bodies;
  std::vector<ChainJointRows> joints;
};

RandomChain random_chain(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomChain c;
  for (int b = 0; b <= n; ++b) {
    ChainBodyState s;
    s.inverse_mass = b == 0 ? 1.0 / 0.9 : 1.0 / (0.02 * (1.5 + u(rng)));
    s.inverse_yaw_inertia = b == 0 ? 1.0 / 3e-3 : 1.0 / (2e-7 * (1.5 + u(rng)));
    s.velocity = Vector2d(u(rng), u(rng)) * 0.1;
    s.angular_velocity = u(rng) * 5.0;
    s.force = Vector2d(u(rng), u(rng)) * 0.01;
    s.torque = u(rng) * 1e-4;
    c.bodies.push_back(s);
  }
  for (int i = 0; i < n; ++i) {
    ChainJointRows r;
    const double yaw = 0.4 * u(rng);
    r.parent_arm = Vector2d(-std::cos(yaw), -std::sin(yaw)) * (i == 0 ? 0.09 : 0.005);
    r.child_arm = Vector2d(std::cos(yaw + 0.1), std::sin(yaw + 0.1)) * 0.005;
    r.pin_gap = Vector2d(u(rng), u(rng)) * 1e-6;
    r.pin_erp = 0.2;
    r.pin_cfm = 1e-10;
    r.angle_rhs = u(rng) * 3.0;
    r.angle_cfm = i == 0 ? 1e-10 : 0.5 * (1.5 + u(rng));
    c.joints.push_back(r);
  }
  return c;
}

// The same system assembled densely, row by row from the Jacobian (3 rows a joint, 3 columns a body).
void dense_system(const RandomChain& c, double h, MatrixXd& a, VectorXd& b) {
  const int n = static_cast<int>(c.joints.size()), nb = n + 1;
  MatrixXd j = MatrixXd::Zero(3 * n, 3 * nb);
  VectorXd w(3 * nb), u(3 * nb), cvec(3 * n), cfm(3 * n);
  for (int k = 0; k < nb; ++k) {
    const ChainBodyState& s = c.bodies[k];
    w.segment<3>(3 * k) << s.inverse_mass, s.inverse_mass, s.inverse_yaw_inertia;
    u.segment<3>(3 * k) << s.velocity.x() / h + s.inverse_mass * s.force.x(),
        s.velocity.y() / h + s.inverse_mass * s.force.y(),
        s.angular_velocity / h + s.inverse_yaw_inertia * s.torque;
  }
  for (int i = 0; i < n; ++i) {
    const ChainJointRows& r = c.joints[i];
    // the pin: (v_p + w_p x a_p) - (v_c + w_c x a_c); the angle: w_p - w_c
    j.block<3, 3>(3 * i, 3 * i) << 1, 0, -r.parent_arm.y(), 0, 1, r.parent_arm.x(), 0, 0, 1;
    j.block<3, 3>(3 * i, 3 * i + 3) << -1, 0, r.child_arm.y(), 0, -1, -r.child_arm.x(), 0, 0, -1;
    cvec.segment<3>(3 * i) << r.pin_erp / h * r.pin_gap.x(), r.pin_erp / h * r.pin_gap.y(), r.angle_rhs;
    cfm.segment<3>(3 * i) << r.pin_cfm, r.pin_cfm, r.angle_cfm;
  }
  a = j * w.asDiagonal() * j.transpose();
  a.diagonal() += cfm / h;
  b = cvec / h - j * u;
}

VectorXd stacked(const std::vector<ChainJointForce>& f) {
  VectorXd x(3 * f.size());
  for (std::size_t i = 0; i < f.size(); ++i) x.segment<3>(3 * i) << f[i].pin_force, f[i].torque;
  return x;
}

TEST(ChainConstraints, TheLinearTimeSolveEqualsADenseSolveOfTheSameSystem) {
  const double h = 0.004;
  for (const int n : {1, 3, 12, 48}) {
    const RandomChain c = random_chain(n, 7u + n);
    MatrixXd a;
    VectorXd b;
    dense_system(c, h, a, b);
    const VectorXd dense = a.ldlt().solve(b);
    ChainConstraintSolver solver(n);
    std::vector<ChainJointForce> f;
    solver.solve(c.bodies, c.joints, h, f);
    const VectorXd chain = stacked(f);
    EXPECT_LT((chain - dense).norm(), 1e-9 * dense.norm()) << n << " joints";
    EXPECT_LT((a * chain - b).norm(), 1e-9 * b.norm()) << n << " joints";
  }
}

TEST(ChainConstraints, ABoundedServoRowIsTheBoxedProblemsSolution) {
  const double h = 0.004;
  RandomChain c = random_chain(12, 3u);
  MatrixXd a;
  VectorXd b;
  dense_system(c, h, a, b);
  const double free_torque = a.ldlt().solve(b)(2);
  ASSERT_NE(free_torque, 0.0);
  c.joints[0].angle_hi = 0.5 * std::abs(free_torque);
  c.joints[0].angle_lo = -0.5 * std::abs(free_torque);
  ChainConstraintSolver solver(12);
  std::vector<ChainJointForce> f;
  solver.solve(c.bodies, c.joints, h, f);
  const VectorXd x = stacked(f);
  // At its bound, on the side the free solution was; every other row's equation holds; the bounded
  // row's residual A x - b has the sign of a minimum held at that bound (the LCP's complementarity:
  // <= 0 at the upper bound, >= 0 at the lower).
  EXPECT_DOUBLE_EQ(x(2), std::copysign(0.5 * std::abs(free_torque), free_torque));
  VectorXd residual = a * x - b;
  const double bounded_residual = residual(2);
  residual(2) = 0.0;
  EXPECT_LT(residual.norm(), 1e-9 * b.norm());
  EXPECT_LT(bounded_residual * free_torque, 0.0);
}

// ---- whole rollouts: the chain step against ODE's dense step ----

FinDesign with_solver(FinDesign d, ConstraintSolver solver) {
  d.simulation.constraint_solver = solver;
  return d;
}

FinBand band(double end, double modulus_pa, double density = 1170.0) {
  return {end, {"", modulus_pa, density}};
}

void expect_chain_matches_dense(const FinDesign& design, const std::string& what) {
  const SimulationResult dense = simulate(make_model(with_solver(design, ConstraintSolver::kDense)));
  const SimulationResult chain = simulate(make_model(with_solver(design, ConstraintSolver::kChain)));
  ASSERT_EQ(dense.valid, chain.valid) << what << ": " << dense.error << " / " << chain.error;
  if (!dense.valid) return;
  // The same equations solved two ways: round-off apart, far inside the 0.5 %.
  EXPECT_NEAR(chain.steady_speed_m_s, dense.steady_speed_m_s, 1e-7 * std::abs(dense.steady_speed_m_s))
      << what;
  EXPECT_NEAR(chain.mean_servo_power_w, dense.mean_servo_power_w, 1e-6 * std::abs(dense.mean_servo_power_w))
      << what;
  EXPECT_NEAR(chain.peak_servo_torque_n_m, dense.peak_servo_torque_n_m, 1e-6 * dense.peak_servo_torque_n_m)
      << what;
  EXPECT_NEAR(chain.heading_change_rad, dense.heading_change_rad, 1e-6) << what;
}

TEST(ChainStep, MatchesTheDenseStepOnUniformSoftAndRigidFins) {
  for (const int n : {3, 12, 48}) {
    for (const double modulus : {1e6, 1.9e9, 20e9}) {
      FinDesign d;
      d.simulation.duration_s = 4.0;
      d.fin.segments = n;
      d.fin.material.youngs_modulus_pa = modulus;
      expect_chain_matches_dense(d, std::to_string(n) + " segments, E " + std::to_string(modulus));
    }
  }
}

TEST(ChainStep, MatchesTheDenseStepOnAShapedGradedFinWithDistributedForces) {
  for (const int n : {6, 24}) {
    FinDesign d;
    d.simulation.duration_s = 4.0;
    d.simulation.hydro_distribution = HydroDistribution::kDistributed;
    d.fin.segments = n;
    d.fin.thickness_m = 1.5e-3;
    d.fin.tip_thickness_m = 0.8e-3;
    d.fin.span_profile = {{0.0, 0.020}, {1.0, 0.032}};
    d.fin.bands = {band(0.35, 16.9e6), band(0.7, 9.1e6), band(1.0, 5.3e6)};
    expect_chain_matches_dense(d, "shaped, graded, " + std::to_string(n) + " segments");
  }
}

TEST(ChainStep, MatchesTheDenseStepWhenTheServoSaturates) {
  FinDesign d;
  d.simulation.duration_s = 4.0;
  d.fin.segments = 10;
  const double free_peak = simulate(make_model(d)).peak_servo_torque_n_m;
  d.gait.servo_torque_limit_n_m = 0.5 * free_peak;  // the bound is met every beat
  const SimulationResult limited = simulate(make_model(d));
  ASSERT_TRUE(limited.valid);
  EXPECT_LE(limited.peak_servo_torque_n_m, 0.5 * free_peak * (1 + 1e-12));
  expect_chain_matches_dense(d, "servo at its limit");
}

TEST(ChainStep, AutoTakesTheDenseStepForTheRectangleAndTheChainStepForAShapedFin) {
  FinDesign rectangle;
  rectangle.simulation.duration_s = 3.0;
  rectangle.fin.segments = 6;
  rectangle.fin.span_profile = {{0.0, 0.025}, {1.0, 0.025}};  // lists that describe the rectangle
  ASSERT_EQ(rectangle.simulation.constraint_solver, ConstraintSolver::kAuto);
  EXPECT_FALSE(uses_chain_step(rectangle));
  const auto same_bits = [](const FinDesign& a, const FinDesign& b) {
    const SimulationResult x = simulate(make_model(a)), y = simulate(make_model(b));
    return x.steady_speed_m_s == y.steady_speed_m_s && x.mean_servo_power_w == y.mean_servo_power_w;
  };
  // The paper's rectangle: bit-identical with the dense step, as every earlier figure of it.
  EXPECT_TRUE(same_bits(rectangle, with_solver(rectangle, ConstraintSolver::kDense)));
  FinDesign shaped = rectangle;
  shaped.fin.span_profile = {{0.0, 0.020}, {1.0, 0.032}};
  EXPECT_TRUE(uses_chain_step(shaped));
  EXPECT_TRUE(same_bits(shaped, with_solver(shaped, ConstraintSolver::kChain)));
  EXPECT_FALSE(same_bits(shaped, with_solver(shaped, ConstraintSolver::kDense)));  // round-off apart
  shaped.simulation.solver_iterations = 20;  // ODE's iterative step takes ODE's joints
  EXPECT_FALSE(uses_chain_step(shaped));
}

TEST(ChainStep, TheDesignFileKeyIsWrittenOnlyWhenNotAutoAndABadValueIsRefusedNamingIt) {
  FinDesign d;
  EXPECT_FALSE(design_to_json(d)["simulation"].contains("constraint_solver"));  // auto: files unchanged
  d.simulation.constraint_solver = ConstraintSolver::kDense;
  EXPECT_EQ(design_to_json(d)["simulation"]["constraint_solver"], "dense");
  EXPECT_EQ(design_from_json(design_to_json(d), "d.json", nullptr).simulation.constraint_solver,
            ConstraintSolver::kDense);
  d.simulation.constraint_solver = ConstraintSolver::kChain;
  const nlohmann::json written = design_to_json(d);
  EXPECT_EQ(written["simulation"]["constraint_solver"], "chain");
  EXPECT_EQ(design_from_json(written, "d.json", nullptr).simulation.constraint_solver,
            ConstraintSolver::kChain);
  nlohmann::json bad = written;
  bad["simulation"]["constraint_solver"] = "sparse";
  try {
    design_from_json(bad, "d.json", nullptr);
    FAIL() << "a bad solver was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "simulation.constraint_solver: 'sparse' is not known (expected auto, dense or chain)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace finforge
