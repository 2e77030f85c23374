// The design file: JSON with units in every key name. Every later command reads and writes it.
//
// {
//   "description": "...",
//   "fin":   {"length_cm", "height_cm", "thickness_mm", "youngs_modulus_gpa", "density_kg_m3",
//             "segments", "damping_time_ms", "material", "poisson_ratio", "loss_factor",
//             "tip_thickness_mm", "span_profile": [{"chord_fraction", "span_cm"}],
//             "bands": [{"end_fraction", "material", "youngs_modulus_gpa", "density_kg_m3",
//                        "poisson_ratio", "loss_factor"}]},
//   "gait":  {"frequency_hz", "amplitude_deg", "bias_deg", "servo_torque_limit_n_m", "servo_gain_1_s"},
//   "body":  {"length_cm", "mass_kg", "yaw_inertia_kg_m2", "wetted_area_cm2", "lateral_area_cm2",
//             "surge_drag_coefficient", "sway_drag_coefficient", "yaw_drag_coefficient_n_m_s2",
//             "surge_added_mass_coefficient", "sway_added_mass_coefficient",
//             "yaw_added_inertia_coefficient"},
//   "water": {"density_kg_m3", "fin_added_mass_coefficient"},
//   "simulation": {"duration_s", "time_step_ms", "hydro_forces": "lumped"|"distributed", "steady_cycles"}
// }
// Every key is optional (defaults in fin_design.h); an unknown key is an error. The numeric keys, their
// units and ranges are the rows of sim/design_fields.h, which the reader and the writer walk.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "sim/fin_design.h"

namespace finforge {

// Reads and validates. `source` names the file in error messages. A material code takes its properties
// from `catalogue` (the materials database, passed by the caller); with none, a code is only a name and
// its modulus must be given beside it.
FinDesign design_from_json(const nlohmann::json& document, const std::string& source,
                           const MaterialCatalogue* catalogue);
FinDesign read_design_file(const std::string& path, const MaterialCatalogue* catalogue);

// "lumped" or "distributed"; anything else is an InputError naming `field`.
HydroDistribution parse_hydro_distribution(const std::string& text, const std::string& field);
// "auto", "dense" or "chain"; anything else is an InputError naming `field`.
ConstraintSolver parse_constraint_solver(const std::string& text, const std::string& field);

// Every field, in file units.
nlohmann::json design_to_json(const FinDesign& design);
void write_design_file(const std::string& path, const FinDesign& design);

}  // namespace finforge
