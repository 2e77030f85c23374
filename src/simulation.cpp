#include "simulation.h"

#include <ode/ode.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>

#include "hydrodynamics.h"

namespace finforge {
namespace {

using hydro::Vec2;
constexpr double kPi = std::numbers::pi;

// Bounds past which a run is called diverged: no robot of this class gets near them.
constexpr double kMaxBodySpeed_m_s = 5.0;
constexpr double kMaxAngularSpeed_rad_s = 2000.0;
constexpr double kMaxJointAngle_rad = 160.0 * kPi / 180.0;
// ODE's angular motor measures the parent's rotation relative to the child about its axis: the
// opposite of our joint angle (child yaw minus parent yaw).
constexpr double kOdeAngleSign = -1.0;

struct WorldDeleter {
  void operator()(dxWorld* w) const { dWorldDestroy(w); }
};
struct ThreadingDeleter {
  void operator()(dxThreadingImplementation* t) const { dThreadingFreeImplementation(t); }
};

Vec2 xy(const dReal* v) {
  return Vec2(v[0], v[1]);
}

double yaw_of(dBodyID b) {
  const dReal* r = dBodyGetRotation(b);  // row-major 3x4
  return std::atan2(r[4], r[0]);
}

double wrap_angle(double a) {
  return std::remainder(a, 2.0 * kPi);
}

// Removes the round-off that would otherwise carry the bodies out of the plane (ODE's plane-2D joint
// does not correct rotational drift): z = 0, pure yaw, in-plane velocities.
// Returns the body's yaw.
double project_to_plane(dBodyID b) {
  const dReal* p = dBodyGetPosition(b);
  const double x = p[0], y = p[1];
  dBodySetPosition(b, x, y, 0.0);
  const double yaw = yaw_of(b);
  const double half_yaw = 0.5 * yaw;
  const dQuaternion q = {std::cos(half_yaw), 0.0, 0.0, std::sin(half_yaw)};
  dBodySetQuaternion(b, q);
  const dReal* v = dBodyGetLinearVel(b);
  const double vx = v[0], vy = v[1];
  dBodySetLinearVel(b, vx, vy, 0.0);
  const double wz = dBodyGetAngularVel(b)[2];
  dBodySetAngularVel(b, 0.0, 0.0, wz);
  return yaw;
}

void set_planar_mass(dBodyID b, double mass, double yaw_inertia) {
  dMass m;
  // Roll and pitch inertias only need to be positive: the bodies never leave the plane.
  dMassSetParameters(&m, mass, 0, 0, 0, yaw_inertia, yaw_inertia, yaw_inertia, 0, 0, 0);
  dBodySetMass(b, &m);
}

std::string describe(const char* what, double value, const char* unit) {
  std::ostringstream s;
  s << what << " (" << value << " " << unit << ")";
  return s.str();
}

}  // namespace

void ensure_ode_ready_on_this_thread() {
  static std::once_flag global_init;
  std::call_once(global_init, [] { dInitODE2(0); });
  // Released when the thread ends, so that short-lived threads do not leak ODE's per-thread data.
  struct ThreadData {
    ThreadData() { dAllocateODEDataForThread(dAllocateMaskAll); }
    ~ThreadData() { dCleanupODEAllDataForThread(); }
  };
  thread_local ThreadData thread_data;
  (void)thread_data;
}

FishModel make_model(const FinDesign& design) {
  validate(design);
  FishModel m;
  m.design = design;
  const FinDef& fin = design.fin;
  const int n = fin.segments;
  m.segment_length_m = fin.length_m / n;
  m.segment_plate_mass_kg = fin_mass(fin) / n;
  m.added_mass_per_length = added_mass_per_length(fin, design.water);
  m.segment_added_mass_kg = m.added_mass_per_length * m.segment_length_m;
  const double ls = m.segment_length_m;
  m.segment_yaw_inertia_kg_m2 =
      m.segment_plate_mass_kg * (ls * ls + fin.thickness_m * fin.thickness_m) / 12.0;
  if (design.simulation.hydro_distribution == HydroDistribution::kDistributed) {
    // integral of m s^2 ds over the segment: the rotational added inertia that lumping leaves out
    m.segment_yaw_inertia_kg_m2 += m.segment_added_mass_kg * ls * ls / 12.0;
  }
  m.fin_stiffness_n_m = fin_stiffness(fin);
  m.joint_stiffness_n_m = joint_stiffness(fin);
  m.joint_damping_n_m_s = fin.damping_time_s * m.joint_stiffness_n_m;
  const BodyDef& body = design.body;
  const double displaced_mass = body.mass_kg;  // neutrally buoyant
  m.body_ode_mass_kg = body.mass_kg + body.surge_added_mass_coefficient * displaced_mass;
  m.body_sway_extra_added_mass_kg =
      (body.sway_added_mass_coefficient - body.surge_added_mass_coefficient) * displaced_mass;
  m.body_ode_yaw_inertia_kg_m2 = body.yaw_inertia_kg_m2 * (1.0 + body.yaw_added_inertia_coefficient);
  return m;
}

SimulationResult simulate(const FishModel& model, const SimulationOptions& options) {
  ensure_ode_ready_on_this_thread();
  const FinDesign& d = model.design;
  const int n_seg = d.fin.segments;
  const double dt = d.simulation.time_step_s;
  const long n_steps = std::max(1L, std::lround(d.simulation.duration_s / dt));
  const double duration = n_steps * dt;
  const double ls = model.segment_length_m;
  const double omega_drive = 2.0 * kPi * d.gait.frequency_hz;

  SimulationResult result;
  result.fin_stiffness_n_m = model.fin_stiffness_n_m;

  // ODE's default stepping "threading" object is one global shared by every world: racing on it from
  // several threads aborts. Each world gets its own single-threaded one (destroyed after the world).
  const std::unique_ptr<dxThreadingImplementation, ThreadingDeleter> threading(
      dThreadingAllocateSelfThreadedImplementation());
  const std::unique_ptr<dxWorld, WorldDeleter> world_owner(dWorldCreate());
  const dWorldID world = world_owner.get();
  dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading.get()),
                                       threading.get());
  dWorldSetGravity(world, 0, 0, 0);  // horizontal plane, neutral buoyancy

  // The fish faces +x with its centre at the origin; the fin extends from its tail towards -x.
  const double tail_x = -0.5 * d.body.length_m;
  const dBodyID body = dBodyCreate(world);
  set_planar_mass(body, model.body_ode_mass_kg, model.body_ode_yaw_inertia_kg_m2);
  dBodySetPosition(body, 0, 0, 0);

  // Each joint is a ball joint (3 rows) plus a one-axis angular motor about z (1 row) whose angle we
  // supply: with the bodies held in the plane this is a hinge, at 4 constraint rows instead of 6.
  std::vector<dBodyID> segments(n_seg);
  std::vector<dJointID> motors(n_seg);  // motors[0]: servo; motors[i]: spring between segments i-1 and i
  for (int i = 0; i < n_seg; ++i) {
    segments[i] = dBodyCreate(world);
    set_planar_mass(segments[i], model.segment_plate_mass_kg + model.segment_added_mass_kg,
                    model.segment_yaw_inertia_kg_m2);
    dBodySetPosition(segments[i], tail_x - (i + 0.5) * ls, 0, 0);
    const dBodyID parent = i == 0 ? body : segments[i - 1];
    const dJointID ball = dJointCreateBall(world, nullptr);
    dJointAttach(ball, parent, segments[i]);
    dJointSetBallAnchor(ball, tail_x - i * ls, 0, 0);
    motors[i] = dJointCreateAMotor(world, nullptr);
    dJointAttach(motors[i], parent, segments[i]);
    dJointSetAMotorMode(motors[i], dAMotorUser);
    dJointSetAMotorNumAxes(motors[i], 1);
    dJointSetAMotorAxis(motors[i], 0, 1, 0, 0, 1);
    dJointSetAMotorAngle(motors[i], 0, 0.0);
  }
  dJointSetAMotorParam(motors[0], dParamFMax, d.gait.servo_torque_limit_n_m);
  dJointFeedback servo_feedback{};
  dJointSetFeedback(motors[0], &servo_feedback);
  // Implicit spring-damper through a zero-width joint stop: ERP = h k / (h k + c), CFM = 1 / (h k + c).
  const double hk_plus_c = dt * model.joint_stiffness_n_m + model.joint_damping_n_m_s;
  for (int i = 1; i < n_seg; ++i) {
    dJointSetAMotorParam(motors[i], dParamLoStop, 0.0);
    dJointSetAMotorParam(motors[i], dParamHiStop, 0.0);
    dJointSetAMotorParam(motors[i], dParamStopERP, dt * model.joint_stiffness_n_m / hk_plus_c);
    dJointSetAMotorParam(motors[i], dParamStopCFM, 1.0 / hk_plus_c);
  }
  std::vector<double> yaws(n_seg + 1, 0.0);  // body, then segments: kept current after every step
  std::vector<double> joint_angle(n_seg, 0.0);

  // Per-rollout buffers, sized once: the loop below allocates nothing.
  std::vector<Vec2> previous_velocity(n_seg, Vec2::Zero());
  Vec2 previous_body_velocity = Vec2::Zero();
  std::vector<Pose2> segment_poses(n_seg);

  const double ramp_time = d.gait.start_ramp_cycles / d.gait.frequency_hz;
  const double servo_gain = std::min(d.gait.servo_gain_1_s, 1.0 / dt);
  const double tip_offset = 0.5 * ls;
  const long sample_every = std::max(1L, std::lround(options.sample_interval_s / dt));

  // Steady window: the last whole cycles that fit in the run.
  const long whole_cycles = static_cast<long>(std::floor(duration * d.gait.frequency_hz + 1e-9));
  const long window_cycles = std::min<long>(d.simulation.steady_cycles, whole_cycles);
  long window_start_step = 0, window_end_step = n_steps;
  if (window_cycles >= 1) {
    window_end_step = std::lround(whole_cycles / d.gait.frequency_hz / dt);
    window_start_step = std::lround((whole_cycles - window_cycles) / d.gait.frequency_hz / dt);
  }
  Pose2 window_start{}, window_end{};

  double unwrapped_yaw = 0.0, last_yaw = 0.0;
  double work_j = 0.0, servo_torque = 0.0;

  const auto emit_frame = [&](long step) {
    if (options.observer == nullptr) return;
    FrameView frame;
    frame.time_s = step * dt;
    const dReal* bp = dBodyGetPosition(body);
    frame.body = {bp[0], bp[1], unwrapped_yaw};
    for (int i = 0; i < n_seg; ++i) {
      const dReal* p = dBodyGetPosition(segments[i]);
      segment_poses[i] = {p[0], p[1], yaws[i + 1]};
    }
    frame.segments = segment_poses;
    frame.joint_angles = joint_angle;
    frame.servo_torque_n_m = servo_torque;
    options.observer->on_frame(frame);
  };
  const auto fail = [&](std::string why, long step) {
    result.valid = false;
    std::ostringstream s;
    s << why << " at t = " << step * dt << " s";
    result.error = s.str();
    result.steps = step;
    return result;
  };

  emit_frame(0);
  for (long step = 0; step < n_steps; ++step) {
    const double t_next = (step + 1) * dt;

    // Servo: track the sinusoid's position and velocity at the end of the step.
    const double phase = omega_drive * t_next;
    // Soft start: the command's envelope rises as (1 - cos) over the ramp, so the servo never jumps in
    // speed (no real servo can) and the start does not depend on the step.
    double env = 1.0, env_rate = 0.0;
    if (t_next < ramp_time) {
      env = 0.5 * (1.0 - std::cos(kPi * t_next / ramp_time));
      env_rate = 0.5 * kPi / ramp_time * std::sin(kPi * t_next / ramp_time);
    }
    const double theta_target = env * (d.gait.bias_rad + d.gait.amplitude_rad * std::sin(phase));
    const double theta_rate_target = env * d.gait.amplitude_rad * omega_drive * std::cos(phase) +
                                     env_rate * (d.gait.bias_rad + d.gait.amplitude_rad * std::sin(phase));
    dJointSetAMotorParam(motors[0], dParamVel,
                         kOdeAngleSign * (theta_rate_target + servo_gain * (theta_target - joint_angle[0])));
    for (int i = 0; i < n_seg; ++i) dJointSetAMotorAngle(motors[i], 0, kOdeAngleSign * joint_angle[i]);

    // Fin: reactive force on every segment, explicit remainder only; the tip force on the last one.
    for (int i = 0; i < n_seg; ++i) {
      const dBodyID s = segments[i];
      const dReal* r = dBodyGetRotation(s);
      const Vec2 tangent(-r[0], -r[4]);  // the segment's -x axis points from base to tip
      const Vec2 v = xy(dBodyGetLinearVel(s));
      const double w = dBodyGetAngularVel(s)[2];
      const Vec2 a_prev = step == 0 ? Vec2::Zero() : Vec2((v - previous_velocity[i]) / dt);
      previous_velocity[i] = v;
      const Vec2 f = hydro::reactive_force_explicit_part(model.segment_added_mass_kg, v, a_prev, tangent, w);
      dBodyAddForce(s, f.x(), f.y(), 0);
      if (i == n_seg - 1) {
        const Vec2 tip_v = v + w * tip_offset * hydro::normal_of(tangent);
        const Vec2 ft = hydro::tip_force(model.added_mass_per_length, tip_v, tangent);
        const dReal* p = dBodyGetPosition(s);
        dBodyAddForceAtPos(s, ft.x(), ft.y(), 0, p[0] + tip_offset * tangent.x(),
                           p[1] + tip_offset * tangent.y(), 0);
      }
    }

    // Body: drag in its own frame, the lagged sway added mass beyond the implicit surge share, yaw drag.
    {
      const double yaw = yaw_of(body);
      const Vec2 ex(std::cos(yaw), std::sin(yaw));
      const Vec2 ey(-ex.y(), ex.x());
      const Vec2 v = xy(dBodyGetLinearVel(body));
      const Vec2 local_v(v.dot(ex), v.dot(ey));
      const Vec2 drag_local =
          hydro::body_drag_force(local_v, d.water.density_kg_m3, d.body.surge_drag_coefficient,
                                 d.body.wetted_area_m2, d.body.sway_drag_coefficient, d.body.lateral_area_m2);
      const Vec2 a_prev = step == 0 ? Vec2::Zero() : Vec2((v - previous_body_velocity) / dt);
      previous_body_velocity = v;
      const Vec2 f = drag_local.x() * ex + drag_local.y() * ey -
                     model.body_sway_extra_added_mass_kg * a_prev.dot(ey) * ey;
      dBodyAddForce(body, f.x(), f.y(), 0);
      const double w = dBodyGetAngularVel(body)[2];
      dBodyAddTorque(body, 0, 0, hydro::yaw_drag_moment(w, d.body.yaw_drag_coefficient_n_m_s2));
    }

    dWorldStep(world, dt);

    yaws[0] = project_to_plane(body);
    for (int i = 0; i < n_seg; ++i) {
      yaws[i + 1] = project_to_plane(segments[i]);
      joint_angle[i] = wrap_angle(yaws[i + 1] - yaws[i]);
    }

    servo_torque = servo_feedback.t2[2];  // the angular motor applies a pure torque
    const double relative_rate = dBodyGetAngularVel(segments[0])[2] - dBodyGetAngularVel(body)[2];
    work_j += servo_torque * relative_rate * dt;
    result.peak_servo_torque_n_m = std::max(result.peak_servo_torque_n_m, std::abs(servo_torque));

    const Vec2 body_v = xy(dBodyGetLinearVel(body));
    if (!std::isfinite(body_v.squaredNorm()) || body_v.norm() > kMaxBodySpeed_m_s)
      return fail(describe("diverged: body speed out of bounds", body_v.norm(), "m/s"), step + 1);
    for (int i = 0; i < n_seg; ++i) {
      const double w = dBodyGetAngularVel(segments[i])[2];
      if (!std::isfinite(w) || std::abs(w) > kMaxAngularSpeed_rad_s)
        return fail(describe("diverged: fin segment spinning", w, "rad/s"), step + 1);
    }
    for (int i = 1; i < n_seg; ++i) {
      if (std::abs(joint_angle[i]) > kMaxJointAngle_rad)
        return fail(
            describe("fin folded back on itself: passive joint angle", joint_angle[i] * 180.0 / kPi, "deg"),
            step + 1);
    }

    const double yaw = yaws[0];
    unwrapped_yaw += wrap_angle(yaw - last_yaw);
    last_yaw = yaw;
    const dReal* bp = dBodyGetPosition(body);
    if (step + 1 == window_start_step) window_start = {bp[0], bp[1], unwrapped_yaw};
    if (step + 1 == window_end_step) window_end = {bp[0], bp[1], unwrapped_yaw};
    if ((step + 1) % sample_every == 0) emit_frame(step + 1);
  }

  const dReal* bp = dBodyGetPosition(body);
  result.valid = true;
  result.steps = n_steps;
  result.mean_speed_m_s = bp[0] / duration;
  result.lateral_drift_m = bp[1];
  result.heading_change_rad = unwrapped_yaw;
  result.mean_servo_power_w = work_j / duration;
  const double window_time = (window_end_step - window_start_step) * dt;
  const double mean_heading = 0.5 * (window_start.yaw + window_end.yaw);
  result.steady_speed_m_s = ((window_end.x - window_start.x) * std::cos(mean_heading) +
                             (window_end.y - window_start.y) * std::sin(mean_heading)) /
                            window_time;
  return result;
}

}  // namespace finforge
