// Speed against Young's modulus: the simulator's (Fig. 5) or the anchored model's (Fig. 4), every
// modulus of a range evaluated in parallel, with its CSV table and its figure.
#pragma once

#include <string>
#include <vector>

#include "core/svg_plot.h"
#include "sim/batch.h"
#include "sim/fin_design.h"

namespace finforge {

// "FROM:TO:STEP" with pressure units ("0.05GPa:5GPa:0.05GPa"): 0 < FROM <= TO, STEP > 0, at most
// 100 000 points. Errors name `field`.
std::vector<double> parse_modulus_range(const std::string& spec, const std::string& field);

enum class SweepModel { kSimulation, kAnchored };

struct SweepPoint {
  double modulus_pa = 0, speed_cm_s = 0, steady_cm_s = 0;  // steady: the simulator's only
  bool valid = false;
};

struct ModulusSweep {
  FinDesign base;
  SweepModel model = SweepModel::kSimulation;
  std::vector<SweepPoint> points;  // in the order of the moduli asked for
  std::size_t best = 0;            // the fastest valid point (the first if none is valid)
};

// threads: 0 means every core. The points do not depend on it, nor on `progress` (called after each
// modulus, as simulate_all calls it).
ModulusSweep sweep_modulus(const FinDesign& base, const std::vector<double>& moduli, SweepModel model,
                           int threads, const BatchProgress* progress = nullptr);

// "youngs_modulus_gpa,fin_stiffness_n_m,speed_cm_s[,steady_speed_cm_s],valid", 10 significant digits.
std::string sweep_csv(const ModulusSweep& sweep);
PlotSpec sweep_figure(const ModulusSweep& sweep);
// "argmax: E = ... GPa (K = ... N m), speed ... cm/s"
std::string sweep_summary(const ModulusSweep& sweep);

}  // namespace finforge
