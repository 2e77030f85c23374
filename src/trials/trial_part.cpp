#include "trials/trial_part.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include "core/error.h"
#include "sim/batch.h"
#include "sim/design_fields.h"
#include "sim/design_io.h"

namespace finforge {
namespace {

std::string num(double v, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

PartBand band_of(const MaterialDatabase& db, const FinMaterial& m, double from, double to) {
  PartBand b{m.code, "", from, to, m.modulus_min_pa, m.modulus_max_pa};
  if (const Material* found = m.code.empty() ? nullptr : db.find(m.code)) {
    b.name = found->name;
    if (const PropertyRange* e = found->bending_modulus(); e && !b.modulus_max_pa)
      b.modulus_min_pa = e->min, b.modulus_max_pa = e->max;
  }
  return b;
}

// Every material of the design at the same end of its range (`side` -1: the least modulus, +1: the
// greatest, 0: as designed), its thickness moved by `error_m` at root and tip.
FinDesign varied(const FinDesign& design, int side, double error_m) {
  FinDesign d = design;
  const auto move = [side](FinMaterial& m) {
    if (side != 0 && m.has_modulus_range())
      m.youngs_modulus_pa = side < 0 ? m.modulus_min_pa : m.modulus_max_pa;
  };
  move(d.fin.material);
  for (FinBand& b : d.fin.bands) move(b.material);
  d.fin.voxel_field.law.range_end = side;  // a voxel blend: every chord position at its range's end
  d.fin.thickness_m = std::max(1e-5, d.fin.thickness_m + error_m);
  if (d.fin.tip_thickness_m > 0) d.fin.tip_thickness_m = std::max(1e-5, d.fin.tip_thickness_m + error_m);
  return d;
}

}  // namespace

PartDescription describe_part(const MaterialDatabase& db, const FinDesign& design) {
  const FinDef& f = design.fin;
  PartDescription p;
  double from = 0.0;
  for (const FinBand& b : f.bands) {
    p.bands.push_back(band_of(db, b.material, from, b.end_fraction));
    from = b.end_fraction;
  }
  if (!f.voxel_field.empty()) {
    const VoxelField& v = f.voxel_field;
    p.voxels = v.soft.code + " + " + v.rigid.code + " voxels, rigid fraction";
    for (std::size_t i = 0; i < v.points.size(); ++i)
      p.voxels += (i ? ", " : " ") + num(v.points[i].rigid_fraction) + " at " +
                  num(100 * v.points[i].chord_fraction) + " %";
  } else if (p.bands.empty()) {
    p.bands.push_back(band_of(db, f.material, 0.0, 1.0));
  }
  p.length_m = f.length_m;
  p.root_span_m = span_at(f, 0.0);
  p.tip_span_m = span_at(f, 1.0);
  p.widest_span_m = std::max(p.root_span_m, p.tip_span_m);
  for (const SpanPoint& s : f.span_profile) p.widest_span_m = std::max(p.widest_span_m, s.span_m);
  p.root_thickness_m = thickness_at(f, 0.0);
  p.tip_thickness_m = thickness_at(f, 1.0);
  // The resins as this printer fills each slot (a loaded one where the slot allows it).
  std::set<std::string> resins;
  for (const FinMaterial* r : {&f.voxel_field.soft, &f.voxel_field.rigid})
    if (!f.voxel_field.empty() && !r->code.empty()) resins.insert(r->code);
  for (const PartBand& b : p.bands)
    if (const Material* m = b.code.empty() ? nullptr : db.find(b.code))
      for (const std::string& r : db.resins_for(*m)) resins.insert(r);
  p.resins.assign(resins.begin(), resins.end());
  return p;
}

std::string part_text(const PartDescription& p) {
  std::ostringstream o;
  o << p.voxels;
  for (std::size_t i = 0; i < p.bands.size(); ++i) {
    const PartBand& b = p.bands[i];
    o << (i ? ", " : "") << (b.code.empty() ? std::string("free material") : b.code);
    if (p.bands.size() > 1) o << ' ' << num(100 * b.from) << "-" << num(100 * b.to) << " %";
  }
  o << "; " << num(p.length_m * 100) << " x " << num(p.root_span_m * 100);
  if (p.tip_span_m != p.root_span_m || p.widest_span_m != p.root_span_m)
    o << " -> " << num(p.tip_span_m * 100);
  o << " cm; " << num(p.root_thickness_m * 1e3);
  if (p.tip_thickness_m != p.root_thickness_m) o << " -> " << num(p.tip_thickness_m * 1e3);
  o << " mm";
  return o.str();
}

std::string gait_text(const GaitDef& g) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  std::string s = num(g.frequency_hz) + " Hz +-" + num(g.amplitude_rad * kDeg) + " deg";
  if (g.bias_rad != 0.0) s += ", bias " + num(g.bias_rad * kDeg) + " deg";
  return s;
}

namespace {

// Equal trees, numbers to 1e-9 relative: a design read back from a file may differ in the last digits
// (15 deg written as 14.999999999997168 by an older writer), and that is the same fin.
bool close_json(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::abs(x - y) <= 1e-9 * std::max(std::abs(x), std::abs(y));
  }
  if (a.type() != b.type() || a.size() != b.size()) return false;
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it)
      if (!b.contains(it.key()) || !close_json(it.value(), b.at(it.key()))) return false;
    return true;
  }
  if (a.is_array()) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!close_json(a[i], b[i])) return false;
    return true;
  }
  return a == b;
}

}  // namespace

