// The fin design: every input of one simulation, with defaults. SI units inside; the JSON file and the
// command line carry units in their names ("length_cm") or suffixes ("8cm").
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/fin_material.h"
#include "sim/voxel_field.h"

namespace finforge {

// Where the reactive (added-mass) force of each fin segment acts.
enum class HydroDistribution {
  kLumped,       // at the segment's centre, as the paper does
  kDistributed,  // integrated along the segment: adds the plate's rotational added inertia m l^3 / 12
};

// How the fin's joints are solved each step (docs/results.md, "A step that scales").
enum class ConstraintSolver {
  // The default: the chain step for a fin that is not a uniform rectangle (shaped, tapered, banded,
  // voxel), the dense step for the paper's rectangle, whose figures stay bit-identical with every
  // earlier one. The two agree to under 1e-9 of a speed (scripts/chain_step_check.py).
  kAuto,
  kDense,  // ODE's dense step (dWorldStep with the joints): the reference
  kChain,  // the same equations in linear time (sim/chain_constraints.h); ODE integrates the bodies
};

// A control point of the planform: the span at a fraction of the chord (docs/shaped-fins.md).
struct SpanPoint {
  double chord_fraction = 0.0;  // 0 (root) .. 1 (trailing edge); strictly increasing along a profile
  double span_m = 0.025;        // d, m; 0.2 .. 50 cm
};

// A band of the chord made of one material: from the previous band's end (0 for the first) to its own.
struct FinBand {
  double end_fraction = 1.0;  // (previous end, 1]; the last band ends at 1
  FinMaterial material;       // as FinDef's
};

// The caudal fin: a plate split into equal rigid segments joined by passive springs. A rectangle of one
// material unless a span profile, a tip thickness or bands say otherwise (a shaped, graded fin).
struct FinDef {
  double length_m = 0.08;        // chord from the servo to the trailing edge, m; > 0 (paper: 8 cm)
  double height_m = 0.025;       // span d, m; > 0 (paper: 2.5 cm)
  double thickness_m = 0.001;    // h, m; > 0 (paper's printed fins: 1 mm)
  FinMaterial material;          // E, density, nu, loss factor and code (fin_material.h); a bound
                                 // material's loss factor replaces damping_time_s by
                                 // tau = loss_factor / (2 pi f) at the gait's frequency f
  int segments = 3;              // N rigid segments, 1..50 (paper: 3); N - 1 passive joints
  double damping_time_s = 0.01;  // Kelvin-Voigt retardation time tau, s; >= 0: joint c = tau k.
                                 // 10 ms is a loss factor of ~0.06 at 0.9 Hz, typical of glassy polymers
  // What a tank teaches that no data sheet publishes (trials analyze fits them; 1 = the data sheet's):
  double modulus_factor = 1.0;  // every material's modulus as the fin bends at its beat over the sheet's
                                // (a storage modulus over a quasi-static or Shore-derived one), 0.1 .. 10
  double damping_scale = 1.0;   // every joint's retardation time over the loss factor's, 0.01 .. 100
  // Shape and grading (each optional):
  std::vector<SpanPoint> span_profile;  // empty: the span is height_m everywhere; else 2..8 points from
                                        // chord fraction 0 to 1, piecewise linear between them
  double tip_thickness_m = 0.0;         // 0: thickness_m everywhere; > 0: linear taper from thickness_m at
                                        // the root to this at the trailing edge
  std::vector<FinBand> bands;           // empty: the fin's own material everywhere; else 1..8 bands
  VoxelField voxel_field;  // empty: bands or the fin's material; else a voxel blend along the chord
                           // (voxel_field.h), not together with bands
};

// The servo at the body-fin joint, tracking theta(t) = bias + amplitude sin(2 pi f t).
struct GaitDef {
  double frequency_hz = 0.9;               // f, Hz; > 0 (paper: 0.9 Hz)
  double amplitude_rad = 0.2617993877991;  // peak angle, rad; 0 .. 80 deg (paper: 15 deg, 30 deg p-p)
  double bias_rad = 0.0;                   // offset angle, rad; -45 .. 45 deg (paper: 0)
  double servo_torque_limit_n_m = 0.35;    // stall torque, N m; > 0 (a micro servo, ~3.6 kg cm)
  double servo_gain_1_s = 50.0;            // position gain k_p of the tracking loop, 1/s; > 0
  double start_ramp_cycles = 1.0;          // the command's amplitude and bias rise smoothly over this many
                                           // cycles from rest, 0 .. 10; 0 = an impulsive start
};

// The rigid fish body, neutrally buoyant in the horizontal plane. Default geometry: an ellipsoid with
// semi-axes 7 x 2 x 2.5 cm (14 cm long as the paper's robot; width and height chosen for a robot of
// that class). No published mass or coefficients exist for the paper's robot (docs/physics-sources.md):
// mass, inertia and areas follow from that ellipsoid, the coefficients are documented estimates, and the
// trial analysis can calibrate the surge drag to measured speeds.
struct BodyDef {
  double length_m = 0.14;                // m; > 0; the fin hinge is at the body's tail end
  double mass_kg = 0.1466;               // kg; > 0; = rho_water x ellipsoid volume (neutral)
  double yaw_inertia_kg_m2 = 1.554e-4;   // kg m^2; > 0; ellipsoid m (a^2 + b^2) / 5
  double wetted_area_m2 = 0.01617;       // m^2; > 0; ellipsoid surface (Thomsen's formula)
  double lateral_area_m2 = 0.005498;     // m^2; > 0; side projection, pi a c
  double surge_drag_coefficient = 0.30;  // C_D on wetted area; >= 0; calibrated (docs/physics-sources.md)
  double sway_drag_coefficient = 1.0;    // on lateral area; >= 0; a bluff side at Re ~ 1e3-1e4
  double yaw_drag_coefficient_n_m_s2 = 3.0e-4;  // C_M in M = -C_M w|w|, N m s^2; >= 0;
                                                // = rho C_sway (2c) a^4 / 4 for a plate of the side area
  double surge_added_mass_coefficient = 0.12;   // k1 x displaced mass; >= 0; prolate spheroid, a/b ~ 3
  double sway_added_mass_coefficient = 0.80;    // k2 x displaced mass; >= k1; prolate spheroid, a/b ~ 3
  double yaw_added_inertia_coefficient = 0.50;  // k' x yaw inertia; >= 0; prolate spheroid, a/b ~ 3
  // Kirchhoff's coupling of the sway added mass beyond the surge's (the Munk moment and the sway-yaw
  // Coriolis force; hydrodynamics.h). false, as the paper's model: the extra sway added mass acts on the
  // body frame's sway acceleration alone.
  bool added_mass_coupling = false;
};

struct WaterDef {
  double density_kg_m3 = 1000.0;            // rho, kg/m^3; > 0 (fresh water)
  double fin_added_mass_coefficient = 1.0;  // m = coefficient x (pi/4) rho d^2; > 0 (1 = flat plate)
};

struct SimulationDef {
  double duration_s = 10.0;    // swimming time from rest, s; > 0 (paper: 10 s)
  double time_step_s = 0.004;  // ODE step, s; > 0 .. 20 ms (tested stable from 0.1 ms to 5 ms; 4 ms is
                               // within 0.2 % of the 1 ms result: see tests/sim/simulation_accuracy_test)
  HydroDistribution hydro_distribution = HydroDistribution::kLumped;
  int steady_cycles = 3;  // whole tail-beat cycles at the end for the steady speed; >= 1
  // 0: a direct step (constraint_solver's: ODE's dense one or the chain step); > 0: ODE's iterative step
  // (dWorldQuickStep) with this many SOR iterations, 1 .. 1000. Not a design-file key: `bench --design`
  // measured it far from the dense step on chains of 12 segments or more (docs/results.md).
  int solver_iterations = 0;
  // Design-file key "constraint_solver": "auto" (the default, not written), "dense" or "chain". Ignored
  // (dense) when solver_iterations > 0; see uses_chain_step().
  ConstraintSolver constraint_solver = ConstraintSolver::kAuto;
};

// What a tank calibration (`trials analyze`) leaves in the design it writes: how far to trust the fitted
// coefficients, for predictions with intervals (materials/speed_interval.h). Absent: an uncalibrated design.
struct CalibrationDef {
  std::vector<std::string> coefficients;  // fitted, by design-file key: "surge_drag_coefficient", ...
  std::vector<double> log_covariance;     // of their natural logs, p x p row-major; symmetric, PSD
  double model_gap_fraction = 0.0;  // sd of a fin's true speed about the calibrated model, / speed; 0 .. 1
  int residual_dof = 0;             // fins minus coefficients: the t quantile's; 0 = normal
  std::string method;               // how, in words
};

struct FinDesign {
  std::string description;  // free text, kept through every file
  FinDef fin;
  GaitDef gait;
  BodyDef body;
  WaterDef water;
  SimulationDef simulation;
  std::optional<CalibrationDef> calibration;
};

// Limits on a simulation: one evaluation is at most an hour of swimming, a step at least 10 us, and at
// most 10 million steps (under a minute on one core at 3 segments: 3-5 us a step).
constexpr double kMaxDurationS = 3600.0;
constexpr double kMinTimeStepS = 1e-5;
constexpr double kMaxSteps = 1e7;

// Throws InputError naming the first field (as in the JSON file: "fin.length_cm") that is out of its
// physical range (fin_design.cpp lists them; docs/commands.md, "The design file", too).
void validate(const FinDesign& design);

// The modulus the plate bends with: the fin material's (fin_material.h).
inline double plate_modulus(const FinDef& fin) {
  return plate_modulus(fin.material);
}

// K_s = E d h^3 / (12 l), N m: the fin's bending stiffness over its whole length (the paper's Eq. 3), with
// the plate modulus for E. A shaped or graded fin: 1 / integral of ds / (E I(s)) over the chord.
double fin_stiffness(const FinDef& fin);

// The Kelvin-Voigt retardation time of the fin's joints, s: from the material's loss factor at the gait's
// frequency when one is bound, else fin.damping_time_s.
double retardation_time_s(const FinDesign& design);

// Each of the N - 1 passive joints gets (N - 1) K_s, so that the joints in series have the compliance
// l / (E I) of the whole plate, whatever N: a moment at the tip bends the fin by the same angle.
// N = 1 has no passive joint (a rigid fin).
double joint_stiffness(const FinDef& fin);

// m = coefficient (pi/4) rho d^2, kg/m: the added mass per unit length of a flat plate of span d.
double added_mass_per_length(const FinDef& fin, const WaterDef& water);

// The mass of the fin plate, kg (integrated over the planform, thickness and bands when shaped).
double fin_mass(const FinDef& fin);

// The chord queries (fin_geometry.cpp), asked here and nowhere else. A fin is
//   shaped:  a profile, a taper or bands are given (even if they describe a rectangle of one material);
//   uniform: the span, thickness and material are the same along the whole chord, so it is the paper's
//            rectangle, simulated with exactly the scalar formulas above (whatever its lists say);
//   graded:  it has bands and is not uniform: its bands, not one bound material, are what is printed.
bool is_shaped(const FinDef& fin);
bool is_uniform(const FinDef& fin);
bool is_graded(const FinDef& fin);
// Whether a rollout of this design solves its joints with the chain step (ConstraintSolver).
bool uses_chain_step(const FinDesign& design);
// The span d(s), thickness h(s) and band at a chord fraction s in [0, 1].
double span_at(const FinDef& fin, double chord_fraction);
double thickness_at(const FinDef& fin, double chord_fraction);
// The band under chord fraction s (the fin's own material when it has no bands).
FinBand band_at(const FinDef& fin, double chord_fraction);
// The span at the trailing edge, which the tip force uses.
double trailing_edge_span(const FinDef& fin);
// A uniform fin's plain equivalent: the rectangle of its one span, thickness and band material.
FinDef uniform_equivalent(const FinDef& fin);
// The integral over chord fractions [a, b] of f(s) ds: 5-point Gauss-Legendre on each piece between the
// profile's points and the boundaries of bands that differ, split four times (exact for the polynomials
// of masses and inertias; 1 / (d h^3) to ~1e-9).
double chord_integral(const FinDef& fin, double a, double b, const std::function<double(double)>& f);
// K_s and the plate mass of a fin that is not uniform, integrated along the chord.
double shaped_fin_stiffness(const FinDef& fin);
double shaped_fin_mass(const FinDef& fin);
// Throws InputError for a malformed profile, taper or band list ("fin.span_profile[1].chord_fraction").
void validate_fin_shape(const FinDef& fin);

}  // namespace finforge
