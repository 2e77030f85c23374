// What a fin evolution can optimise: the single fitness of the hill climber, GA and CMA-ES, and the
// objectives NSGA-II trades against each other. Every objective has a unit-named column and a sense;
// the optimisers see them all maximised (a minimised one negated).
#pragma once

#include <string>
#include <vector>

#include "sim/fin_design.h"
#include "sim/simulation.h"

namespace finforge {

enum class ObjectiveKind {
  kMeanSpeed,        // cm/s, net displacement along the initial heading / duration
  kSteadySpeed,      // cm/s, over the last whole tail-beat cycles
  kMeanServoPower,   // W, time mean of servo torque x relative angular velocity
  kCostOfTransport,  // dimensionless, mean power / (fish mass x g x mean speed)
  kPeakServoTorque,  // N m, max |torque| the servo applied
  kWorstCaseSpeed,   // cm/s, the lowest mean speed over the material's modulus range (printable only)
  kSpeedLowerBound,  // cm/s, the low end of the steady speed's 95 % interval (materials/speed_interval.h)
};

struct ObjectiveInfo {
  ObjectiveKind kind;
  std::string name;    // in experiment files: "mean_speed", ...
  std::string column;  // in outputs, with its unit: "mean_speed_cm_s", ...
  bool maximise = true;
  // On a figure's axis: words and the unit a person reads (mW, not 5e-05 W), and the factor from the
  // column's unit to it.
  std::string axis_label;
  double axis_scale = 1.0;
};

const std::vector<ObjectiveInfo>& objective_catalogue();
const ObjectiveInfo& objective_info(ObjectiveKind kind);
// The names, comma-separated, for error messages.
std::string objective_names();

// The fish's mass for the cost of transport: the body plus the fin plate, kg.
double fish_mass_kg(const FinDesign& design);

// One objective of a simulated design in its own units; the worst-case speed and the speed's lower
// bound are not computed here (they need more simulations) and must come from the caller.
double objective_value(ObjectiveKind kind, const FinDesign& design, const SimulationResult& result);

}  // namespace finforge
