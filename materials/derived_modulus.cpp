// A rubber-like grade's modulus from what the data sheet publishes: its Shore A hardness (Qi, Joyce &
// Boyce; Gent for comparison) and the secant at break that widens the range (material_database.h).
#include <cmath>
#include <numbers>

#include "materials/material_database.h"

namespace finforge {

double gent_modulus_from_shore_a(double s) {
  return 1e6 * 0.0981 * (56.0 + 7.62336 * s) / (0.137505 * (254.0 - 2.54 * s));
}

double qi_modulus_from_shore_a(double s) {
  // erf^-1 by Newton's method on std::erf (monotone, converges in a few steps from 0 for s < 99.9).
  const double target = s / 100.0;
  double x = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double step = (std::erf(x) - target) / (2.0 / std::sqrt(std::numbers::pi) * std::exp(-x * x));
    x -= step;
    if (std::abs(step) < 1e-15) break;
  }
  const double root_e = x / 3.186e-4;
  return root_e * root_e;
}

PropertyRange qi_modulus_range(double shore_a_min, double shore_a_max) {
  PropertyRange r;
  r.min = qi_modulus_from_shore_a(shore_a_min) / kQiModelErrorFactor;
  r.max = qi_modulus_from_shore_a(shore_a_max) * kQiModelErrorFactor;
  r.provenance = Provenance::kDerived;
  r.formula = "qi_shore_a";
  r.source = "Qi, Joyce & Boyce (2003) from the Shore A range";
  return r;
}

std::optional<PropertyRange> secant_modulus_at_break(const Material& m) {
  if (!m.tensile_strength_pa || !m.elongation_at_break || !(m.elongation_at_break->min > 0))
    return std::nullopt;
  PropertyRange r;
  r.min = m.tensile_strength_pa->min / m.elongation_at_break->max;
  r.max = m.tensile_strength_pa->max / m.elongation_at_break->min;
  r.provenance = Provenance::kDerived;
  r.formula = "secant_at_break";
  r.source = "the sheet's tensile strength / elongation at break";
  return r;
}

}  // namespace finforge
