#include "sim/fin_design.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/field_error.h"
#include "sim/calibration.h"
#include "sim/design_fields.h"

namespace finforge {
namespace {

// The one field error (core/error.h).
[[noreturn]] void reject(const std::string& field, double value, const std::string& expected) {
  reject_field(field, value, expected);
}

}  // namespace

namespace {

// The table's rows of one section, in order (design_fields.cpp holds each range and why).
void check_section(const FinDesign& d, const char* section) {
  for (const DesignField& f : design_fields())
    if (std::string(f.section) == section) check_design_field(f, d);
}

}  // namespace

void validate(const FinDesign& d) {
  check_section(d, "fin");
  validate_fin_shape(d.fin);
  check_section(d, "gait");
  check_section(d, "body");
  if (!(d.body.sway_added_mass_coefficient >= d.body.surge_added_mass_coefficient))
    reject("body.sway_added_mass_coefficient", d.body.sway_added_mass_coefficient,
           ">= body.surge_added_mass_coefficient");
  check_section(d, "water");
  check_section(d, "simulation");
  const double steps = d.simulation.duration_s / d.simulation.time_step_s;
  if (steps > kMaxSteps) {
    std::ostringstream msg;
    msg << "simulation: " << d.simulation.duration_s << " s at " << d.simulation.time_step_s * 1000.0
        << " ms is " << steps << " steps (expected at most " << kMaxSteps
        << ": a longer step or a shorter duration)";
    throw InputError(msg.str());
  }
  if (d.simulation.solver_iterations < 0 || d.simulation.solver_iterations > 1000)
    reject("simulation.solver_iterations", d.simulation.solver_iterations, "0 (the dense step) .. 1000");
  if (d.calibration) validate(*d.calibration);
}

double fin_stiffness(const FinDef& fin) {
  if (is_shaped(fin))
    return is_uniform(fin) ? fin_stiffness(uniform_equivalent(fin)) : shaped_fin_stiffness(fin);
  const double h = fin.thickness_m;
  return plate_modulus(fin) * fin.modulus_factor * fin.height_m * h * h * h / (12.0 * fin.length_m);
}

double retardation_time_s(const FinDesign& d) {
  return retardation_time_s(d.fin.material, d.gait.frequency_hz, d.fin.damping_time_s) * d.fin.damping_scale;
}

double joint_stiffness(const FinDef& fin) {
  return fin.segments > 1 ? (fin.segments - 1) * fin_stiffness(fin) : 0.0;
}

double added_mass_per_length(const FinDef& fin, const WaterDef& water) {
  return water.fin_added_mass_coefficient * 0.25 * std::numbers::pi * water.density_kg_m3 * fin.height_m *
         fin.height_m;
}

double fin_mass(const FinDef& fin) {
  if (is_shaped(fin)) return is_uniform(fin) ? fin_mass(uniform_equivalent(fin)) : shaped_fin_mass(fin);
  return fin.material.density_kg_m3 * fin.length_m * fin.height_m * fin.thickness_m;
}

bool uses_chain_step(const FinDesign& design) {
  const SimulationDef& s = design.simulation;
  if (s.solver_iterations > 0) return false;  // ODE's iterative step, which takes ODE's joints
  return s.constraint_solver == ConstraintSolver::kChain ||
         (s.constraint_solver == ConstraintSolver::kAuto && !is_uniform(design.fin));
}

}  // namespace finforge
