#include "analytic_model.h"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <vector>

#include "hydrodynamics.h"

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

double anchored_mean_thrust(const FinDesign& d, double stream_speed) {
  const int n = d.fin.segments;
  const int nq = n - 1;
  const double l = d.fin.length_m / n;
  const double m = added_mass_per_length(d.fin, d.water);
  const double seg_mass = m * l;
  const double rot_inertia =
      d.simulation.hydro_distribution == HydroDistribution::kDistributed ? seg_mass * l * l / 12.0 : 0.0;
  const double k = joint_stiffness(d.fin), c = d.fin.damping_time_s * k;
  const double period = 1.0 / d.gait.frequency_hz;
  const double dt = period / kStepsPerCycle;
  const Vec2 stream(stream_speed, 0.0);  // the water moves past the fish at -U: the fin moves at +U

  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq), qd = Eigen::VectorXd::Zero(nq);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, nq);  // psi_j = theta0 + sum_{k <= j} q_k
  for (int j = 0; j < n; ++j)
    for (int kq = 0; kq < nq; ++kq) S(j, kq) = (j >= kq + 1) ? 1.0 : 0.0;
  std::vector<Vec2> t(n), nrm(n);
  Eigen::MatrixXd A(n, n);
  Eigen::VectorXd B(n), psi(n), psid(n);
  double thrust_sum = 0.0;
  const long total_steps = static_cast<long>(kCycles) * kStepsPerCycle;
  for (long step = 0; step < total_steps; ++step) {
    const double time = step * dt;
    const ServoCommand cmd = servo_command(d.gait, time);
    for (int j = 0; j < n; ++j) {
      psi(j) = cmd.angle + (j > 0 ? q.head(j).sum() : 0.0);
      psid(j) = cmd.rate + (j > 0 ? qd.head(j).sum() : 0.0);
      t[j] = Vec2(-std::cos(psi(j)), -std::sin(psi(j)));
      nrm[j] = hydro::normal_of(t[j]);
    }
    A.setZero();
    B.setZero();
    Vec2 total_force = Vec2::Zero();
    for (int i = 0; i < n; ++i) {
      // Centre velocity and the velocity-product part of its acceleration.
      Vec2 v = stream, a_known = Vec2::Zero();
      for (int j = 0; j <= i; ++j) {
        const double w = j < i ? l : 0.5 * l;
        v += w * psid(j) * nrm[j];
        a_known -= w * psid(j) * psid(j) * t[j];
      }
      const double v_par = v.dot(t[i]), v_perp = v.dot(nrm[i]);
      // f = -M (a.n) n + M w (v_par n + v_perp t); a = sum_j dc/dpsi_j psi_j'' + a_known.
      const Vec2 known_force =
          -seg_mass * a_known.dot(nrm[i]) * nrm[i] + seg_mass * psid(i) * (v_par * nrm[i] + v_perp * t[i]);
      for (int j = 0; j <= i; ++j) {
        const double wj = j < i ? l : 0.5 * l;
        const double nj = wj * nrm[j].dot(nrm[i]);  // n_i . dc_i/dpsi_j
        B(j) += known_force.dot(wj * nrm[j]);
        for (int jj = 0; jj <= i; ++jj) {
          const double wjj = jj < i ? l : 0.5 * l;
          A(j, jj) += seg_mass * nj * (wjj * nrm[jj].dot(nrm[i]));
        }
      }
      A(i, i) += rot_inertia;
      total_force += known_force;  // the acceleration part is added below, once psi'' is known
    }
    // Trailing-edge force at the tip of the last segment.
    Vec2 tip_v = stream;
    for (int j = 0; j < n; ++j) tip_v += l * psid(j) * nrm[j];
    const Vec2 tip = hydro::tip_force(m, tip_v, t[n - 1]);
    for (int j = 0; j < n; ++j) B(j) += tip.dot(l * nrm[j]);
    total_force += tip;

    Eigen::VectorXd qdd_like = Eigen::VectorXd::Zero(nq);
    if (nq > 0) {
      const Eigen::MatrixXd Mq = S.transpose() * A * S;
      const Eigen::VectorXd f = S.transpose() * (B - A * Eigen::VectorXd::Ones(n) * cmd.acceleration);
      // Springs and dampers implicit: (Mq + dt C + dt^2 K) qd' = Mq qd + dt (f - K q).
      const Eigen::MatrixXd lhs = Mq + (dt * c + dt * dt * k) * Eigen::MatrixXd::Identity(nq, nq);
      const Eigen::VectorXd qd_next = lhs.ldlt().solve(Mq * qd + dt * (f - k * q));
      qdd_like = (qd_next - qd) / dt;
      qd = qd_next;
      q += dt * qd;
    }
    // The normal added-mass force, now that the segment accelerations are known.
    const Eigen::VectorXd psidd = Eigen::VectorXd::Ones(n) * cmd.acceleration + S * qdd_like;
    for (int i = 0; i < n; ++i) {
      double a_n = 0.0;
      for (int j = 0; j <= i; ++j) a_n += (j < i ? l : 0.5 * l) * nrm[j].dot(nrm[i]) * psidd(j);
      total_force -= seg_mass * a_n * nrm[i];
    }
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
  double lo = 0.0, hi = 0.05;
  while (anchored_mean_thrust(d, hi) > drag(hi) && hi < 2.0) hi *= 2.0;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (anchored_mean_thrust(d, mid) > drag(mid) ? lo : hi) = mid;
  }
  p.speed_m_s = 0.5 * (lo + hi);
  p.thrust_at_speed_n = anchored_mean_thrust(d, p.speed_m_s);
  return p;
}

}  // namespace finforge
