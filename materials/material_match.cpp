#include "materials/material_match.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "optim/optimizer.h"
#include "sim/batch.h"

namespace finforge {
namespace {

std::string mm(double m) {
  std::ostringstream s;
  s.precision(3);
  s << m * 1e3 << " mm";
  return s.str();
}

std::string mpa(double pa) {
  std::ostringstream s;
  s.precision(4);
  s << pa / 1e6 << " MPa";
  return s.str();
}

// One simulation case of a fin made of a material: modulus, thickness.
struct Case {
  double modulus_pa;
  double thickness_m;
};

FinDesign design_for(const FinDesign& design, const Material& material, const Case& c) {
  FinDesign d = with_material(design, material);
  d.fin.material.youngs_modulus_pa = c.modulus_pa;
  d.fin.thickness_m = c.thickness_m;
  return d;
}

double poisson_of(const Material& m) {
  return m.poisson_ratio ? m.poisson_ratio->value : 0.0;
}

std::string factor_text(double log_distance) {
  std::ostringstream s;
  s.precision(3);
  s << std::exp(log_distance);
  return s.str();
}

// Stiffness reach of one material for the design: printed thickness, error against K, and spread.
void add_stiffness_reach(const PrinterProfile& printer, const FinDesign& design, MaterialMatch& m) {
  const Material& mat = *m.material;
  const double target_k = fin_stiffness(design.fin);
  m.matched_thickness_m = stiffness_matched_thickness(design.fin, mat.nominal_modulus_pa(), poisson_of(mat));
  m.printed_thickness_m =
      printable_thickness(printer, *m.matched_thickness_m, design.fin.height_m, m.thickness_warning);
  m.reaches_target_stiffness = m.thickness_warning.empty();
  if (!m.reaches_target_stiffness) {
    FinDef printed = with_material(design, mat).fin;
    printed.thickness_m = m.printed_thickness_m;
    m.stiffness_log_error = std::abs(std::log(fin_stiffness(printed) / target_k));
  }
  const double thin = std::max(1e-5, m.printed_thickness_m + printer.thickness_error_min_m);
  const double thick = m.printed_thickness_m + printer.thickness_error_max_m;
  const PropertyRange& e = *mat.bending_modulus();
  m.stiffness_log_spread = std::log(e.max / e.min) + 3.0 * std::log(thick / thin);
}

// The cases for one material: nominal first, then the modulus range ends (and, robust, the thickness
// error ends and random draws).
std::vector<Case> cases_for(const Material& m, double thickness_m, const PrinterProfile& printer,
                            const MatchOptions& options, std::size_t material_index) {
  const double lo = m.bending_modulus()->min, hi = m.bending_modulus()->max, mid = m.nominal_modulus_pa();
  std::vector<Case> cases{{mid, thickness_m}, {lo, thickness_m}, {hi, thickness_m}};
  if (!options.robust) return cases;
  const double thin = std::max(1e-5, thickness_m + printer.thickness_error_min_m);
  const double thick = thickness_m + printer.thickness_error_max_m;
  for (double e : {lo, mid, hi})
    for (double h : {thin, thick}) cases.push_back({e, h});
  // Each material draws from its own stream, so the draws do not depend on the thread count.
  SeededEngine engine(derive_run_seed(options.seed, static_cast<int>(material_index)));
  for (int i = 0; i < options.samples; ++i) {
    const double e = std::exp(engine.uniform(std::log(lo), std::log(hi)));
    cases.push_back({e, engine.uniform(thin, thick)});
  }
  return cases;
}

bool same_range(const std::optional<PropertyRange>& a, const std::optional<PropertyRange>& b) {
  return a.has_value() == b.has_value() && (!a || (a->min == b->min && a->max == b->max));
}

bool same_value(const std::optional<PropertyValue>& a, const std::optional<PropertyValue>& b) {
  return a.has_value() == b.has_value() && (!a || a->value == b->value);
}

// Every number the simulator and the printer read is the same: the fin cannot tell them apart.
bool same_material(const Material& a, const Material& b, const MaterialDatabase& db) {
  return same_range(a.modulus_pa, b.modulus_pa) && same_range(a.flexural_modulus_pa, b.flexural_modulus_pa) &&
         same_range(a.shore, b.shore) && a.shore_scale == b.shore_scale &&
         same_range(a.density_kg_m3, b.density_kg_m3) && same_value(a.poisson_ratio, b.poisson_ratio) &&
         same_value(a.loss_factor, b.loss_factor) && db.resins_for(a) == db.resins_for(b);
}

}  // namespace

double log_modulus_distance(const Material& material, double target_pa) {
  const PropertyRange& r = *material.bending_modulus();
  if (target_pa < r.min) return std::log(r.min / target_pa);
  if (target_pa > r.max) return std::log(target_pa / r.max);
  return 0.0;
}

double stiffness_matched_thickness(const FinDef& fin, double modulus_pa, double poisson_ratio) {
  const double material_plate =
      poisson_ratio > 0.0 ? modulus_pa / (1.0 - poisson_ratio * poisson_ratio) : modulus_pa;
  return fin.thickness_m * std::cbrt(plate_modulus(fin) / material_plate);
}

FinDesign with_material(FinDesign design, const Material& material) {
  design.fin.material = fin_material(material);
  return design;
}

MatchReport rank_materials(const MaterialDatabase& db, double target_pa) {
  if (!(target_pa > 0) || !std::isfinite(target_pa))
    throw InputError("modulus: " + mpa(target_pa) + " is not positive (expected a modulus > 0)");
  MatchReport report;
  report.target_modulus_pa = target_pa;
  if (db.printable().empty())
    throw InputError("materials: the database has no printable material for the printer's " +
                     db.printer().generation + " resins (expected at least one)");
  for (const Material* m : db.printable()) {
    // A grade the catalogue cannot tell from one already listed (the same ranges, slots filled alike)
    // is the same material under another code: one row, its other codes beside it.
    const auto same = std::find_if(report.matches.begin(), report.matches.end(), [&](const MaterialMatch& x) {
      return same_material(*x.material, *m, db);
    });
    if (same != report.matches.end()) {
      same->same_as.push_back(m->code);
      continue;
    }
    MaterialMatch match;
    match.material = m;
    match.log_distance = log_modulus_distance(*m, target_pa);
    match.contains_target = match.log_distance == 0.0;
    match.resins = db.resins_for(*m);
    report.matches.push_back(match);
  }
  const auto nominal_distance = [&](const MaterialMatch& m) {
    return std::abs(std::log(m.material->nominal_modulus_pa() / target_pa));
  };
  std::stable_sort(report.matches.begin(), report.matches.end(), [&](const auto& a, const auto& b) {
    if (a.log_distance != b.log_distance) return a.log_distance < b.log_distance;
    if (nominal_distance(a) != nominal_distance(b)) return nominal_distance(a) < nominal_distance(b);
    return a.material->code < b.material->code;
  });
  const MaterialMatch& best = report.matches.front();
  if (!best.contains_target) {
    const auto& r = *best.material->bending_modulus();
    report.warning = "no material's range contains " + mpa(target_pa) + "; nearest is " +
                     best.material->code + " (" + mpa(r.min) + " .. " + mpa(r.max) + ", a factor " +
                     factor_text(best.log_distance) + " away): print it at the stiffness-matched thickness";
  }
  return report;
}

double printable_thickness(const PrinterProfile& printer, double wanted_m, double height_m,
                           std::string& warning) {
  warning.clear();
  const double thickest = printer.max_thickness_to_height * height_m;
  if (printer.min_feature_m > thickest)
    throw InputError("fin.height_cm: " + mm(height_m) + " allows plates up to " + mm(thickest) +
                     ", below the printer's minimum feature " + mm(printer.min_feature_m) +
                     " (expected a taller fin: no thickness both prints and bends as a thin plate)");
  if (wanted_m < printer.min_feature_m) {
    warning = "matched thickness " + mm(wanted_m) + " is below the printer's minimum feature " +
              mm(printer.min_feature_m) + ": printed at " + mm(printer.min_feature_m) + " (stiffer)";
    return printer.min_feature_m;
  }
  if (wanted_m > thickest) {
    std::ostringstream ratio;
    ratio << printer.max_thickness_to_height;
    warning = "matched thickness " + mm(wanted_m) + " is above " + ratio.str() + " x the height (" +
              mm(thickest) + "), where the plate stiffness formula fails: printed at " + mm(thickest) +
              " (softer)";
    return thickest;
  }
  return wanted_m;
}

namespace {

// Stiffness first: materials that reach K at a printable thickness, the most robustly reached first; then
// the nearest misses. Keeps a warning only when no material reaches K.
void rank_by_stiffness(const PrinterProfile& printer, const FinDesign& design, MatchReport& report) {
  for (MaterialMatch& m : report.matches) add_stiffness_reach(printer, design, m);
  std::stable_sort(report.matches.begin(), report.matches.end(), [](const auto& a, const auto& b) {
    if (a.stiffness_log_error != b.stiffness_log_error) return a.stiffness_log_error < b.stiffness_log_error;
    if (a.stiffness_log_spread != b.stiffness_log_spread)
      return a.stiffness_log_spread < b.stiffness_log_spread;
    if (a.log_distance != b.log_distance) return a.log_distance < b.log_distance;
    return a.material->code < b.material->code;
  });
  report.ranking = "stiffness reached at a printable thickness, then its spread";
  const MaterialMatch& best = report.matches.front();
  std::ostringstream k;
  k.precision(3);
  k << fin_stiffness(design.fin);
  if (best.reaches_target_stiffness)
    report.warning.clear();
  else
    report.warning = "no printable thickness of any material reaches K = " + k.str() + " N m; nearest is " +
                     best.material->code + " at " + mm(best.printed_thickness_m) + " (K a factor " +
                     factor_text(best.stiffness_log_error) + " off)";
}

void predict_speeds(const MaterialDatabase& db, const FinDesign& design, const MatchOptions& options,
                    MatchReport& report) {
  std::vector<std::vector<Case>> cases(report.matches.size());
  std::vector<FinDesign> designs;
  for (std::size_t i = 0; i < report.matches.size(); ++i) {
    const MaterialMatch& m = report.matches[i];
    // Seeded by the material's place in the database, not in the ranking.
    const std::size_t db_index = static_cast<std::size_t>(m.material - db.materials().data());
    cases[i] = cases_for(*m.material, m.printed_thickness_m, db.printer(), options, db_index);
    for (const Case& c : cases[i]) designs.push_back(design_for(design, *m.material, c));
  }
  const std::vector<SimulationResult> results =
      simulate_all(designs, options.threads, options.interrupt, options.progress);
  std::size_t j = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SpeedRange range;
    range.cases = static_cast<int>(cases[i].size());
    range.thickness_warning = report.matches[i].thickness_warning;
    for (std::size_t c = 0; c < cases[i].size(); ++c, ++j) {
      const SimulationResult& r = results[j];
      const double speed =
          r.valid ? (options.steady_speed ? r.steady_speed_m_s : r.mean_speed_m_s) * 100.0 : 0.0;
      if (c == 0) range.nominal_cm_s = range.min_cm_s = range.max_cm_s = speed;
      range.min_cm_s = std::min(range.min_cm_s, speed);
      range.max_cm_s = std::max(range.max_cm_s, speed);
      range.all_valid = range.all_valid && r.valid;
    }
    report.matches[i].predicted = range;
  }
}

// The thicknesses a fin `height_m` high prints at on a 0.05 mm grid: from the printer's minimum feature
// to 3 mm or the thin-plate limit, whichever is lower.
std::vector<double> thickness_grid(const PrinterProfile& printer, double height_m) {
  constexpr double kStep = 0.05e-3;
  const double thickest = std::min(3e-3, printer.max_thickness_to_height * height_m);
  std::vector<double> out;
  for (long k = std::lround(std::ceil(printer.min_feature_m / kStep - 1e-9)); k * kStep <= thickest + 1e-12;
       ++k)
    out.push_back(static_cast<double>(k) * kStep);
  return out;
}

// Each material's fastest grid thickness by nominal speed: every fourth grid point first (0.2 mm), then
// the points within 0.15 mm of the best of those; ties go to the thickness nearer the design's.
void choose_fastest_thicknesses(const FinDesign& design, const PrinterProfile& printer,
                                const MatchOptions& options, MatchReport& report) {
  const std::vector<double> grid = thickness_grid(printer, design.fin.height_m);
  const std::size_t n = report.matches.size();
  if (grid.empty() || n == 0) return;
  std::vector<std::size_t> best(n, 0);
  std::vector<double> best_speed(n, -1.0);
  std::vector<std::vector<std::size_t>> picks(n);
  const auto run = [&] {
    std::vector<FinDesign> designs;
    for (std::size_t i = 0; i < n; ++i)
      for (const std::size_t k : picks[i])
        designs.push_back(design_for(design, *report.matches[i].material,
                                     {report.matches[i].material->nominal_modulus_pa(), grid[k]}));
    const std::vector<SimulationResult> results =
        simulate_all(designs, options.threads, options.interrupt, options.progress);
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (const std::size_t k : picks[i]) {
        const SimulationResult& r = results[j++];
        const double v = r.valid ? (options.steady_speed ? r.steady_speed_m_s : r.mean_speed_m_s) : 0.0;
        const bool nearer =
            std::abs(grid[k] - design.fin.thickness_m) < std::abs(grid[best[i]] - design.fin.thickness_m);
        if (v > best_speed[i] || (v == best_speed[i] && nearer)) {
          best_speed[i] = v;
          best[i] = k;
        }
      }
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < grid.size(); k += 4) picks[i].push_back(k);
  run();
  for (std::size_t i = 0; i < n; ++i) {
    picks[i].clear();
    for (std::size_t k = best[i] >= 3 ? best[i] - 3 : 0; k <= std::min(grid.size() - 1, best[i] + 3); ++k)
      if (k % 4 != 0) picks[i].push_back(k);
  }
  run();
  for (std::size_t i = 0; i < n; ++i) {
    report.matches[i].printed_thickness_m = grid[best[i]];
    report.matches[i].thickness_warning.clear();  // chosen by speed: no matched thickness was moved
  }
}

}  // namespace

