#include "materials/speed_interval.h"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <functional>
#include <string>

#include "sim/batch.h"
#include "sim/calibration.h"

namespace finforge {
namespace {

double steady_cm_s(const SimulationResult& r) {
  return r.valid ? r.steady_speed_m_s * 100.0 : 0.0;
}

// The variants one design needs, in order: nominal; each coefficient at -h, +h; each modulus source at
// its low, high end; thickness at the printer's error min, max. The modulus sources (each an
// independent uniform spread):
//   - a fin of one bound material: its database range (as before bands and voxels existed);
//   - a banded fin: each material code with a range, every band of that code moved together (one
//     print of one grade is one draw of its modulus);
//   - a voxel-graded fin: the soft and the rigid resin's ranges, the blend's percolation threshold and
//     its exponent over their ranges (sim/voxel_field.h), each alone.
struct Plan {
  std::size_t coefficients = 0;
  std::vector<double> coefficient_log_spans;  // log(high / low) of each coefficient's pair
  std::vector<std::string> modulus_sources;   // names, in the variants' order
  bool thickness = false;
  std::size_t size() const { return 1 + 2 * coefficients + 2 * modulus_sources.size() + (thickness ? 2 : 0); }
};

void add_pair(std::vector<FinDesign>& out, const FinDesign& d,
              const std::function<void(FinDesign&, bool)>& at) {
  for (const bool high : {false, true}) {
    FinDesign v = d;
    at(v, high);
    out.push_back(v);
  }
}

// The voxel blend's four sources; a resin without a published range has none.
void voxel_sources(const FinDesign& d, Plan& p, std::vector<FinDesign>& out) {
  const VoxelField& f = d.fin.voxel_field;
  for (const bool rigid : {false, true}) {
    const FinMaterial& resin = rigid ? f.rigid : f.soft;
    if (!resin.has_modulus_range() || !(resin.modulus_max_pa > resin.modulus_min_pa)) continue;
    p.modulus_sources.push_back(resin.code);
    add_pair(out, d, [rigid](FinDesign& v, bool high) {
      FinMaterial& r = rigid ? v.fin.voxel_field.rigid : v.fin.voxel_field.soft;
      r.youngs_modulus_pa = high ? r.modulus_max_pa : r.modulus_min_pa;
    });
  }
  p.modulus_sources.push_back("blend percolation threshold");
  add_pair(out, d, [](FinDesign& v, bool high) {
    BlendLaw& law = v.fin.voxel_field.law;
    law.percolation_threshold = high ? law.percolation_max : law.percolation_min;
  });
  p.modulus_sources.push_back("blend exponent");
  add_pair(out, d, [](FinDesign& v, bool high) {
    BlendLaw& law = v.fin.voxel_field.law;
    law.exponent = high ? law.exponent_max : law.exponent_min;
  });
}

// A banded fin's codes with a range, each once, in the order of the bands.
void band_sources(const FinDesign& d, Plan& p, std::vector<FinDesign>& out) {
  for (const FinBand& b : d.fin.bands) {
    const FinMaterial& m = b.material;
    if (m.code.empty() || !(m.modulus_max_pa > m.modulus_min_pa)) continue;
    if (std::find(p.modulus_sources.begin(), p.modulus_sources.end(), m.code) != p.modulus_sources.end())
      continue;
    p.modulus_sources.push_back(m.code);
    add_pair(out, d, [&m](FinDesign& v, bool high) {
      for (FinBand& vb : v.fin.bands)
        if (vb.material.code == m.code)
          vb.material.youngs_modulus_pa = high ? m.modulus_max_pa : m.modulus_min_pa;
    });
  }
}

Plan variants(const MaterialDatabase& db, const FinDesign& d, std::vector<FinDesign>& out) {
  Plan p;
  out.push_back(d);
  if (d.calibration) {
    p.coefficients = d.calibration->coefficients.size();
    for (const std::string& key : d.calibration->coefficients) {
      // A coefficient fitted near its range's end gets a one-sided difference there, not a design the
      // simulator refuses (a fin force scale of 9.8 and +5 % is past the range's 10).
      double span = 0.0;
      for (const double sign : {-1.0, 1.0}) {
        FinDesign v = d;
        const double stepped = coefficient(d, key) * std::exp(sign * kCoefficientLogStep);
        if (coefficient_in_range(key, stepped)) {
          set_coefficient(v, key, stepped);
          span += kCoefficientLogStep;
        }
        out.push_back(v);
      }
      p.coefficient_log_spans.push_back(span);
    }
  }
  if (!d.fin.voxel_field.empty()) {
    voxel_sources(d, p, out);
  } else if (!d.fin.bands.empty()) {
    band_sources(d, p, out);
  } else if (const Material* m = d.fin.material.code.empty() ? nullptr : db.find(d.fin.material.code);
             m != nullptr && m->bending_modulus() && m->bending_modulus()->max > m->bending_modulus()->min) {
    p.modulus_sources.push_back(d.fin.material.code);
    add_pair(out, d, [m](FinDesign& v, bool high) {
      v.fin.material.youngs_modulus_pa = high ? m->bending_modulus()->max : m->bending_modulus()->min;
    });
  }
  if (printed_from_database(db, d)) {
    p.thickness = true;
    for (const double err : {db.printer().thickness_error_min_m, db.printer().thickness_error_max_m}) {
      FinDesign v = d;
      v.fin.thickness_m = std::max(1e-5, d.fin.thickness_m + err);
      if (v.fin.tip_thickness_m > 0) v.fin.tip_thickness_m = std::max(1e-5, v.fin.tip_thickness_m + err);
      out.push_back(v);
    }
  }
  return p;
}

// A uniform spread of an input over [a, b] moves the speed over the range of its three values; that
// range's uniform sd.
double uniform_sd(double a, double nominal, double b) {
  return (std::max({a, nominal, b}) - std::min({a, nominal, b})) / std::sqrt(12.0);
}

SpeedInterval reduce(const FinDesign& d, const Plan& p, std::span<const SimulationResult> r) {
  SpeedInterval s;
  s.simulations = static_cast<int>(p.size());
  s.per_source = !d.fin.voxel_field.empty() || !d.fin.bands.empty();
  for (const auto& x : r) s.valid = s.valid && x.valid;
  s.nominal_cm_s = steady_cm_s(r[0]);
  std::size_t k = 1;
  double var = 0.0;
  if (p.coefficients > 0) {
    const CalibrationDef& c = *d.calibration;
    for (std::size_t j = 0; j < p.coefficients; ++j, k += 2)
      s.gradient_cm_s.push_back((steady_cm_s(r[k + 1]) - steady_cm_s(r[k])) / p.coefficient_log_spans[j]);
    for (std::size_t i = 0; i < p.coefficients; ++i)
      for (std::size_t j = 0; j < p.coefficients; ++j)
        var += s.gradient_cm_s[i] * c.log_covariance[i * p.coefficients + j] * s.gradient_cm_s[j];
    s.coefficients_sd_cm_s = std::sqrt(std::max(0.0, var));
    s.model_gap_sd_cm_s = c.model_gap_fraction * std::abs(s.nominal_cm_s);
    s.quantile = two_sided_95_quantile(c.residual_dof);
  }
  double modulus_var = 0.0;
  for (const std::string& name : p.modulus_sources) {
    const double sd = uniform_sd(steady_cm_s(r[k]), s.nominal_cm_s, steady_cm_s(r[k + 1]));
    if (s.per_source) s.modulus_sources_sd_cm_s.emplace_back(name, sd);
    modulus_var += sd * sd;
    s.modulus_sd_cm_s = sd;  // one source: its sd exactly
    k += 2;
  }
  if (p.modulus_sources.size() > 1) s.modulus_sd_cm_s = std::sqrt(modulus_var);
  if (p.thickness) s.thickness_sd_cm_s = uniform_sd(steady_cm_s(r[k]), s.nominal_cm_s, steady_cm_s(r[k + 1]));
  s.sd_cm_s =
      std::sqrt(s.coefficients_sd_cm_s * s.coefficients_sd_cm_s + s.modulus_sd_cm_s * s.modulus_sd_cm_s +
                s.thickness_sd_cm_s * s.thickness_sd_cm_s + s.model_gap_sd_cm_s * s.model_gap_sd_cm_s);
  // The t quantile is for what the calibration estimated (coefficients, gap); the print's modulus and
  // thickness spreads are known, so they take the normal's.
  const double z = two_sided_95_quantile(0);
  const double half = std::sqrt(
      s.quantile * s.quantile *
          (s.coefficients_sd_cm_s * s.coefficients_sd_cm_s + s.model_gap_sd_cm_s * s.model_gap_sd_cm_s) +
      z * z * (s.modulus_sd_cm_s * s.modulus_sd_cm_s + s.thickness_sd_cm_s * s.thickness_sd_cm_s));
  s.low_cm_s = s.nominal_cm_s - half;
  s.high_cm_s = s.nominal_cm_s + half;
  return s;
}

}  // namespace

namespace {

nlohmann::json speed_interval_fields(const SpeedInterval& s) {
  return {{"nominal", s.nominal_cm_s},
          {"low", s.low_cm_s},
          {"high", s.high_cm_s},
          {"sd", s.sd_cm_s},
          {"sd_coefficients", s.coefficients_sd_cm_s},
          {"sd_modulus", s.modulus_sd_cm_s},
          {"sd_thickness", s.thickness_sd_cm_s},
          {"sd_model_gap", s.model_gap_sd_cm_s},
          {"quantile", s.quantile},
          {"valid", s.valid},
          {"simulations", s.simulations}};
}

}  // namespace

bool printed_from_database(const MaterialDatabase& db, const FinDesign& d) {
  if (!d.fin.voxel_field.empty()) return true;  // its resins are the database's (validated on reading)
  for (const FinBand& b : d.fin.bands)
    if (!b.material.code.empty() && db.find(b.material.code) != nullptr) return true;
  return !d.fin.material.code.empty() && db.find(d.fin.material.code) != nullptr;
}

nlohmann::json speed_interval_to_json(const SpeedInterval& s) {
  nlohmann::json j = speed_interval_fields(s);
  if (s.per_source) {
    j["sd_modulus_sources"] = nlohmann::json::object();
    for (const auto& [name, sd] : s.modulus_sources_sd_cm_s) j["sd_modulus_sources"][name] = sd;
  }
  return j;
}

double two_sided_95_quantile(int dof) {
  if (dof <= 0) return boost::math::quantile(boost::math::normal_distribution<double>(), 0.975);
  return boost::math::quantile(boost::math::students_t_distribution<double>(dof), 0.975);
}

std::vector<SpeedInterval> predict_speed_intervals(const MaterialDatabase& db,
                                                   std::span<const FinDesign> designs, ThreadPool& pool,
                                                   const std::function<void()>* interrupt,
                                                   const BatchProgress* progress) {
  std::vector<FinDesign> all;
  std::vector<Plan> plans;
  for (const FinDesign& d : designs) plans.push_back(variants(db, d, all));
  const std::vector<SimulationResult> results = simulate_all(all, pool, interrupt, progress);
  std::vector<SpeedInterval> out;
  std::size_t at = 0;
  for (std::size_t i = 0; i < designs.size(); ++i) {
    out.push_back(reduce(designs[i], plans[i], std::span(results).subspan(at, plans[i].size())));
    at += plans[i].size();
  }
  return out;
}

SpeedInterval predict_speed_interval(const MaterialDatabase& db, const FinDesign& design) {
  std::vector<FinDesign> all;
  const Plan p = variants(db, design, all);
  std::vector<SimulationResult> results;
  for (const FinDesign& d : all) results.push_back(simulate(make_model(d)));
  return reduce(design, p, results);
}

SpeedInterval predict_speed_interval(const MaterialDatabase& db, const FinDesign& design, ThreadPool& pool) {
  return predict_speed_intervals(db, std::span(&design, 1), pool).front();
}

}  // namespace finforge
