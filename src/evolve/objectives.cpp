#include "evolve/objectives.h"

#include <stdexcept>

namespace finforge {

const std::vector<ObjectiveInfo>& objective_catalogue() {
  static const std::vector<ObjectiveInfo> catalogue = {
      {ObjectiveKind::kMeanSpeed, "mean_speed", "mean_speed_cm_s", true, "mean speed, cm/s"},
      {ObjectiveKind::kSteadySpeed, "steady_speed", "steady_speed_cm_s", true, "steady speed, cm/s"},
      {ObjectiveKind::kMeanServoPower, "mean_servo_power", "mean_servo_power_w", false,
       "mean servo power, mW", 1e3},
      {ObjectiveKind::kCostOfTransport, "cost_of_transport", "cost_of_transport", false,
       "cost of transport, dimensionless (power / (m g v))"},
      {ObjectiveKind::kPeakServoTorque, "peak_servo_torque", "peak_servo_torque_n_m", false,
       "peak servo torque, mN m", 1e3},
      {ObjectiveKind::kWorstCaseSpeed, "worst_case_speed", "worst_case_speed_cm_s", true,
       "worst-case speed over the modulus range, cm/s"},
      {ObjectiveKind::kSpeedLowerBound, "speed_lower_bound", "speed_lower_bound_cm_s", true,
       "speed, 95 % lower bound, cm/s"},
  };
  return catalogue;
}

const ObjectiveInfo& objective_info(ObjectiveKind kind) {
  for (const auto& info : objective_catalogue())
    if (info.kind == kind) return info;
  throw std::logic_error("unknown objective");
}

std::string objective_names() {
  std::string out;
  for (const auto& info : objective_catalogue()) out += (out.empty() ? "" : ", ") + info.name;
  return out;
}

double fish_mass_kg(const FinDesign& d) {
  return d.body.mass_kg + fin_mass(d.fin);  // integrated over a shaped fin's profile, taper and bands
}

double objective_value(ObjectiveKind kind, const FinDesign& design, const SimulationResult& r) {
  constexpr double kG = 9.80665;  // standard gravity, m/s^2
  switch (kind) {
    case ObjectiveKind::kMeanSpeed:
    case ObjectiveKind::kWorstCaseSpeed:
      return r.mean_speed_m_s * 100.0;
    case ObjectiveKind::kSteadySpeed:
    case ObjectiveKind::kSpeedLowerBound:
      return r.steady_speed_m_s * 100.0;
    case ObjectiveKind::kMeanServoPower:
      return r.mean_servo_power_w;
    case ObjectiveKind::kCostOfTransport:
      return r.mean_servo_power_w / (fish_mass_kg(design) * kG * r.mean_speed_m_s);
    case ObjectiveKind::kPeakServoTorque:
      return r.peak_servo_torque_n_m;
  }
  return 0.0;
}

}  // namespace finforge