void predict_matches(const MaterialDatabase& db, const FinDesign& design, const MatchOptions& options,
                     MatchReport& report) {
  rank_by_stiffness(db.printer(), design, report);
  if (options.fastest) {
    choose_fastest_thicknesses(design, db.printer(), options, report);
    predict_speeds(db, design, options, report);
    const auto nominal = [](const MaterialMatch& m) { return m.predicted ? m.predicted->nominal_cm_s : 0.0; };
    // Robust: worst cases in 1 % bins (the simulator's agreement with an independent one), so that a
    // worst case a hair better does not cost a tenth of the nominal speed; then the nominal speed.
    const auto worst_bin = [&](const MaterialMatch& m) {
      const double worst = m.predicted ? m.predicted->min_cm_s : 0.0;
      return !options.robust ? 0.0 : worst > 0 ? std::floor(std::log(worst) / std::log(1.01)) : -1e300;
    };
    const auto moved = [&](const MaterialMatch& m) {
      return std::abs(m.printed_thickness_m - design.fin.thickness_m);
    };
    std::stable_sort(report.matches.begin(), report.matches.end(), [&](const auto& a, const auto& b) {
      if (worst_bin(a) != worst_bin(b)) return worst_bin(a) > worst_bin(b);
      if (nominal(a) != nominal(b)) return nominal(a) > nominal(b);
      if (moved(a) != moved(b)) return moved(a) < moved(b);
      return a.material->code < b.material->code;
    });
    report.ranking =
        options.robust
            ? "worst-case predicted speed (1 % bins), then nominal, at the fastest printable thickness"
            : "predicted speed at the fastest printable thickness";
    return;
  }
  predict_speeds(db, design, options, report);
  if (!options.robust) return;
  const auto worst = [](const MaterialMatch& m) { return m.predicted ? m.predicted->min_cm_s : 0.0; };
  std::stable_sort(report.matches.begin(), report.matches.end(), [&](const auto& a, const auto& b) {
    if (worst(a) != worst(b)) return worst(a) > worst(b);
    return a.material->code < b.material->code;
  });
  report.ranking = "worst-case predicted speed";
}

