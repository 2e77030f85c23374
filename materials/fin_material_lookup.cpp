// A database entry as a fin's material: the one place the two meet (sim/fin_material.h).
#include "core/error.h"
#include "materials/material_database.h"

namespace finforge {

const PropertyRange* Material::bending_modulus() const {
  // A fin bends: where the sheet measured the grade in bending, that is the modulus it bends with.
  // A rubber-like grade publishes none (its modulus is derived from Shore A), so it keeps Young's.
  if (!modulus_pa) return nullptr;
  return flexural_modulus_pa ? &*flexural_modulus_pa : &*modulus_pa;
}

FinMaterial fin_material(const Material& m) {
  FinMaterial out;
  out.code = m.code;
  out.youngs_modulus_pa = m.nominal_modulus_pa();
  out.density_kg_m3 = m.nominal_density_kg_m3();
  out.poisson_ratio = m.poisson_ratio ? m.poisson_ratio->value : 0.0;
  out.loss_factor = m.loss_factor ? m.loss_factor->value : 0.0;
  if (const PropertyRange* e = m.bending_modulus()) {
    out.modulus_min_pa = e->min;
    out.modulus_max_pa = e->max;
  }
  if (m.density_kg_m3) {
    out.density_min_kg_m3 = m.density_kg_m3->min;
    out.density_max_kg_m3 = m.density_kg_m3->max;
  }
  return out;
}

FinMaterial MaterialDatabase::fin_material(const std::string& code, const std::string& field) const {
  const Material& m = at(code, field);
  if (!m.printable_alone || !m.modulus_pa)
    throw InputError(field + ": '" + m.code + "' does not print on its own (expected a fin material)");
  return finforge::fin_material(m);
}

}  // namespace finforge
