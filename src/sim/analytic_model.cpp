#include "sim/analytic_model.h"

#include <Eigen/Dense>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "sim/hydrodynamics.h"

namespace finforge {
namespace {

using hydro::Vec2;
constexpr double kPi = std::numbers::pi;
constexpr int kStepsPerCycle = 2000;
constexpr int kCycles = 4;  // the mean is taken over the last one

struct ServoCommand {
  double angle, rate, acceleration;
};

ServoCommand servo_command(const GaitDef& g, double t) {
  const double w = 2 * kPi * g.frequency_hz;
  return {g.bias_rad + g.amplitude_rad * std::sin(w * t), g.amplitude_rad * w * std::cos(w * t),
          -g.amplitude_rad * w * w * std::sin(w * t)};
}

}  // namespace

namespace {

// The anchored chain: constants from the design, the joint state, and the per-step work arrays.
struct AnchoredChain {
  AnchoredChain(const FinDesign& d, double stream_speed)
      : n(d.fin.segments),
        nq(n - 1),
        l(d.fin.length_m / n),
        m(added_mass_per_length(d.fin, d.water)),
        seg_mass(m * l),
        rot_inertia(d.simulation.hydro_distribution == HydroDistribution::kDistributed
                        ? seg_mass * l * l / 12.0
                        : 0.0),
        k(joint_stiffness(d.fin)),
        c(retardation_time_s(d) * k),
        stream(stream_speed, 0.0),
        q(Eigen::VectorXd::Zero(nq)),
        qd(Eigen::VectorXd::Zero(nq)),
        S(Eigen::MatrixXd::Zero(n, nq)),
        t(n),
        nrm(n),
        A(n, n),
        B(n),
        psi(n),
        psid(n) {
    for (int j = 0; j < n; ++j)
      for (int kq = 0; kq < nq; ++kq) S(j, kq) = (j >= kq + 1) ? 1.0 : 0.0;
  }
  const int n, nq;
  const double l, m, seg_mass, rot_inertia, k, c;
  const Vec2 stream;  // the water moves past the fish at -U: the fin moves at +U
  Eigen::VectorXd q, qd;
  Eigen::MatrixXd S;  // psi_j = theta0 + sum_{k <= j} q_k
  std::vector<Vec2> t, nrm;
  Eigen::MatrixXd A;
  Eigen::VectorXd B, psi, psid;
  // Lever arm of segment j's rotation at segment i's centre: whole segments before it, half its own.
  double arm(int j, int i) const { return j < i ? l : 0.5 * l; }
};

void update_kinematics(AnchoredChain& ch, const ServoCommand& cmd) {
  for (int j = 0; j < ch.n; ++j) {
    ch.psi(j) = cmd.angle + (j > 0 ? ch.q.head(j).sum() : 0.0);
    ch.psid(j) = cmd.rate + (j > 0 ? ch.qd.head(j).sum() : 0.0);
    ch.t[j] = Vec2(-std::cos(ch.psi(j)), -std::sin(ch.psi(j)));
    ch.nrm[j] = hydro::normal_of(ch.t[j]);
  }
}

// Fills A psi'' = B with the added-mass and tip forces; returns the force known before psi'' is.
Vec2 assemble_forces(AnchoredChain& ch) {
  ch.A.setZero();
  ch.B.setZero();
  Vec2 total_force = Vec2::Zero();
  for (int i = 0; i < ch.n; ++i) {
    // Centre velocity and the velocity-product part of its acceleration.
    Vec2 v = ch.stream, a_known = Vec2::Zero();
    for (int j = 0; j <= i; ++j) {
      const double w = ch.arm(j, i);
      v += w * ch.psid(j) * ch.nrm[j];
      a_known -= w * ch.psid(j) * ch.psid(j) * ch.t[j];
    }
    const double v_par = v.dot(ch.t[i]), v_perp = v.dot(ch.nrm[i]);
    // f = -M (a.n) n + M w (v_par n + v_perp t); a = sum_j dc/dpsi_j psi_j'' + a_known.
    const Vec2 known_force = -ch.seg_mass * a_known.dot(ch.nrm[i]) * ch.nrm[i] +
                             ch.seg_mass * ch.psid(i) * (v_par * ch.nrm[i] + v_perp * ch.t[i]);
    for (int j = 0; j <= i; ++j) {
      const double wj = ch.arm(j, i);
      const double nj = wj * ch.nrm[j].dot(ch.nrm[i]);  // n_i . dc_i/dpsi_j
      ch.B(j) += known_force.dot(wj * ch.nrm[j]);
      for (int jj = 0; jj <= i; ++jj)
        ch.A(j, jj) += ch.seg_mass * nj * (ch.arm(jj, i) * ch.nrm[jj].dot(ch.nrm[i]));
    }
    ch.A(i, i) += ch.rot_inertia;
    total_force += known_force;  // the acceleration part is added later, once psi'' is known
  }
  // Trailing-edge force at the tip of the last segment.
  Vec2 tip_v = ch.stream;
  for (int j = 0; j < ch.n; ++j) tip_v += ch.l * ch.psid(j) * ch.nrm[j];
  const Vec2 tip = hydro::tip_force(ch.m, tip_v, ch.t[ch.n - 1]);
  for (int j = 0; j < ch.n; ++j) ch.B(j) += tip.dot(ch.l * ch.nrm[j]);
  return total_force + tip;
}

// Springs and dampers implicit: (Mq + dt C + dt^2 K) qd' = Mq qd + dt (f - K q). Returns the joints'
// accelerations over the step.
Eigen::VectorXd integrate_joints(AnchoredChain& ch, double servo_acceleration, double dt) {
  Eigen::VectorXd qdd_like = Eigen::VectorXd::Zero(ch.nq);
  if (ch.nq == 0) return qdd_like;
  const Eigen::MatrixXd Mq = ch.S.transpose() * ch.A * ch.S;
  const Eigen::VectorXd f =
      ch.S.transpose() * (ch.B - ch.A * Eigen::VectorXd::Ones(ch.n) * servo_acceleration);
  const Eigen::MatrixXd lhs = Mq + (dt * ch.c + dt * dt * ch.k) * Eigen::MatrixXd::Identity(ch.nq, ch.nq);
  const Eigen::VectorXd qd_next = lhs.ldlt().solve(Mq * ch.qd + dt * (f - ch.k * ch.q));
  qdd_like = (qd_next - ch.qd) / dt;
  ch.qd = qd_next;
  ch.q += dt * ch.qd;
  return qdd_like;
}

// Subtracts the normal added-mass force, now that the segment accelerations are known.
void add_normal_added_mass_force(const AnchoredChain& ch, double servo_acceleration,
                                 const Eigen::VectorXd& qdd_like, Vec2& force) {
  const Eigen::VectorXd psidd = Eigen::VectorXd::Ones(ch.n) * servo_acceleration + ch.S * qdd_like;
  for (int i = 0; i < ch.n; ++i) {
    double a_n = 0.0;
    for (int j = 0; j <= i; ++j) a_n += ch.arm(j, i) * ch.nrm[j].dot(ch.nrm[i]) * psidd(j);
    force -= ch.seg_mass * a_n * ch.nrm[i];
  }
}

}  // namespace

double anchored_mean_thrust(const FinDesign& d, double stream_speed) {
  AnchoredChain chain(d, stream_speed);
  const double period = 1.0 / d.gait.frequency_hz;
  const double dt = period / kStepsPerCycle;
  double thrust_sum = 0.0;
  const long total_steps = static_cast<long>(kCycles) * kStepsPerCycle;
  for (long step = 0; step < total_steps; ++step) {
    const ServoCommand cmd = servo_command(d.gait, step * dt);
    update_kinematics(chain, cmd);
    Vec2 total_force = assemble_forces(chain);
    const Eigen::VectorXd qdd_like = integrate_joints(chain, cmd.acceleration, dt);
    add_normal_added_mass_force(chain, cmd.acceleration, qdd_like, total_force);
    if (step >= total_steps - kStepsPerCycle) thrust_sum += total_force.x();
  }
  return thrust_sum / kStepsPerCycle;
}

AnalyticPrediction predict_anchored(const FinDesign& d) {
  AnalyticPrediction p;
  const auto drag = [&](double u) {
    return 0.5 * d.water.density_kg_m3 * d.body.surge_drag_coefficient * d.body.wetted_area_m2 * u * u;
  };
  p.thrust_at_rest_n = anchored_mean_thrust(d, 0.0);
  if (p.thrust_at_rest_n <= 0.0) return p;
  // Each thrust is a 4-cycle integration of 8 000 steps, so the root of thrust - drag is found with few:
  // Alefeld-Potra-Shi's TOMS 748 (Boost.Math) on the bracket, not 40 bisections.
  const auto excess = [&](double u) { return anchored_mean_thrust(d, u) - drag(u); };
  double lo = 0.0, hi = 0.05, f_lo = p.thrust_at_rest_n, f_hi = excess(hi);
  while (f_hi > 0 && hi < 2.0) lo = hi, f_lo = f_hi, hi *= 2.0, f_hi = excess(hi);
  if (std::isfinite(f_lo) && std::isfinite(f_hi) && f_hi <= 0) {
    std::uintmax_t iterations = 60;
    // Bracketed to 1e-12 of the speed: below every figure's printed digits.
    const auto close = [](double a, double b) { return std::abs(b - a) <= 1e-12 * std::abs(b); };
    const auto [a, b] = boost::math::tools::toms748_solve(excess, lo, hi, f_lo, f_hi, close, iterations);
    p.speed_m_s = 0.5 * (a + b);
  } else {
    // A thrust that is not a number at an end (a fin at rest in still water can give 0/0 in the tip
    // force): bisection, which needs only the sign of each midpoint, as before.
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (excess(mid) > 0 ? lo : hi) = mid;
    }
    p.speed_m_s = 0.5 * (lo + hi);
  }
  p.thrust_at_speed_n = anchored_mean_thrust(d, p.speed_m_s);
  return p;
}

}  // namespace finforge