GradeAtThickness fastest_at_design_thickness(const MaterialDatabase& db, const FinDesign& design,
                                             const MatchOptions& options, const MatchReport& report) {
  const double h = design.fin.thickness_m;
  const PrinterProfile& printer = db.printer();
  GradeAtThickness best{nullptr, h, 0.0, ""};
  if (h < printer.min_feature_m) {
    best.why_not = "thinner than the printer's minimum feature, " + mm(printer.min_feature_m);
    return best;
  }
  if (h > printer.max_thickness_to_height * design.fin.height_m) {
    best.why_not = "past the thin-plate limit, " + mm(printer.max_thickness_to_height * design.fin.height_m);
    return best;
  }
  std::vector<FinDesign> designs;
  for (const MaterialMatch& m : report.matches)
    designs.push_back(design_for(design, *m.material, {m.material->nominal_modulus_pa(), h}));
  const std::vector<SimulationResult> results =
      simulate_all(designs, options.threads, options.interrupt, options.progress);
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!results[i].valid) continue;
    const double v = 100.0 * (options.steady_speed ? results[i].steady_speed_m_s : results[i].mean_speed_m_s);
    if (best.material == nullptr || v > best.speed_cm_s)
      best.material = report.matches[i].material, best.speed_cm_s = v;
  }
  if (best.material == nullptr) best.why_not = "no grade simulates at it";
  return best;
}

