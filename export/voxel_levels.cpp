#include "export/voxel_levels.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "core/error.h"
#include "export/mesh_files.h"
#include "sim/design_io.h"
#include "sim/voxel_field.h"

namespace finforge {
namespace {

// The level phi rounds to on a grid of `step`, kept inside [0, 1].
double level_of(double phi, double step) {
  return std::clamp(std::round(phi / step) * step, 0.0, 1.0);
}

// The chord fractions where phi crosses a level's midpoint, on each linear piece of the field, and the
// field's ends: between two neighbours the level is one.
std::vector<double> level_breaks(const VoxelField& field, double step) {
  std::vector<double> breaks{0.0, 1.0};
  for (std::size_t k = 1; k < field.points.size(); ++k) {
    const FieldPoint &a = field.points[k - 1], &b = field.points[k];
    const double lo = std::min(a.rigid_fraction, b.rigid_fraction);
    const double hi = std::max(a.rigid_fraction, b.rigid_fraction);
    for (double mid = (std::floor(lo / step) + 0.5) * step; mid < hi; mid += step)
      if (mid > lo)
        breaks.push_back(a.chord_fraction + (mid - a.rigid_fraction) / (b.rigid_fraction - a.rigid_fraction) *
                                                (b.chord_fraction - a.chord_fraction));
  }
  std::sort(breaks.begin(), breaks.end());
  return breaks;
}

// Bands of one level each, merged where neighbours round alike; their phi in `fractions`.
std::vector<FinBand> level_bands(const VoxelField& field, double step, std::vector<double>& fractions) {
  const std::vector<double> breaks = level_breaks(field, step);
  std::vector<FinBand> bands;
  fractions.clear();
  for (std::size_t k = 1; k < breaks.size(); ++k) {
    if (breaks[k] - breaks[k - 1] < 1e-12) continue;
    const double phi = level_of(rigid_fraction_at(field, 0.5 * (breaks[k - 1] + breaks[k])), step);
    if (!fractions.empty() && fractions.back() == phi) {
      bands.back().end_fraction = breaks[k];
      continue;
    }
    FinMaterial m = blend_material(field, phi);
    m.code = level_name(field, phi);
    bands.push_back({breaks[k], m});
    fractions.push_back(phi);
  }
  bands.back().end_fraction = 1.0;
  return bands;
}

}  // namespace

std::string level_name(const VoxelField& field, double phi) {
  std::ostringstream s;
  s << field.soft.code << "+" << field.rigid.code << " " << std::lround(100.0 * phi) << " %";
  return s.str();
}

VoxelLevels voxel_levels(const FinDesign& design, double step) {
  if (design.fin.voxel_field.empty())
    throw InputError("fin.voxel_field: none (expected a voxel-graded fin to write as levels)");
  VoxelLevels out;
  for (const double s : {0.1, 0.125, 1.0 / 6, 0.2, 0.25, 1.0 / 3, 0.5}) {
    if (s < step - 1e-12) continue;
    out.source = design;
    out.design = design;
    out.design.fin.bands = level_bands(design.fin.voxel_field, s, out.band_fraction);
    out.step = s;
    if (out.design.fin.bands.size() <= 8) break;  // a design's band limit
  }
  out.design.fin.voxel_field = VoxelField{};
  out.design.fin.material = out.design.fin.bands.front().material;
  validate(out.design);
  return out;
}

ExportSummary export_voxel_levels_3mf(const VoxelLevels& levels, const TabDef& tab, const std::string& path) {
  const FinDesign& d = levels.design;
  const FinMaterial& rigid = levels.source.fin.voxel_field.rigid;
  const GradedSolids g = build_graded_solids(d.fin, tab);
  PrintJob job;
  std::set<std::string> used;
  const auto use = [&](const std::string& code, double modulus_pa) {
    if (used.insert(code).second) job.materials.push_back({code, stiffness_colour(modulus_pa)});
  };
  const auto modulus_of = [&](const std::string& code) {
    for (const FinBand& b : d.fin.bands)
      if (b.material.code == code) return b.material.youngs_modulus_pa;
    return rigid.youngs_modulus_pa;
  };
  const double dx = tab.enabled ? tab.length_m : 0.0;
  for (std::size_t b = 0; b < g.bands.size(); ++b) {
    const std::string& code = g.bands[b].material_code;
    use(code, modulus_of(code));
    job.bodies.push_back(
        {"fin1 level" + std::to_string(b + 1), translated(g.bands[b].mesh, dx, 0.0, 0.0), code, "fin1"});
  }
  if (g.whole.tab) {  // the rigid resin alone, as the voxel stack prints the tab
    use(rigid.code, rigid.youngs_modulus_pa);
    job.bodies.push_back({"fin1 tab", translated(*g.whole.tab, dx, 0.0, 0.0), rigid.code, "fin1"});
  }
  ExportSummary summary;
  for (const PrintBody& b : job.bodies) {
    std::ostringstream line;
    line.precision(4);
    line << b.name << ": " << b.material_name << ", " << mesh_volume(b.mesh) * 1e9 << " mm^3";
    summary.bodies.push_back(line.str());
  }
  nlohmann::json doc = design_to_json(levels.source);
  doc["levels_step"] = levels.step;
  doc["level_fractions"] = levels.band_fraction;
  job.metadata["Title"] = "finforge voxel-graded fin as discrete levels";
  job.metadata["Application"] = std::string("finforge ") + FINFORGE_VERSION;
  job.metadata["Description"] = nlohmann::json::array({doc}).dump();
  write_3mf(path, job);
  return summary;
}

}  // namespace finforge
