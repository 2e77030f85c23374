#include "sim/fin_material.h"

#include <numbers>

namespace finforge {

double plate_modulus(const FinMaterial& m) {
  const double nu = m.poisson_ratio;
  return nu > 0.0 ? m.youngs_modulus_pa / (1.0 - nu * nu) : m.youngs_modulus_pa;
}

double retardation_time_s(const FinMaterial& m, double frequency_hz, double damping_time_s) {
  return m.loss_factor > 0.0 ? m.loss_factor / (2.0 * std::numbers::pi * frequency_hz) : damping_time_s;
}

bool same_physics(const FinMaterial& a, const FinMaterial& b) {
  return a.youngs_modulus_pa == b.youngs_modulus_pa && a.density_kg_m3 == b.density_kg_m3 &&
         a.poisson_ratio == b.poisson_ratio && a.loss_factor == b.loss_factor;
}

}  // namespace finforge
