#include "sim/design_fields.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/field_error.h"

namespace finforge {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// A field of the design by a capture-free lambda: the table's rows are plain data.
#define FIELD(member) [](FinDesign& d) -> double& { return d.member; }
#define INTEGER(member) [](FinDesign& d) -> int& { return d.member; }

// Physical ranges of a robot of this class (a few cm to a metre, grams to kilograms); ODE never sees a
// value outside them, so none can trip its assertions. Each default, with its source, is in fin_design.h.
std::vector<DesignField> make_table() {
  return {
      {"fin", "length_cm", 1e-2, 0.5, 100.0, "cm", FIELD(fin.length_m), nullptr, kFieldGene},
      {"fin", "height_cm", 1e-2, 0.2, 50.0, "cm", FIELD(fin.height_m), nullptr, kFieldGene},
      {"fin", "thickness_mm", 1e-3, 0.001, 50.0, "mm", FIELD(fin.thickness_m), nullptr, kFieldGene},
      {"fin", "youngs_modulus_gpa", 1e9, 1e-6, 1000.0, "GPa", FIELD(fin.material.youngs_modulus_pa), nullptr,
       kFieldMaterial | kFieldGene},
      {"fin", "density_kg_m3", 1.0, 100.0, 20000.0, "kg/m^3", FIELD(fin.material.density_kg_m3), nullptr,
       kFieldMaterial},
      {"fin", "segments", 1.0, 1, 50, "", nullptr, INTEGER(fin.segments), 0, "an integer in 1..50"},
      {"fin", "damping_time_ms", 1e-3, 0.0, 1000.0, "ms", FIELD(fin.damping_time_s), nullptr, 0},
      {"fin", "modulus_factor", 1.0, 0.1, 10.0, "", FIELD(fin.modulus_factor), nullptr,
       kFieldCalibratable | kFieldWrittenIfNotOne},
      {"fin", "damping_scale", 1.0, 0.01, 100.0, "", FIELD(fin.damping_scale), nullptr,
       kFieldCalibratable | kFieldWrittenIfNotOne},
      // phi_c x 2 of the range's top, 0.45, stays below 1; x 0.3 of its bottom, 0.2, above 0.
      {"fin", "percolation_factor", 1.0, 0.3, 2.0, "", FIELD(fin.voxel_field.law.percolation_factor), nullptr,
       kFieldCalibratable | kFieldWrittenIfNotOne},
      {"fin", "poisson_ratio", 1.0, 0.0, 0.49, "", FIELD(fin.material.poisson_ratio), nullptr,
       kFieldMaterial | kFieldWrittenIfPositive},
      {"fin", "loss_factor", 1.0, 0.0, 2.0, "", FIELD(fin.material.loss_factor), nullptr,
       kFieldMaterial | kFieldWrittenIfPositive},
      {"gait", "frequency_hz", 1.0, 0.01, 20.0, "Hz", FIELD(gait.frequency_hz), nullptr, kFieldGene},
      {"gait", "amplitude_deg", kDegToRad, 0.0, 80.0, "deg", FIELD(gait.amplitude_rad), nullptr, kFieldGene},
      {"gait", "bias_deg", kDegToRad, -45.0, 45.0, "deg", FIELD(gait.bias_rad), nullptr, kFieldGene},
      {"gait", "servo_torque_limit_n_m", 1.0, 1e-6, 100.0, "N m", FIELD(gait.servo_torque_limit_n_m),
       nullptr},
      {"gait", "servo_gain_1_s", 1.0, 1e-3, 1e5, "1/s", FIELD(gait.servo_gain_1_s), nullptr},
      {"gait", "start_ramp_cycles", 1.0, 0.0, 10.0, "", FIELD(gait.start_ramp_cycles), nullptr},
      {"body", "length_cm", 1e-2, 1.0, 200.0, "cm", FIELD(body.length_m), nullptr},
      {"body", "mass_kg", 1.0, 1e-3, 100.0, "kg", FIELD(body.mass_kg), nullptr},
      {"body", "yaw_inertia_kg_m2", 1.0, 1e-9, 100.0, "kg m^2", FIELD(body.yaw_inertia_kg_m2), nullptr},
      {"body", "wetted_area_cm2", 1e-4, 1.0, 1e5, "cm^2", FIELD(body.wetted_area_m2), nullptr},
      {"body", "lateral_area_cm2", 1e-4, 1.0, 1e5, "cm^2", FIELD(body.lateral_area_m2), nullptr},
      // A body without surge drag accelerates without bound under any net thrust.
      {"body", "surge_drag_coefficient", 1.0, 1e-4, 10.0, "", FIELD(body.surge_drag_coefficient), nullptr,
       kFieldCalibratable},
      {"body", "sway_drag_coefficient", 1.0, 0.0, 10.0, "", FIELD(body.sway_drag_coefficient), nullptr},
      {"body", "yaw_drag_coefficient_n_m_s2", 1.0, 0.0, 1.0, "N m s^2",
       FIELD(body.yaw_drag_coefficient_n_m_s2), nullptr, kFieldCalibratable},
      {"body", "surge_added_mass_coefficient", 1.0, 0.0, 10.0, "", FIELD(body.surge_added_mass_coefficient),
       nullptr},
      {"body", "yaw_added_inertia_coefficient", 1.0, 0.0, 10.0, "", FIELD(body.yaw_added_inertia_coefficient),
       nullptr},
      {"body", "sway_added_mass_coefficient", 1.0, 0.0, 10.0, "", FIELD(body.sway_added_mass_coefficient),
       nullptr},
      {"water", "density_kg_m3", 1.0, 500.0, 2000.0, "kg/m^3", FIELD(water.density_kg_m3), nullptr},
      {"water", "fin_added_mass_coefficient", 1.0, 0.01, 10.0, "", FIELD(water.fin_added_mass_coefficient),
       nullptr, kFieldCalibratable},
      {"simulation", "duration_s", 1.0, 1e-3, kMaxDurationS, "s", FIELD(simulation.duration_s), nullptr},
      {"simulation", "time_step_ms", 1e-3, kMinTimeStepS * 1000.0, 20.0, "ms", FIELD(simulation.time_step_s),
       nullptr},
      {"simulation", "steady_cycles", 1.0, 1, 1000, "", nullptr, INTEGER(simulation.steady_cycles)},
  };
}

#undef FIELD
#undef INTEGER

// The one field error (core/error.h).
[[noreturn]] void reject(const std::string& field, double value, const std::string& expected) {
  reject_field(field, value, expected);
}

}  // namespace