FinDesign bind_material(const MaterialDatabase& db, const FinDesign& design, const Material& material,
                        bool keep_stiffness) {
  if (!material.printable_alone || !material.modulus_pa)
    throw InputError("material: '" + material.code +
                     "' is not printable on its own (expected a fin material)");
  // A graded fin's bands name their own materials: one bound material would be a label beside them.
  if (is_graded(design.fin))
    throw InputError("material: '" + material.code + "' bound to a fin of " +
                     std::to_string(design.fin.bands.size()) +
                     " bands of its own materials (expected a fin of one material; edit the bands' codes)");
  FinDesign bound = with_material(design, material);
  if (keep_stiffness) {
    const double wanted =
        stiffness_matched_thickness(design.fin, material.nominal_modulus_pa(), poisson_of(material));
    std::string warning;
    printable_thickness(db.printer(), wanted, design.fin.height_m, warning);
    if (!warning.empty())
      throw InputError("--keep-stiffness: " + warning.substr(0, warning.find(':')) +
                       " (expected a printable " +
                       "thickness; choose a stiffer or softer material, or bind without --keep-stiffness)");
    bound.fin.thickness_m = wanted;
  }
  validate(bound);
  return bound;
}

SpeedRange predict_speed_range(const MaterialDatabase& db, const FinDesign& design,
                               const MatchOptions& options) {
  const Material& material = db.at(design.fin.material.code, "fin.material");
  MatchReport report;
  report.target_modulus_pa = design.fin.material.youngs_modulus_pa;
  MaterialMatch match;
  match.material = &material;
  report.matches.push_back(match);
  // Bound to its material, the matched thickness is the design's own.
  predict_matches(db, with_material(design, material), options, report);
  return *report.matches.front().predicted;
}

