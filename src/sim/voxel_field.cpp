#include "sim/voxel_field.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/field_error.h"
#include "sim/chord_points.h"

namespace finforge {

double gem_modulus_pa(double soft_pa, double rigid_pa, double phi, double phi_c, double t) {
  if (phi <= 0.0) return soft_pa;
  if (phi >= 1.0) return rigid_pa;
  // (1 - phi)(El^(1/t) - E^(1/t)) / (El^(1/t) + A E^(1/t)) + phi (Eh^(1/t) - E^(1/t)) / (Eh^(1/t) + A
  // E^(1/t)) = 0 with A = (1 - phi_c) / phi_c (McLachlan, J. Am. Ceram. Soc. 73, 1990). The left side falls
  // as E rises from El to Eh: bisection on log E, to a relative 1e-12.
  const double a = (1.0 - phi_c) / phi_c, sl = std::pow(soft_pa, 1.0 / t), sh = std::pow(rigid_pa, 1.0 / t);
  const auto residual = [&](double log_e) {
    const double s = std::exp(log_e / t);
    return (1.0 - phi) * (sl - s) / (sl + a * s) + phi * (sh - s) / (sh + a * s);
  };
  double lo = std::log(soft_pa), hi = std::log(rigid_pa);
  for (int i = 0; i < 100 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (residual(mid) > 0.0 ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

FinMaterial blend_material(const VoxelField& f, double phi) {
  const BlendLaw& law = f.law;
  FinMaterial m;
  const double scale = law.percolation_factor;
  m.youngs_modulus_pa = gem_modulus_pa(f.soft.youngs_modulus_pa, f.rigid.youngs_modulus_pa, phi,
                                       scale * law.percolation_threshold, law.exponent);
  // The range: every corner of (phi_c, t, the soft and the rigid resin's modulus ranges).
  const auto range = [](const FinMaterial& r) {
    return r.has_modulus_range() ? std::pair{r.modulus_min_pa, r.modulus_max_pa}
                                 : std::pair{r.youngs_modulus_pa, r.youngs_modulus_pa};
  };
  const auto [soft_lo, soft_hi] = range(f.soft);
  const auto [rigid_lo, rigid_hi] = range(f.rigid);
  m.modulus_min_pa = m.modulus_max_pa = m.youngs_modulus_pa;
  for (const double pc : {scale * law.percolation_min, scale * law.percolation_max})
    for (const double t : {law.exponent_min, law.exponent_max})
      for (const double es : {soft_lo, soft_hi})
        for (const double er : {rigid_lo, rigid_hi}) {
          const double e = gem_modulus_pa(es, er, phi, pc, t);
          m.modulus_min_pa = std::min(m.modulus_min_pa, e);
          m.modulus_max_pa = std::max(m.modulus_max_pa, e);
        }
  if (law.range_end != 0) m.youngs_modulus_pa = law.range_end < 0 ? m.modulus_min_pa : m.modulus_max_pa;
  // By volume: exact for the density, an estimate for the Poisson ratio and the loss factor.
  const auto mix = [phi](double soft, double rigid) { return (1.0 - phi) * soft + phi * rigid; };
  m.density_kg_m3 = mix(f.soft.density_kg_m3, f.rigid.density_kg_m3);
  m.poisson_ratio = mix(f.soft.poisson_ratio, f.rigid.poisson_ratio);
  m.loss_factor = mix(f.soft.loss_factor, f.rigid.loss_factor);
  return m;
}

double rigid_fraction_at(const VoxelField& f, double s) {
  const auto& p = f.points;
  if (s <= p.front().chord_fraction) return p.front().rigid_fraction;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (s <= p[i].chord_fraction) {
      const double w = (s - p[i - 1].chord_fraction) / (p[i].chord_fraction - p[i - 1].chord_fraction);
      return p[i - 1].rigid_fraction + w * (p[i].rigid_fraction - p[i - 1].rigid_fraction);
    }
  return p.back().rigid_fraction;
}

double rigid_fraction_for_modulus(const VoxelField& f, double modulus_pa, const std::string& field_name) {
  const double soft = f.soft.youngs_modulus_pa, rigid = f.rigid.youngs_modulus_pa;
  if (!(modulus_pa >= soft && modulus_pa <= rigid)) {
    std::ostringstream range;  // four digits: a range for people to read
    range << std::setprecision(4) << soft / 1e6 << " .. " << rigid / 1e6;
    reject_field(
        field_name, modulus_pa / 1e6,
        range.str() + " MPa: the blend of " + f.soft.code + " and " + f.rigid.code + " from phi 0 to 1");
  }
  // The nominal modulus rises monotonically with phi: bisection, to 1e-12 in phi.
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (blend_material(f, mid).youngs_modulus_pa < modulus_pa ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void validate(const VoxelField& f) {
  const auto& p = f.points;
  if (p.size() < 2 || p.size() > 64)
    reject_field("fin.voxel_field.points", static_cast<double>(p.size()),
                 "2 .. 64 points from the root to the tip");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::string field = "fin.voxel_field.points[" + std::to_string(i) + "]";
    check_chord_point(field, i, p.size(), p[i].chord_fraction, i > 0 ? p[i - 1].chord_fraction : 0.0);
    if (!(p[i].rigid_fraction >= 0.0 && p[i].rigid_fraction <= 1.0))
      reject_field(field + ".rigid_fraction", p[i].rigid_fraction,
                   "0 .. 1: the rigid resin's share of the voxels");
  }
  if (!(f.soft.youngs_modulus_pa < f.rigid.youngs_modulus_pa))
    throw InputError("fin.voxel_field.resins: '" + f.soft.code + "' is not softer than '" + f.rigid.code +
                     "' (expected the soft resin first, then the rigid one)");
}

}  // namespace finforge