std::string expected_text(const DesignField& f) {
  if (f.expected != nullptr) return f.expected;
  std::ostringstream expected;
  expected << f.min << " .. " << f.max << (f.unit[0] ? " " : "") << f.unit;
  return expected.str();
}

double file_per_si(const DesignField& f) {
  // Degrees as the validator always converted them (180 / pi); the other units' 1 / x are exact.
  return f.si_per_file == kDegToRad ? 180.0 / std::numbers::pi : 1.0 / f.si_per_file;
}

const std::vector<DesignField>& design_fields() {
  static const std::vector<DesignField> table = make_table();
  return table;
}

const DesignField* find_design_field(const std::string& section, const std::string& key) {
  for (const DesignField& f : design_fields())
    if (section == f.section && key == f.key) return &f;
  return nullptr;
}

std::vector<const DesignField*> design_fields_with(DesignFieldFlags flag) {
  std::vector<const DesignField*> out;
  for (const DesignField& f : design_fields())
    if ((f.flags & flag) != 0) out.push_back(&f);
  return out;
}

void check_design_field(const DesignField& f, const FinDesign& d) {
  if (f.integer != nullptr) {
    const int v = f.integer(const_cast<FinDesign&>(d));
    if (v < f.min || v > f.max) reject(f.name(), v, expected_text(f));
    return;
  }
  const double v = f.get(d) * file_per_si(f);
  if (!(std::isfinite(v) && v >= f.min && v <= f.max)) reject(f.name(), v, expected_text(f));
}

}  // namespace finforge