nlohmann::json match_report_to_json(const MatchReport& report) {
  nlohmann::json j;
  j["target_modulus_mpa"] = report.target_modulus_pa / 1e6;
  if (!report.warning.empty()) j["warning"] = report.warning;
  j["ranking"] = report.ranking;
  j["matches"] = nlohmann::json::array();
  for (const MaterialMatch& m : report.matches) {
    const PropertyRange& e = *m.material->bending_modulus();
    nlohmann::json row{{"code", m.material->code},
                       {"name", m.material->name},
                       {"family", m.material->family},
                       {"e_min_mpa", e.min / 1e6},
                       {"e_max_mpa", e.max / 1e6},
                       {"e_nominal_mpa", m.material->nominal_modulus_pa() / 1e6},
                       {"bending_modulus", m.material->bends_with_flexural_modulus() ? "flexural" : "youngs"},
                       {"provenance", provenance_name(e.provenance)},
                       {"contains_target", m.contains_target},
                       {"log_distance", m.log_distance},
                       {"resins", m.resins}};
    if (!m.same_as.empty()) row["same_as"] = m.same_as;
    if (m.matched_thickness_m) {
      row["matched_thickness_mm"] = *m.matched_thickness_m * 1e3;
      row["printed_thickness_mm"] = m.printed_thickness_m * 1e3;
      if (!m.thickness_warning.empty()) row["thickness_warning"] = m.thickness_warning;
      row["reaches_target_stiffness"] = m.reaches_target_stiffness;
      row["stiffness_log_error"] = m.stiffness_log_error;
      row["stiffness_log_spread"] = m.stiffness_log_spread;
    }
    if (m.predicted)
      row["predicted_speed_cm_s"] = {{"min", m.predicted->min_cm_s},
                                     {"nominal", m.predicted->nominal_cm_s},
                                     {"max", m.predicted->max_cm_s},
                                     {"cases", m.predicted->cases},
                                     {"all_valid", m.predicted->all_valid}};
    j["matches"].push_back(row);
  }
  return j;
}

}  // namespace finforge
