// The ODE robotic-fish simulator: a rigid body and a fin of N rigid segments in the horizontal plane.
// FishModel is immutable and may be shared by threads; each simulate() call owns its ODE world.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "sim/fin_design.h"
#include "sim/fin_shape.h"

namespace finforge {

// Everything simulate() needs, derived once from a design (SI units).
struct FishModel {
  FinDesign design;
  double segment_length_m = 0;
  FinChain chain;  // per segment and joint: masses, inertias, springs (fin_shape.h)
  std::vector<double>
      segment_ode_yaw_inertia_kg_m2;         // plate inertia, plus the added inertia when distributed
  double fin_stiffness_n_m = 0;              // K_s
  double body_ode_mass_kg = 0;               // body mass plus surge added mass (isotropic, implicit)
  double body_sway_extra_added_mass_kg = 0;  // (k2 - k1) m_displaced, explicit with a one-step lag
  double body_ode_yaw_inertia_kg_m2 = 0;     // (1 + k') I
};

FishModel make_model(const FinDesign& design);  // validates the design

struct SimulationResult {
  bool valid = false;
  std::string error;                 // why not valid
  double mean_speed_m_s = 0;         // net displacement along the initial heading / duration
  double steady_speed_m_s = 0;       // over the last whole tail-beat cycles, along the mean heading
  double lateral_drift_m = 0;        // final displacement across the initial heading (+ = to port)
  double heading_change_rad = 0;     // final yaw minus initial yaw, unwrapped (+ = turned to port)
  double peak_servo_torque_n_m = 0;  // max |torque| the servo applied
  double mean_servo_power_w = 0;     // time mean of torque x relative angular velocity
  double fin_stiffness_n_m = 0;      // K_s of the design
  long steps = 0;
};

// A planar pose: position (m) and yaw (rad).
struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};

// One sampled instant. Spans are valid only during the call.
struct FrameView {
  double time_s = 0;
  Pose2 body;
  std::span<const Pose2> segments;       // centre poses, base to tip
  std::span<const double> joint_angles;  // servo angle, then each passive joint (rad)
  double servo_torque_n_m = 0;
};

class TrajectoryObserver {
 public:
  virtual ~TrajectoryObserver() = default;
  virtual void on_frame(const FrameView& frame) = 0;
};

struct SimulationOptions {
  TrajectoryObserver* observer = nullptr;  // not owned; nullptr: no trajectory
  double sample_interval_s = 0.01;         // observer sampling; the step is used when larger
  // Called every kInterruptSteps steps when set; it may throw to stop a long run (Python's Ctrl-C). The
  // run's numbers do not depend on it.
  const std::function<void()>* interrupt = nullptr;
};
constexpr long kInterruptSteps = 2000;

// The steady window: the last `steady_cycles` whole tail-beat cycles that fit in `n_steps` steps, as
// [start_step, end_step) in steps from rest; the whole run when not even one cycle fits.
struct SteadyWindow {
  long start_step = 0, end_step = 0;
};
SteadyWindow steady_window(long n_steps, double dt, double frequency_hz, int steady_cycles);

// The speed between two poses along their mean heading, over `window_s` seconds.
double steady_speed_along_heading(const Pose2& start, const Pose2& end, double window_s);

// Runs one evaluation from rest. Never throws for a diverging run: it comes back invalid with a reason.
SimulationResult simulate(const FishModel& model, const SimulationOptions& options = {});

// ODE needs one global initialisation and a per-thread one; every simulate() call makes sure of both.
void ensure_ode_ready_on_this_thread();

}  // namespace finforge
