#include "sim/fin_shape.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <sstream>

#include "core/error.h"

namespace finforge {
namespace {

[[noreturn]] void reject(const std::string& field, double value, const std::string& expected) {
  std::ostringstream msg;
  msg << field << ": " << value << " is out of range (expected " << expected << ")";
  throw InputError(msg.str());
}

// Two bands of the same material (the properties the physics reads; the code is only a name).
bool same_material(const FinBand& a, const FinBand& b) {
  return a.youngs_modulus_pa == b.youngs_modulus_pa && a.density_kg_m3 == b.density_kg_m3 &&
         a.poisson_ratio == b.poisson_ratio && a.loss_factor == b.loss_factor;
}

// Every chord fraction where d, h or the material may change slope or value, within [a, b].
std::vector<double> breakpoints(const FinDef& fin, double a, double b) {
  std::vector<double> out = {a, b};
  for (const auto& p : fin.span_profile)
    if (p.chord_fraction > a && p.chord_fraction < b) out.push_back(p.chord_fraction);
  // A boundary between two bands of the same material changes nothing: no cut, so that such a fin
  // integrates exactly as its one-band equivalent.
  for (std::size_t i = 0; i + 1 < fin.bands.size(); ++i) {
    const FinBand &here = fin.bands[i], &next = fin.bands[i + 1];
    if (!same_material(here, next) && here.end_fraction > a && here.end_fraction < b)
      out.push_back(here.end_fraction);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The integral over chord fractions [a, b] of f(s) ds_fraction: 5-point Gauss-Legendre on each smooth
// piece, split four times (exact for the polynomials of masses and inertias; 1 / (d h^3) to ~1e-9).
double integrate(const FinDef& fin, double a, double b, const std::function<double(double)>& f) {
  static constexpr std::array<double, 5> x = {0.0, -0.5384693101056831, 0.5384693101056831,
                                              -0.9061798459386640, 0.9061798459386640};
  static constexpr std::array<double, 5> w = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                              0.2369268850561891, 0.2369268850561891};
  const std::vector<double> cuts = breakpoints(fin, a, b);
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    constexpr int kSplit = 4;
    const double width = (cuts[k + 1] - cuts[k]) / kSplit;
    for (int part = 0; part < kSplit; ++part) {
      const double mid = cuts[k] + (part + 0.5) * width;
      for (std::size_t q = 0; q < x.size(); ++q) total += 0.5 * width * w[q] * f(mid + 0.5 * width * x[q]);
    }
  }
  return total;
}

double band_plate_modulus(const FinBand& b) {
  return b.poisson_ratio > 0.0 ? b.youngs_modulus_pa / (1.0 - b.poisson_ratio * b.poisson_ratio)
                               : b.youngs_modulus_pa;
}

double retardation_time_at(const FinDesign& d, double chord_fraction) {
  const FinBand b = band_at(d.fin, chord_fraction);
  return b.loss_factor > 0.0 ? b.loss_factor / (2.0 * std::numbers::pi * d.gait.frequency_hz)
                             : d.fin.damping_time_s;
}

// The scalar formulas of the paper's rectangle (the simulator's results before shaped fins).
FinChain uniform_chain(const FinDesign& d) {
  const FinDef& fin = d.fin;
  const int n = fin.segments;
  const double ls = fin.length_m / n;
  const double plate = fin_mass(fin) / n;
  const double m = added_mass_per_length(fin, d.water);
  const double added = m * ls;
  FinChain c;
  c.plate_mass_kg.assign(n, plate);
  c.added_mass_kg.assign(n, added);
  c.yaw_inertia_kg_m2.assign(n, plate * (ls * ls + fin.thickness_m * fin.thickness_m) / 12.0);
  c.added_inertia_kg_m2.assign(n, added * ls * ls / 12.0);
  const double k = joint_stiffness(fin);
  c.joint_stiffness_n_m.assign(std::max(0, n - 1), k);
  c.joint_damping_n_m_s.assign(std::max(0, n - 1), retardation_time_s(d) * k);
  c.tip_added_mass_per_length = m;
  return c;
}

}  // namespace

double span_at(const FinDef& fin, double s) {
  const auto& p = fin.span_profile;
  if (p.empty()) return fin.height_m;
  if (s <= p.front().chord_fraction) return p.front().span_m;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (s <= p[i].chord_fraction) {
      const double t = (s - p[i - 1].chord_fraction) / (p[i].chord_fraction - p[i - 1].chord_fraction);
      return p[i - 1].span_m + t * (p[i].span_m - p[i - 1].span_m);
    }
  return p.back().span_m;
}

double thickness_at(const FinDef& fin, double s) {
  return fin.tip_thickness_m > 0.0 ? fin.thickness_m + s * (fin.tip_thickness_m - fin.thickness_m)
                                   : fin.thickness_m;
}

FinBand band_at(const FinDef& fin, double s) {
  for (const auto& b : fin.bands)
    if (s <= b.end_fraction) return b;
  if (!fin.bands.empty()) return fin.bands.back();
  return {
      1.0, fin.youngs_modulus_pa, fin.density_kg_m3, fin.poisson_ratio, fin.loss_factor, fin.material_code};
}

double trailing_edge_span(const FinDef& fin) {
  return span_at(fin, 1.0);
}

bool is_shaped(const FinDef& fin) {
  return !fin.span_profile.empty() || fin.tip_thickness_m > 0.0 || !fin.bands.empty();
}

bool is_uniform(const FinDef& fin) {
  for (const auto& p : fin.span_profile)
    if (p.span_m != fin.span_profile.front().span_m) return false;
  if (fin.tip_thickness_m > 0.0 && fin.tip_thickness_m != fin.thickness_m) return false;
  for (const auto& b : fin.bands) {
    const FinBand& first = fin.bands.front();
    if (!same_material(b, first)) return false;
  }
  return true;
}

FinDef uniform_equivalent(const FinDef& fin) {
  FinDef out = fin;
  if (!fin.span_profile.empty()) out.height_m = fin.span_profile.front().span_m;
  if (!fin.bands.empty()) {
    const FinBand& b = fin.bands.front();
    out.youngs_modulus_pa = b.youngs_modulus_pa;
    out.density_kg_m3 = b.density_kg_m3;
    out.poisson_ratio = b.poisson_ratio;
    out.loss_factor = b.loss_factor;
    out.material_code = b.material_code;
  }
  out.span_profile.clear();
  out.bands.clear();
  out.tip_thickness_m = 0.0;
  return out;
}

double shaped_fin_stiffness(const FinDef& fin) {
  const double compliance = integrate(fin, 0.0, 1.0, [&](double s) {
    const double h = thickness_at(fin, s);
    return fin.length_m * 12.0 / (band_plate_modulus(band_at(fin, s)) * span_at(fin, s) * h * h * h);
  });
  return 1.0 / compliance;
}

double shaped_fin_mass(const FinDef& fin) {
  return integrate(fin, 0.0, 1.0, [&](double s) {
    return band_at(fin, s).density_kg_m3 * span_at(fin, s) * thickness_at(fin, s) * fin.length_m;
  });
}

FinChain fin_chain(const FinDesign& d) {
  if (is_uniform(d.fin)) {
    FinDesign equivalent = d;
    equivalent.fin = uniform_equivalent(d.fin);
    return uniform_chain(equivalent);
  }
  const FinDef& fin = d.fin;
  const int n = fin.segments;
  const double L = fin.length_m;
  const double m_coeff = d.water.fin_added_mass_coefficient * 0.25 * std::numbers::pi * d.water.density_kg_m3;
  FinChain c;
  for (int i = 0; i < n; ++i) {
    const double a = static_cast<double>(i) / n, b = static_cast<double>(i + 1) / n, centre = 0.5 * (a + b);
    const auto rho_dh = [&](double s) {
      return band_at(fin, s).density_kg_m3 * span_at(fin, s) * thickness_at(fin, s);
    };
    const auto m = [&](double s) { return m_coeff * span_at(fin, s) * span_at(fin, s); };
    const auto arm2 = [&](double s) { return (s - centre) * L * (s - centre) * L; };
    c.plate_mass_kg.push_back(integrate(fin, a, b, [&](double s) { return rho_dh(s) * L; }));
    c.added_mass_kg.push_back(integrate(fin, a, b, [&](double s) { return m(s) * L; }));
    c.yaw_inertia_kg_m2.push_back(integrate(fin, a, b, [&](double s) {
      const double h = thickness_at(fin, s);
      return rho_dh(s) * (arm2(s) + h * h / 12.0) * L;
    }));
    c.added_inertia_kg_m2.push_back(integrate(fin, a, b, [&](double s) { return m(s) * arm2(s) * L; }));
  }
  // Joint j stands for the bending of the j-th of N - 1 equal shares of the chord, in series.
  for (int j = 1; j < n; ++j) {
    const double a = static_cast<double>(j - 1) / (n - 1), b = static_cast<double>(j) / (n - 1);
    const double compliance = integrate(fin, a, b, [&](double s) {
      const double h = thickness_at(fin, s);
      return L * 12.0 / (band_plate_modulus(band_at(fin, s)) * span_at(fin, s) * h * h * h);
    });
    c.joint_stiffness_n_m.push_back(1.0 / compliance);
    c.joint_damping_n_m_s.push_back(retardation_time_at(d, static_cast<double>(j) / n) / compliance);
  }
  const double tip_span = trailing_edge_span(fin);
  c.tip_added_mass_per_length = m_coeff * tip_span * tip_span;
  return c;
}

void validate_fin_shape(const FinDef& fin) {
  const auto& p = fin.span_profile;
  if (!p.empty() && (p.size() < 2 || p.size() > 8))
    reject("fin.span_profile", static_cast<double>(p.size()), "2 .. 8 points, or none for a rectangle");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::string field = "fin.span_profile[" + std::to_string(i) + "]";
    const double expected_end = i == 0 ? 0.0 : 1.0;
    if ((i == 0 || i + 1 == p.size()) && p[i].chord_fraction != expected_end)
      reject(field + ".chord_fraction", p[i].chord_fraction,
             i == 0 ? "0 at the root" : "1 at the trailing edge");
    if (i > 0 && !(p[i].chord_fraction > p[i - 1].chord_fraction))
      reject(field + ".chord_fraction", p[i].chord_fraction,
             "> the previous point's " + std::to_string(p[i - 1].chord_fraction) +
                 " (a monotone chord coordinate)");
    const double cm = p[i].span_m * 100.0;
    if (!(std::isfinite(cm) && cm >= 0.2 && cm <= 50.0)) reject(field + ".span_cm", cm, "0.2 .. 50 cm");
  }
  if (fin.tip_thickness_m != 0.0) {
    const double mm = fin.tip_thickness_m * 1000.0;
    if (!(std::isfinite(mm) && mm >= 0.001 && mm <= 50.0))
      reject("fin.tip_thickness_mm", mm, "0.001 .. 50 mm, or 0 for none");
  }
  const auto& bands = fin.bands;
  if (bands.size() > 8) reject("fin.bands", static_cast<double>(bands.size()), "1 .. 8 bands");
  for (std::size_t i = 0; i < bands.size(); ++i) {
    const std::string field = "fin.bands[" + std::to_string(i) + "]";
    const FinBand& b = bands[i];
    const double previous = i == 0 ? 0.0 : bands[i - 1].end_fraction;
    if (!(b.end_fraction > previous && b.end_fraction <= 1.0))
      reject(field + ".end_fraction", b.end_fraction, "> " + std::to_string(previous) + " and <= 1");
    if (i + 1 == bands.size() && b.end_fraction != 1.0)
      reject(field + ".end_fraction", b.end_fraction, "1: the last band ends at the trailing edge");
    const double gpa = b.youngs_modulus_pa * 1e-9;
    if (!(std::isfinite(gpa) && gpa >= 1e-6 && gpa <= 1000.0))
      reject(field + ".youngs_modulus_gpa", gpa, "1e-06 .. 1000 GPa");
    if (!(b.density_kg_m3 >= 100.0 && b.density_kg_m3 <= 20000.0))
      reject(field + ".density_kg_m3", b.density_kg_m3, "100 .. 20000 kg/m^3");
    if (!(b.poisson_ratio >= 0.0 && b.poisson_ratio <= 0.49))
      reject(field + ".poisson_ratio", b.poisson_ratio, "0 .. 0.49");
    if (!(b.loss_factor >= 0.0 && b.loss_factor <= 2.0))
      reject(field + ".loss_factor", b.loss_factor, "0 .. 2");
  }
}

}  // namespace finforge
