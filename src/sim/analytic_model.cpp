#include "sim/analytic_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "sim/hydrodynamics.h"

namespace finforge {
namespace {

using hydro::Vec2;
constexpr double kPi = std::numbers::pi;
// The step below is first order in dt (springs implicit, the water's forces from the step's start), so
// the mean thrust is extrapolated from two steps, 2 T(dt) - T(2 dt) (Richardson): second order. At 400
// steps a cycle the paper fin's speeds are within 6e-4 of the dt -> 0 limit; one step of 2 000 a cycle
// was within 2e-3, at 3.3 times the steps.
// The mean is that of a periodic state. A soft fin's start-up decays slowly: after a fixed 4 cycles
// from rest a 0.1 GPa paper fin was still 3 % off.
constexpr double kCycleTolerance = 1e-8;
constexpr int kMaxCycles = 400;

struct ServoCommand {
  double angle, rate, acceleration;
};

ServoCommand servo_command(const GaitDef& g, double t) {
  const double w = 2 * kPi * g.frequency_hz;
  return {g.bias_rad + g.amplitude_rad * std::sin(w * t), g.amplitude_rad * w * std::cos(w * t),
          -g.amplitude_rad * w * w * std::sin(w * t)};
}

// The anchored chain: constants from the design, the joint state (kept between stream speeds: a root
// search starts each speed from the last one's periodic state) and the per-step work arrays, sized
// once. S, the map psi_j = theta0 + sum_{k < j} q_k, is applied as prefix and suffix sums.
struct AnchoredChain {
  explicit AnchoredChain(const FinDesign& d)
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
        thrust_scale(m * std::pow(d.fin.length_m * d.gait.amplitude_rad * 2 * kPi * d.gait.frequency_hz, 2)),
        q(Eigen::VectorXd::Zero(nq)),
        qd(Eigen::VectorXd::Zero(nq)),
        t(n),
        nrm(n),
        A(n, n),
        B(n),
        psi(n),
        psid(n),
        psidd(n),
        u(n),
        suffix(n, nq),
        Mq(nq, nq),
        lhs(nq, nq),
        f(nq),
        rhs(nq),
        qd_next(nq),
        qdd_like(nq),
        ldlt(nq) {}
  const int n, nq;
  const double l, m, seg_mass, rot_inertia, k, c;
  const double thrust_scale;   // N: the tip's thrust scale, the floor of the cycles' tolerance
  Vec2 stream = Vec2::Zero();  // the water moves past the fish at -U: the fin moves at +U
  Eigen::VectorXd q, qd;
  std::vector<Vec2> t, nrm;
  Eigen::MatrixXd A;
  Eigen::VectorXd B, psi, psid, psidd, u;
  Eigen::MatrixXd suffix, Mq, lhs;
  Eigen::VectorXd f, rhs, qd_next, qdd_like;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  // Lever arm of segment j's rotation at segment i's centre: whole segments before it, half its own.
  double arm(int j, int i) const { return j < i ? l : 0.5 * l; }
};

void update_kinematics(AnchoredChain& ch, const ServoCommand& cmd) {
  double angle = cmd.angle, rate = cmd.rate;
  for (int j = 0; j < ch.n; ++j) {
    if (j > 0) angle += ch.q(j - 1), rate += ch.qd(j - 1);
    ch.psi(j) = angle;
    ch.psid(j) = rate;
    ch.t[j] = Vec2(-std::cos(angle), -std::sin(angle));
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
      ch.u(j) = wj * ch.nrm[j].dot(ch.nrm[i]);  // n_i . dc_i/dpsi_j
      ch.B(j) += known_force.dot(wj * ch.nrm[j]);
    }
    ch.A.topLeftCorner(i + 1, i + 1).noalias() +=
        ch.seg_mass * ch.u.head(i + 1) * ch.u.head(i + 1).transpose();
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

// Mq = S^T A S and f = S^T (B - A 1 theta0''): (S^T x)_k sums x over the segments after joint k.
void joint_space(AnchoredChain& ch, double servo_acceleration) {
  for (int j = 0; j < ch.n; ++j) {
    double sum = 0.0;
    for (int kk = ch.nq - 1; kk >= 0; --kk) ch.suffix(j, kk) = (sum += ch.A(j, kk + 1));
  }
  for (int kk = 0; kk < ch.nq; ++kk) {
    double sum = 0.0;
    for (int kq = ch.nq - 1; kq >= 0; --kq) ch.Mq(kq, kk) = (sum += ch.suffix(kq + 1, kk));
  }
  double sum = 0.0;
  for (int kq = ch.nq - 1; kq >= 0; --kq)
    ch.f(kq) = (sum += ch.B(kq + 1) - ch.A.row(kq + 1).sum() * servo_acceleration);
}

// Springs and dampers implicit: (Mq + dt C + dt^2 K) qd' = Mq qd + dt (f - K q). Leaves the joints'
// accelerations over the step in qdd_like.
void integrate_joints(AnchoredChain& ch, double servo_acceleration, double dt) {
  if (ch.nq == 0) return;
  joint_space(ch, servo_acceleration);
  ch.lhs = ch.Mq;
  ch.lhs.diagonal().array() += dt * ch.c + dt * dt * ch.k;
  ch.rhs.noalias() = ch.Mq * ch.qd;
  ch.rhs += dt * (ch.f - ch.k * ch.q);
  ch.ldlt.compute(ch.lhs);
  ch.qd_next = ch.ldlt.solve(ch.rhs);
  ch.qdd_like = (ch.qd_next - ch.qd) / dt;
  ch.qd = ch.qd_next;
  ch.q += dt * ch.qd;
}

// Subtracts the normal added-mass force, now that the segment accelerations are known.
void add_normal_added_mass_force(AnchoredChain& ch, double servo_acceleration, Vec2& force) {
  double psidd = servo_acceleration;  // psi_j'' = theta0'' + sum_{k < j} q_k''
  for (int j = 0; j < ch.n; ++j) {
    if (j > 0) psidd += ch.qdd_like(j - 1);
    ch.psidd(j) = psidd;
  }
  for (int i = 0; i < ch.n; ++i) {
    double a_n = 0.0;
    for (int j = 0; j <= i; ++j) a_n += ch.arm(j, i) * ch.nrm[j].dot(ch.nrm[i]) * ch.psidd(j);
    force -= ch.seg_mass * a_n * ch.nrm[i];
  }
}

// One servo cycle from the chain's present state, at steps_per_cycle steps: its mean thrust (N).
double cycle_mean_thrust(AnchoredChain& ch, const GaitDef& gait, int steps_per_cycle) {
  const double dt = 1.0 / (gait.frequency_hz * steps_per_cycle);
  double thrust_sum = 0.0;
  for (int step = 0; step < steps_per_cycle; ++step) {
    const ServoCommand cmd = servo_command(gait, step * dt);
    update_kinematics(ch, cmd);
    Vec2 total_force = assemble_forces(ch);
    integrate_joints(ch, cmd.acceleration, dt);
    add_normal_added_mass_force(ch, cmd.acceleration, total_force);
    thrust_sum += total_force.x();
  }
  return thrust_sum / steps_per_cycle;
}

// The mean thrust of the chain's periodic state at its present stream speed.
double periodic_mean_thrust(AnchoredChain& ch, const GaitDef& gait, int steps_per_cycle) {
  double last = cycle_mean_thrust(ch, gait, steps_per_cycle);
  for (int cycle = 2; cycle <= kMaxCycles && std::isfinite(last); ++cycle) {
    const double mean = cycle_mean_thrust(ch, gait, steps_per_cycle);
    const double scale = std::max({std::abs(mean), std::abs(last), ch.thrust_scale});
    if (std::abs(mean - last) <= kCycleTolerance * scale) return mean;
    last = mean;
  }
  return last;
}

// The anchored fin's mean thrust against the stream speed, extrapolated to dt -> 0 from a fine and a
// coarse chain, each kept between calls.
class AnchoredThrust {
 public:
  AnchoredThrust(const FinDesign& d, int steps_per_cycle)
      : gait_(d.gait), steps_(steps_per_cycle), fine_(d), coarse_(d) {}
  double operator()(double stream_speed) {
    fine_.stream = coarse_.stream = Vec2(stream_speed, 0.0);
    const double fine = periodic_mean_thrust(fine_, gait_, steps_);
    const double thrust = 2.0 * fine - periodic_mean_thrust(coarse_, gait_, steps_ / 2);
    if (!std::isfinite(thrust)) rest();  // a chain that diverged (a soft fin in still water) starts again
    return thrust;
  }

 private:
  void rest() {
    for (AnchoredChain* ch : {&fine_, &coarse_}) ch->q.setZero(), ch->qd.setZero();
  }
  GaitDef gait_;
  int steps_;
  AnchoredChain fine_, coarse_;
};

}  // namespace

double anchored_mean_thrust(const FinDesign& d, double stream_speed, int steps_per_cycle) {
  if (steps_per_cycle < 2 || steps_per_cycle % 2 != 0)
    throw std::invalid_argument("anchored_mean_thrust: steps_per_cycle must be even and at least 2");
  AnchoredThrust thrust(d, steps_per_cycle);
  return thrust(stream_speed);
}

namespace {

// Thrown where the chain ran away: no balance can be read there.
struct RunawayChain {};

}  // namespace

AnalyticPrediction predict_anchored(const FinDesign& d) {
  AnalyticPrediction p;
  const auto drag = [&](double u) {
    return 0.5 * d.water.density_kg_m3 * d.body.surge_drag_coefficient * d.body.wetted_area_m2 * u * u;
  };
  // One thrust for every speed the search asks: each starts from the last one's periodic state.
  AnchoredThrust thrust(d, kAnchoredStepsPerCycle);
  p.thrust_at_rest_n = thrust(0.0);
  if (p.thrust_at_rest_n <= 0.0) return p;
  const auto excess = [&](double u) {
    const double e = thrust(u) - drag(u);
    if (!std::isfinite(e)) throw RunawayChain{};
    return e;
  };
  try {
    // A soft fin in still water can fold past a right angle at its joints and run away (the massless
    // chain has no limit there): the bracket then starts at the slowest stream that steadies it.
    double lo = 0.0, f_lo = p.thrust_at_rest_n;
    for (double u = 0.001; !std::isfinite(f_lo); u *= 2.0) {
      if (u > 0.05) throw RunawayChain{};
      lo = u, f_lo = thrust(u) - drag(u);
    }
    if (f_lo <= 0.0) throw RunawayChain{};  // the balance lies where the chain runs away
    double hi = std::max(0.05, 2.0 * lo), f_hi = excess(hi);
    while (f_hi > 0 && hi < 2.0) lo = hi, f_lo = f_hi, hi *= 2.0, f_hi = excess(hi);
    if (f_hi > 0) throw RunawayChain{};  // still thrust to spare at 2 m/s: outside the model's range
    // Each thrust integrates cycles to a periodic state, so the root of thrust - drag is found with few:
    // Alefeld-Potra-Shi's TOMS 748 (Boost.Math) on the bracket, not 40 bisections. Bracketed to 1e-9 of
    // the speed: below every figure's printed digits, above the thrusts' own 1e-8 periodic-state
    // tolerance that a tighter bracket would chase.
    std::uintmax_t iterations = 60;
    const auto close = [](double a, double b) { return std::abs(b - a) <= 1e-9 * std::abs(b); };
    const auto [a, b] = boost::math::tools::toms748_solve(excess, lo, hi, f_lo, f_hi, close, iterations);
    p.speed_m_s = 0.5 * (a + b);
    p.thrust_at_speed_n = thrust(p.speed_m_s);
  } catch (const RunawayChain&) {
    p.speed_m_s = 0.0;
    p.valid = false;
  }
  return p;
}

}  // namespace finforge
