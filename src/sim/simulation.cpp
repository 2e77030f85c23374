#include "sim/simulation.h"

#include <ode/ode.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>
#include <tuple>

#include "sim/hydrodynamics.h"
#include "sim/ode_chain_step.h"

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
double project_body_to_plane(dBodyID b) {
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

// ---- one rollout: the ODE objects, the changing state, and the phases of a step ----

// The ODE objects of one rollout, built once from the model and owned here. Not movable: ODE keeps the
// servo feedback's address.
struct OdeWorld {
  explicit OdeWorld(const FishModel& model);
  void make_ode_joints(const FishModel& model, double tail_x);
  void make_chain_joints(const FishModel& model, double tail_x);
  OdeWorld(const OdeWorld&) = delete;
  OdeWorld& operator=(const OdeWorld&) = delete;

  // ODE's default stepping "threading" object is one global shared by every world: racing on it from
  // several threads aborts. Each world gets its own single-threaded one (destroyed after the world).
  std::unique_ptr<dxThreadingImplementation, ThreadingDeleter> threading;
  std::unique_ptr<dxWorld, WorldDeleter> world;
  dBodyID body = nullptr;
  std::vector<dBodyID> segments;  // base to tip
  std::vector<dJointID> motors;   // motors[0]: servo; motors[i]: spring between segments i-1 and i
  dJointFeedback servo_feedback{};
  std::unique_ptr<OdeChainStep> chain;  // the chain step's joints, instead of ODE's (then no motors)
};

// What changes during a rollout (MuJoCo's mjData), sized once: the step allocates nothing.
struct RolloutState {
  explicit RolloutState(int segments)
      : yaws(segments + 1, 0.0),
        joint_angle(segments, 0.0),
        previous_velocity(segments, Vec2::Zero()),
        ode_angles(segments, 0.0),
        segment_poses(segments) {}
  std::vector<double> yaws;         // body, then segments: kept current after every step
  std::vector<double> joint_angle;  // servo angle, then each passive joint (rad)
  std::vector<Vec2> previous_velocity;
  Vec2 previous_body_velocity = Vec2::Zero();
  std::vector<double> ode_angles;    // joint_angle as ODE's angular motors take it
  double servo_rate = 0.0;           // the servo row's velocity target, ODE's sign (rad/s)
  double chain_servo_torque = 0.0;   // the chain step's servo torque on the first segment, N m
  std::vector<Pose2> segment_poses;  // observer frames only
  double unwrapped_yaw = 0.0, last_yaw = 0.0;
  double work_j = 0.0, servo_torque = 0.0, peak_servo_torque = 0.0;
  Pose2 window_start{}, window_end{};
};

// Per-rollout constants derived from the model and the step.
struct StepConstants {
  double dt, omega_drive, ramp_time, servo_gain, tip_offset;
};

OdeWorld::OdeWorld(const FishModel& model)
    : threading(dThreadingAllocateSelfThreadedImplementation()), world(dWorldCreate()) {
  const FinDesign& d = model.design;
  const int n_seg = d.fin.segments;
  const double ls = model.segment_length_m;
  const dWorldID w = world.get();
  dWorldSetStepThreadingImplementation(w, dThreadingImplementationGetFunctions(threading.get()),
                                       threading.get());
  dWorldSetGravity(w, 0, 0, 0);  // horizontal plane, neutral buoyancy
  if (d.simulation.solver_iterations > 0) dWorldSetQuickStepNumIterations(w, d.simulation.solver_iterations);

  // The fish faces +x with its centre at the origin; the fin extends from its tail towards -x.
  const double tail_x = -0.5 * d.body.length_m;
  body = dBodyCreate(w);
  set_planar_mass(body, model.body_ode_mass_kg, model.body_ode_yaw_inertia_kg_m2);
  dBodySetPosition(body, 0, 0, 0);

  segments.resize(n_seg);
  for (int i = 0; i < n_seg; ++i) {
    segments[i] = dBodyCreate(w);
    set_planar_mass(segments[i], model.chain.plate_mass_kg[i] + model.chain.added_mass_kg[i],
                    model.segment_ode_yaw_inertia_kg_m2[i]);
    dBodySetPosition(segments[i], tail_x - (i + 0.5) * ls, 0, 0);
  }
  if (uses_chain_step(d))
    make_chain_joints(model, tail_x);
  else
    make_ode_joints(model, tail_x);
}

// Implicit spring-damper through a zero-width joint stop: ERP = h k / (h k + c), CFM = 1 / (h k + c).
std::pair<double, double> spring_stop_erp_cfm(const FishModel& model, int joint) {
  const double dt = model.design.simulation.time_step_s;
  const double k = model.chain.joint_stiffness_n_m[joint - 1];
  const double hk_plus_c = dt * k + model.chain.joint_damping_n_m_s[joint - 1];
  return {dt * k / hk_plus_c, 1.0 / hk_plus_c};
}

void OdeWorld::make_ode_joints(const FishModel& model, double tail_x) {
  const dWorldID w = world.get();
  const int n_seg = static_cast<int>(segments.size());
  const double ls = model.segment_length_m;
  // Each joint is a ball joint (3 rows) plus a one-axis angular motor about z (1 row) whose angle we
  // supply: with the bodies held in the plane this is a hinge, at 4 constraint rows instead of 6.
  motors.resize(n_seg);
  for (int i = 0; i < n_seg; ++i) {
    const dBodyID parent = i == 0 ? body : segments[i - 1];
    const dJointID ball = dJointCreateBall(w, nullptr);
    dJointAttach(ball, parent, segments[i]);
    dJointSetBallAnchor(ball, tail_x - i * ls, 0, 0);
    motors[i] = dJointCreateAMotor(w, nullptr);
    dJointAttach(motors[i], parent, segments[i]);
    dJointSetAMotorMode(motors[i], dAMotorUser);
    dJointSetAMotorNumAxes(motors[i], 1);
    dJointSetAMotorAxis(motors[i], 0, 1, 0, 0, 1);
    dJointSetAMotorAngle(motors[i], 0, 0.0);
  }
  dJointSetAMotorParam(motors[0], dParamFMax, model.design.gait.servo_torque_limit_n_m);
  dJointSetFeedback(motors[0], &servo_feedback);
  for (int i = 1; i < n_seg; ++i) {
    const auto [erp, cfm] = spring_stop_erp_cfm(model, i);
    dJointSetAMotorParam(motors[i], dParamLoStop, 0.0);
    dJointSetAMotorParam(motors[i], dParamHiStop, 0.0);
    dJointSetAMotorParam(motors[i], dParamStopERP, erp);
    dJointSetAMotorParam(motors[i], dParamStopCFM, cfm);
  }
}

// The same joints for the chain step: anchors in each body's frame, as ODE's ball keeps them (the bodies
// start unrotated), and the world's ERP and CFM, as ODE's joints take them at creation.
void OdeWorld::make_chain_joints(const FishModel& model, double tail_x) {
  const int n_seg = static_cast<int>(segments.size());
  const double ls = model.segment_length_m;
  std::vector<dBodyID> bodies{body};
  std::vector<OdeChainJoint> joints(n_seg);
  for (int i = 0; i < n_seg; ++i) {
    const dBodyID parent = i == 0 ? body : segments[i - 1];
    const double anchor_x = tail_x - i * ls;
    joints[i].parent_anchor_local = Vec2(anchor_x - dBodyGetPosition(parent)[0], 0.0);
    joints[i].child_anchor_local = Vec2(anchor_x - dBodyGetPosition(segments[i])[0], 0.0);
    if (i > 0) std::tie(joints[i].stop_erp, joints[i].stop_cfm) = spring_stop_erp_cfm(model, i);
    bodies.push_back(segments[i]);
    // A joint of no rows (an angular motor with no axis) keeps the chain one island: ODE then steps
    // the bodies together, not as N + 1 islands each with its own set-up.
    dJointAttach(dJointCreateAMotor(world.get(), nullptr), parent, segments[i]);
  }
  // The chain step keeps every body exactly in the plane (angular velocity along z, a rotation about z),
  // where ODE's gyroscopic term w x (I w) is exactly zero. ODE's implicit form of it still solves a 3x3
  // system per body per step (about a fifth of the step's instructions) and rounds in the 12th digit;
  // off, the physics is the same.
  for (const dBodyID b : bodies) dBodySetGyroscopicMode(b, 0);
  const double erp = dWorldGetERP(world.get()), cfm = dWorldGetCFM(world.get());
  chain = std::make_unique<OdeChainStep>(std::move(bodies), std::move(joints), erp, cfm, cfm,
                                         model.design.gait.servo_torque_limit_n_m);
}

// Servo: track the sinusoid's position and velocity at the end of the step.
void drive_servo(OdeWorld& w, RolloutState& s, const GaitDef& gait, const StepConstants& c, long step) {
  const double t_next = (step + 1) * c.dt;
  const double phase = c.omega_drive * t_next;
  // Soft start: the command's envelope rises as (1 - cos) over the ramp, so the servo never jumps in
  // speed (no real servo can) and the start does not depend on the step.
  double env = 1.0, env_rate = 0.0;
  if (t_next < c.ramp_time) {
    env = 0.5 * (1.0 - std::cos(kPi * t_next / c.ramp_time));
    env_rate = 0.5 * kPi / c.ramp_time * std::sin(kPi * t_next / c.ramp_time);
  }
  const double theta_target = env * (gait.bias_rad + gait.amplitude_rad * std::sin(phase));
  const double theta_rate_target = env * gait.amplitude_rad * c.omega_drive * std::cos(phase) +
                                   env_rate * (gait.bias_rad + gait.amplitude_rad * std::sin(phase));
  s.servo_rate = kOdeAngleSign * (theta_rate_target + c.servo_gain * (theta_target - s.joint_angle[0]));
  for (std::size_t i = 0; i < s.joint_angle.size(); ++i) s.ode_angles[i] = kOdeAngleSign * s.joint_angle[i];
  if (w.chain) return;
  dJointSetAMotorParam(w.motors[0], dParamVel, s.servo_rate);
  for (std::size_t i = 0; i < w.motors.size(); ++i) dJointSetAMotorAngle(w.motors[i], 0, s.ode_angles[i]);
}

// Fin: reactive force on every segment, explicit remainder only; the tip force on the last one.
void apply_fin_forces(OdeWorld& w, RolloutState& s, const FishModel& model, const StepConstants& c,
                      long step) {
  const std::size_t n_seg = w.segments.size();
  for (std::size_t i = 0; i < n_seg; ++i) {
    const dBodyID seg = w.segments[i];
    const dReal* r = dBodyGetRotation(seg);
    const Vec2 tangent(-r[0], -r[4]);  // the segment's -x axis points from base to tip
    const Vec2 v = xy(dBodyGetLinearVel(seg));
    const double omega = dBodyGetAngularVel(seg)[2];
    const Vec2 a_prev = step == 0 ? Vec2::Zero() : Vec2((v - s.previous_velocity[i]) / c.dt);
    s.previous_velocity[i] = v;
    const Vec2 f =
        hydro::reactive_force_explicit_part(model.chain.added_mass_kg[i], v, a_prev, tangent, omega);
    dBodyAddForce(seg, f.x(), f.y(), 0);
    if (i == n_seg - 1) {
      const Vec2 tip_v = v + omega * c.tip_offset * hydro::normal_of(tangent);
      const Vec2 ft = hydro::tip_force(model.chain.tip_added_mass_per_length, tip_v, tangent);
      const dReal* p = dBodyGetPosition(seg);
      dBodyAddForceAtPos(seg, ft.x(), ft.y(), 0, p[0] + c.tip_offset * tangent.x(),
                         p[1] + c.tip_offset * tangent.y(), 0);
    }
  }
}

// Body: drag in its own frame, the lagged sway added mass beyond the implicit surge share, yaw drag.
void apply_body_forces(OdeWorld& w, RolloutState& s, const FishModel& model, const StepConstants& c,
                       long step) {
  const FinDesign& d = model.design;
  const double yaw = yaw_of(w.body);
  const Vec2 ex(std::cos(yaw), std::sin(yaw));
  const Vec2 ey(-ex.y(), ex.x());
  const Vec2 v = xy(dBodyGetLinearVel(w.body));
  const Vec2 local_v(v.dot(ex), v.dot(ey));
  const Vec2 drag_local =
      hydro::body_drag_force(local_v, d.water.density_kg_m3, d.body.surge_drag_coefficient,
                             d.body.wetted_area_m2, d.body.sway_drag_coefficient, d.body.lateral_area_m2);
  const Vec2 a_prev = step == 0 ? Vec2::Zero() : Vec2((v - s.previous_body_velocity) / c.dt);
  s.previous_body_velocity = v;
  const double omega = dBodyGetAngularVel(w.body)[2];
  double moment = hydro::yaw_drag_moment(omega, d.body.yaw_drag_coefficient_n_m_s2);
  Vec2 f;
  if (d.body.added_mass_coupling) {
    // The body frame's sway acceleration dv/dt = a . ey - u r (a: the world frame's, lagged one step).
    const hydro::AddedMassCoupling k = hydro::added_mass_coupling(
        model.body_sway_extra_added_mass_kg, local_v, omega, a_prev.dot(ey) - local_v.x() * omega);
    f = (drag_local.x() + k.force_body_frame.x()) * ex + (drag_local.y() + k.force_body_frame.y()) * ey;
    moment += k.moment_n_m;
  } else {
    f = drag_local.x() * ex + drag_local.y() * ey - model.body_sway_extra_added_mass_kg * a_prev.dot(ey) * ey;
  }
  dBodyAddForce(w.body, f.x(), f.y(), 0);
  dBodyAddTorque(w.body, 0, 0, moment);
}

// Every body back onto the plane; the yaws and joint angles brought up to date. The chain step needs no
// projection: its forces lie in the plane and its torques about z, so ODE's integration keeps z, roll and
// pitch exactly zero.
void project_to_plane(OdeWorld& w, RolloutState& s) {
  if (w.chain) {
    // Each joint's angle from the two rotations (one atan2, no wrap); a segment's yaw as its parent's
    // plus the joint's, which only the observer's frames use.
    s.yaws[0] = yaw_of(w.body);
    const dReal* parent = dBodyGetRotation(w.body);
    for (std::size_t i = 0; i < w.segments.size(); ++i) {
      const dReal* child = dBodyGetRotation(w.segments[i]);
      s.joint_angle[i] = std::atan2(child[4] * parent[0] - child[0] * parent[4],
                                    child[0] * parent[0] + child[4] * parent[4]);
      s.yaws[i + 1] = s.yaws[i] + s.joint_angle[i];
      parent = child;
    }
    return;
  }
  s.yaws[0] = project_body_to_plane(w.body);
  for (std::size_t i = 0; i < w.segments.size(); ++i) {
    s.yaws[i + 1] = project_body_to_plane(w.segments[i]);
    s.joint_angle[i] = wrap_angle(s.yaws[i + 1] - s.yaws[i]);
  }
}

// The servo's torque, peak and work over the step just taken.
void record_servo(const OdeWorld& w, RolloutState& s, double dt) {
  // the angular motor applies a pure torque
  s.servo_torque = w.chain ? s.chain_servo_torque : w.servo_feedback.t2[2];
  const double relative_rate = dBodyGetAngularVel(w.segments[0])[2] - dBodyGetAngularVel(w.body)[2];
  s.work_j += s.servo_torque * relative_rate * dt;
  s.peak_servo_torque = std::max(s.peak_servo_torque, std::abs(s.servo_torque));
}

// Why the run has diverged, or an empty string while it has not.
std::string divergence(const OdeWorld& w, const RolloutState& s) {
  const Vec2 body_v = xy(dBodyGetLinearVel(w.body));
  if (!std::isfinite(body_v.squaredNorm()) || body_v.norm() > kMaxBodySpeed_m_s)
    return describe("diverged: body speed out of bounds", body_v.norm(), "m/s");
  for (const dBodyID seg : w.segments) {
    const double omega = dBodyGetAngularVel(seg)[2];
    if (!std::isfinite(omega) || std::abs(omega) > kMaxAngularSpeed_rad_s)
      return describe("diverged: fin segment spinning", omega, "rad/s");
  }
  for (std::size_t i = 1; i < w.segments.size(); ++i) {
    if (std::abs(s.joint_angle[i]) > kMaxJointAngle_rad)
      return describe("fin folded back on itself: passive joint angle", s.joint_angle[i] * 180.0 / kPi,
                      "deg");
  }
  return {};
}

// Heading unwrapped across +-pi, and the steady window's end poses, after step `done_steps`.
void bookkeeping(const OdeWorld& w, RolloutState& s, const SteadyWindow& window, long done_steps) {
  const double yaw = s.yaws[0];
  s.unwrapped_yaw += wrap_angle(yaw - s.last_yaw);
  s.last_yaw = yaw;
  const dReal* bp = dBodyGetPosition(w.body);
  if (done_steps == window.start_step) s.window_start = {bp[0], bp[1], s.unwrapped_yaw};
  if (done_steps == window.end_step) s.window_end = {bp[0], bp[1], s.unwrapped_yaw};
}

void emit_frame(const OdeWorld& w, RolloutState& s, TrajectoryObserver& observer, double time_s) {
  FrameView frame;
  frame.time_s = time_s;
  const dReal* bp = dBodyGetPosition(w.body);
  frame.body = {bp[0], bp[1], s.unwrapped_yaw};
  for (std::size_t i = 0; i < w.segments.size(); ++i) {
    const dReal* p = dBodyGetPosition(w.segments[i]);
    s.segment_poses[i] = {p[0], p[1], s.yaws[i + 1]};
  }
  frame.segments = s.segment_poses;
  frame.joint_angles = s.joint_angle;
  frame.servo_torque_n_m = s.servo_torque;
  observer.on_frame(frame);
}

SimulationResult failed(std::string why, long steps, double dt, const RolloutState& s, double stiffness) {
  SimulationResult result;
  result.fin_stiffness_n_m = stiffness;
  result.peak_servo_torque_n_m = s.peak_servo_torque;
  std::ostringstream text;
  text << why << " at t = " << steps * dt << " s";
  result.error = text.str();
  result.steps = steps;
  return result;
}

SimulationResult finished(const OdeWorld& w, const RolloutState& s, const FishModel& model, long n_steps,
                          const SteadyWindow& window) {
  const double dt = model.design.simulation.time_step_s;
  const double duration = n_steps * dt;
  const dReal* bp = dBodyGetPosition(w.body);
  SimulationResult result;
  result.fin_stiffness_n_m = model.fin_stiffness_n_m;
  result.peak_servo_torque_n_m = s.peak_servo_torque;
  result.valid = true;
  result.steps = n_steps;
  result.mean_speed_m_s = bp[0] / duration;
  result.lateral_drift_m = bp[1];
  result.heading_change_rad = s.unwrapped_yaw;
  result.mean_servo_power_w = s.work_j / duration;
  result.steady_speed_m_s =
      steady_speed_along_heading(s.window_start, s.window_end, (window.end_step - window.start_step) * dt);
  return result;
}

}  // namespace