bool same_trial(const FinDesign& a, const FinDesign& b) {
  const auto as_swum = [](FinDesign d) {
    const FinDesign nominal;
    for (const DesignField& f : design_fields())
      if ((f.flags & kFieldCalibratable) != 0 && f.value != nullptr) f.value(d) = f.get(nominal);
    d.description.clear();
    d.calibration.reset();
    d.simulation = nominal.simulation;
    d.fin.segments = nominal.fin.segments;
    return design_to_json(d);
  };
  return close_json(as_swum(a), as_swum(b));
}

PartSpeedRange part_speed_range(const MaterialDatabase& db, const FinDesign& design, int threads,
                                const std::function<void()>* interrupt) {
  const PrinterProfile& printer = db.printer();
  std::vector<FinDesign> cases;
  for (const double error : {0.0, printer.thickness_error_min_m, printer.thickness_error_max_m})
    for (const int side : {0, -1, 1}) cases.push_back(varied(design, side, error));
  const std::vector<SimulationResult> results = simulate_all(cases, threads, interrupt);
  PartSpeedRange r;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const double speed = results[i].valid ? results[i].steady_speed_m_s * 100.0 : 0.0;
    if (i == 0) r.nominal_cm_s = r.min_cm_s = r.max_cm_s = speed;
    r.min_cm_s = std::min(r.min_cm_s, speed);
    r.max_cm_s = std::max(r.max_cm_s, speed);
    r.all_valid = r.all_valid && results[i].valid;
  }
  return r;
}

double tank_needed_m(const TrialPlanDef& def, const PlannedFin& fin) {
  return def.settle_s * std::max(fin.predicted_max_cm_s, fin.predicted_cm_s) / 100.0 + def.distance_m +
         fin.design.body.length_m;
}

void check_tank(const TrialPlan& plan) {
  const TrialPlanDef& d = plan.def;
  if (!(d.tank_length_m > 0)) return;
  for (const PlannedFin& f : plan.fins) {
    const double needed = tank_needed_m(d, f);
    if (needed <= d.tank_length_m) continue;
    const double v = std::max(f.predicted_max_cm_s, f.predicted_cm_s) / 100.0;
    const double body = f.design.body.length_m;
    std::string fixes;
    if (const double settle = (d.tank_length_m - d.distance_m - body) / v; settle > 0)
      fixes += ", or --settle " + num(std::floor(settle * 10) / 10) + "s";
    if (const double distance = d.tank_length_m - d.settle_s * v - body; distance > 0)
      fixes += ", or --distance " + num(std::floor(distance * 100) / 100) + "m";
    throw InputError("--tank-length: " + num(d.tank_length_m) + " m is shorter than fin " + f.id +
                     " needs: " + num(needed) + " m (" + num(d.settle_s) + " s of settling at up to " +
                     num(v * 100) + " cm/s, the timed " + num(d.distance_m) + " m and the body's " +
                     num(body * 100) + " cm; expected a tank of " + num(needed) + " m" + fixes + ")");
  }
}

}  // namespace finforge
