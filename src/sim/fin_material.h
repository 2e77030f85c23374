// One fin material: every property the physics reads of it, and the published range it came from.
// A fin holds one, a band holds one, a printable gene's choice is one. Built from a database entry in
// one place (materials/material_database.h, fin_material), or given by value in a design file.
// Box2D v3's b2SurfaceMaterial is the model: one struct used per shape and per segment.
#pragma once

#include <string>

namespace finforge {

struct FinMaterial {
  std::string code;                  // printable material code ("" = a free material, not printed)
  double youngs_modulus_pa = 1.9e9;  // E, Pa; 1 kPa .. 1 TPa (paper's simulated optimum: 1.9 GPa)
  double density_kg_m3 = 1170.0;     // kg/m^3; 100 .. 20000 (PolyJet Vero: 1.17-1.18 g/cm^3)
  double poisson_ratio = 0.0;        // nu, 0 .. 0.49; 0: not known, the plate bends with E
  double loss_factor = 0.0;          // tan delta near the beat frequency, 0 .. 2; 0: not known, the
                                     // fin's damping time holds
  // The database's published range for this code (0, 0: none known, as for a free material). Only the
  // database fills it; a design file never carries it.
  double modulus_min_pa = 0.0;
  double modulus_max_pa = 0.0;
  double density_min_kg_m3 = 0.0;
  double density_max_kg_m3 = 0.0;

  bool has_modulus_range() const { return modulus_max_pa > 0.0; }
};

// The modulus the plate bends with: E / (1 - nu^2) when the Poisson ratio is known, else E.
double plate_modulus(const FinMaterial& material);

// The Kelvin-Voigt retardation time, s: loss_factor / (2 pi f) at the gait's frequency f when the loss
// factor is known, else the fin's own damping time.
double retardation_time_s(const FinMaterial& material, double frequency_hz, double damping_time_s);

// The same material for the physics (E, density, nu, loss factor); the code and range are only names.
bool same_physics(const FinMaterial& a, const FinMaterial& b);

// Where a design reader looks a material code up. The materials database implements it (sim cannot
// depend on materials/): the reader is handed one, never fetches one.
class MaterialCatalogue {
 public:
  virtual ~MaterialCatalogue() = default;
  // The code's material at its nominal values with its ranges; throws InputError naming `field`.
  virtual FinMaterial fin_material(const std::string& code, const std::string& field) const = 0;
};

}  // namespace finforge