SteadyWindow steady_window(long n_steps, double dt, double frequency_hz, int steady_cycles) {
  const double duration = n_steps * dt;
  // The last whole cycles that fit in the run.
  const long whole_cycles = static_cast<long>(std::floor(duration * frequency_hz + 1e-9));
  const long window_cycles = std::min<long>(steady_cycles, whole_cycles);
  SteadyWindow window{0, n_steps};
  if (window_cycles >= 1) {
    window.end_step = std::lround(whole_cycles / frequency_hz / dt);
    window.start_step = std::lround((whole_cycles - window_cycles) / frequency_hz / dt);
  }
  return window;
}

double steady_speed_along_heading(const Pose2& start, const Pose2& end, double window_s) {
  const double mean_heading = 0.5 * (start.yaw + end.yaw);
  return ((end.x - start.x) * std::cos(mean_heading) + (end.y - start.y) * std::sin(mean_heading)) / window_s;
}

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
  m.chain = fin_chain(design);
  for (int i = 0; i < n; ++i) {
    double inertia = m.chain.yaw_inertia_kg_m2[i];
    // integral of m s^2 ds over the segment: the rotational added inertia that lumping leaves out
    if (design.simulation.hydro_distribution == HydroDistribution::kDistributed)
      inertia += m.chain.added_inertia_kg_m2[i];
    m.segment_ode_yaw_inertia_kg_m2.push_back(inertia);
  }
  m.fin_stiffness_n_m = fin_stiffness(fin);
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
  const double dt = d.simulation.time_step_s;
  const long n_steps = std::max(1L, std::lround(d.simulation.duration_s / dt));
  const StepConstants c{dt, 2.0 * kPi * d.gait.frequency_hz, d.gait.start_ramp_cycles / d.gait.frequency_hz,
                        std::min(d.gait.servo_gain_1_s, 1.0 / dt), 0.5 * model.segment_length_m};
  const SteadyWindow window = steady_window(n_steps, dt, d.gait.frequency_hz, d.simulation.steady_cycles);
  const long sample_every = std::max(1L, std::lround(options.sample_interval_s / dt));

  OdeWorld w(model);
  RolloutState s(d.fin.segments);
  if (options.observer != nullptr) emit_frame(w, s, *options.observer, 0.0);
  for (long step = 0; step < n_steps; ++step) {
    drive_servo(w, s, d.gait, c, step);
    apply_fin_forces(w, s, model, c, step);
    apply_body_forces(w, s, model, c, step);
    if (w.chain) s.chain_servo_torque = w.chain->add_constraint_forces(s.servo_rate, s.ode_angles, dt);
    if (d.simulation.solver_iterations > 0)
      dWorldQuickStep(w.world.get(), dt);
    else
      dWorldStep(w.world.get(), dt);
    project_to_plane(w, s);
    record_servo(w, s, dt);
    if (std::string why = divergence(w, s); !why.empty())
      return failed(std::move(why), step + 1, dt, s, model.fin_stiffness_n_m);
    bookkeeping(w, s, window, step + 1);
    if (options.observer != nullptr && (step + 1) % sample_every == 0)
      emit_frame(w, s, *options.observer, (step + 1) * dt);
    if (options.interrupt != nullptr && (step + 1) % kInterruptSteps == 0) (*options.interrupt)();
  }
  return finished(w, s, model, n_steps, window);
}

}  // namespace finforge
