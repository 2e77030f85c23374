// What a planned fin is as a part on the table (its bands, planform, thicknesses, resins, gait), the
// range of its predicted speed over every band's modulus range and the printer's thickness error, and
// the tank length its trial needs.
#pragma once

#include <string>
#include <vector>

#include "materials/material_database.h"
#include "sim/fin_design.h"
#include "trials/trial_plan.h"

namespace finforge {

struct PartBand {
  std::string code, name;                             // "" for a free material
  double from = 0.0, to = 1.0;                        // chord fractions
  double modulus_min_pa = 0.0, modulus_max_pa = 0.0;  // the database's range; 0, 0: none
};

struct PartDescription {
  std::vector<PartBand> bands;  // one for a fin of one material
  double length_m = 0.0, root_span_m = 0.0, tip_span_m = 0.0, widest_span_m = 0.0;
  double root_thickness_m = 0.0, tip_thickness_m = 0.0;
  std::vector<std::string> resins;  // every resin the blade needs loaded
  // A voxel-graded blade (no bands): "FLX2040 + RGD835 voxels, rigid fraction 0.9 at 0 %, 0.3 at 100 %".
  std::string voxels;
};

PartDescription describe_part(const MaterialDatabase& db, const FinDesign& design);

// One line for the key and stdout: "FLX9895-DM 0-40 %, RGD835 40-100 %; 10 x 3.0 -> 4.5 cm; 2 -> 1 mm".
std::string part_text(const PartDescription& part);
// "0.9 Hz +-15 deg" (and "bias 5 deg" when not 0).
std::string gait_text(const GaitDef& gait);

// Whether two designs are the same trial: the same part (material, planform, thickness, bands) on the
// same robot at the same gait, whatever their chains, their simulated timing or the coefficients and
// description a calibration gave them (a plan's design and trials next's candidate of it are one fin).
bool same_trial(const FinDesign& a, const FinDesign& b);

// The steady speed of `design` at nominal values, and its least and greatest over each band's (or the
// fin's, or a voxel blend's at every chord position) modulus range, every band at the same end of its
// range, times the printer's thickness error at root and tip: nine simulations.
struct PartSpeedRange {
  double nominal_cm_s = 0.0, min_cm_s = 0.0, max_cm_s = 0.0;
  bool all_valid = true;
};
PartSpeedRange part_speed_range(const MaterialDatabase& db, const FinDesign& design, int threads,
                                const std::function<void()>* interrupt);

// The water a fin's trial needs: the settling swim at its fastest predicted speed (an upper bound: it
// starts from rest), the timed distance and the body's own length, m.
double tank_needed_m(const TrialPlanDef& def, const PlannedFin& fin);

// An InputError naming --tank-length and the first fin that does not fit, with the length it needs and
// a settle time or timed distance that would fit. Nothing when def.tank_length_m is 0 (not given).
void check_tank(const TrialPlan& plan);

}  // namespace finforge
