#include "evolve/evolution_figures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/json_reader.h"
#include "core/svg_plot.h"
#include "evolve/experiment_algorithms.h"

namespace finforge {

namespace {

// NSGA-II rows carry every objective; the figures show the first, in its sense (best = max or min).
struct ValueAxis {
  std::size_t count = 1;  // value columns per history row
  double sense = 1.0;     // -1: a minimised objective
  std::string label;
  double scale = 1.0;  // from the column's unit to the axis's
};

ValueAxis value_axis(const ExperimentDef& e) {
  if (e.objectives.size() > 1) {
    const ObjectiveInfo& first = objective_info(e.objectives.front());
    return {e.objectives.size(), first.maximise ? 1.0 : -1.0, first.axis_label, first.axis_scale};
  }
  const ObjectiveKind fitness = e.fitness == FitnessKind::kSteadySpeed       ? ObjectiveKind::kSteadySpeed
                                : e.fitness == FitnessKind::kSpeedLowerBound ? ObjectiveKind::kSpeedLowerBound
                                                                             : ObjectiveKind::kMeanSpeed;
  return {1, 1.0, objective_info(fitness).axis_label, 1.0};
}

// A gene's axis: its quantity in words and its unit, from its name, whose suffix is the design file's
// unit ("youngs_modulus_gpa" -> "Young's modulus, GPa"); a fraction says of what.
std::string gene_axis_label(const std::string& name) {
  static const std::vector<std::pair<std::string, std::string>> units = {
      {"_gpa", "GPa"}, {"_mpa", "MPa"}, {"_cm", "cm"}, {"_mm", "mm"}, {"_hz", "Hz"}, {"_deg", "deg"}};
  std::string stem = name, unit;
  for (const auto& [suffix, u] : units)
    if (name.ends_with(suffix)) {
      stem = name.substr(0, name.size() - suffix.size()), unit = u;
      break;
    }
  if (name.starts_with("band_") && name.ends_with("_end")) unit = "fraction of the length";
  if (name.starts_with("rigid_fraction_")) unit = "rigid resin's volume fraction";
  std::replace(stem.begin(), stem.end(), '_', ' ');
  if (stem == "youngs modulus") stem = "Young's modulus";
  if (stem.starts_with("span ")) stem = "span at control point " + stem.substr(5);
  if (stem.starts_with("rigid fraction ")) stem = "voxel blend at control point " + stem.substr(15);
  return unit.empty() ? stem : stem + ", " + unit;
}

// The materials a material gene picks from, softest first; empty for any other gene.
const std::vector<FinMaterial>& material_choices(const ExperimentDef& e, const std::string& gene) {
  static const std::vector<FinMaterial> none;
  if (gene == "material") return e.materials;
  if (gene.rfind("band_", 0) == 0 && gene.size() > 9 && gene.substr(gene.size() - 9) == "_material")
    return e.band_materials;
  return none;
}

// One scatter per gene: every valid evaluation's value against that gene.
void write_landscapes(const ExperimentDef& e, const std::vector<std::vector<double>>& rows,
                      const ValueAxis& axis, const std::filesystem::path& dir) {
  const std::size_t n_genes = e.genes.size();
  // A deterministic thinning keeps the SVG small on long runs.
  const std::size_t stride = std::max<std::size_t>(1, rows.size() / 20000);
  for (std::size_t g = 0; g < n_genes; ++g) {
    PlotSeries points{"", {}, {}, {}, "#2ca02c", false, 1.6, 0.35};
    PlotSpec spec;
    // A material gene's axis is the materials it picks, by code, as apply_genes picks them.
    const std::vector<FinMaterial>& picks = material_choices(e, e.genes[g].name);
    for (const FinMaterial& m : picks) spec.x_categories.push_back(m.code);
    const double last = static_cast<double>(picks.size()) - 1;
    for (std::size_t i = 0; i < rows.size(); i += stride) {
      points.x.push_back(picks.empty() ? rows[i][g] : std::clamp(std::floor(rows[i][g]), 0.0, last));
      points.y.push_back(rows[i][n_genes] * axis.scale);
    }
    spec.title = "Fitness landscape: every evaluation against " + gene_axis_label(e.genes[g].name);
    spec.x_label = picks.empty() ? gene_axis_label(e.genes[g].name)
                                 : gene_axis_label(e.genes[g].name) + ", softest to stiffest";
    spec.y_label = axis.label;
    spec.series = {points};
    write_file_atomically((dir / ("landscape_" + e.genes[g].name + ".svg")).string(), render_svg(spec));
  }
}

}  // namespace

void write_evolution_figures(const ExperimentDef& e, const std::string& history_csv,
                             const std::string& out_dir) {
  std::ifstream in(history_csv);
  std::string line;
  std::getline(in, line);  // header
  const std::size_t n_genes = e.genes.size();
  const int generations = generation_count(e) + 1;
  const ValueAxis axis = value_axis(e);
  const std::size_t n_values = axis.count;
  const double sense = axis.sense;
  const double lowest = -std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> best_so_far(e.runs, std::vector<double>(generations, lowest));
  std::vector<std::vector<double>> gen_sum(e.runs, std::vector<double>(generations, 0.0));
  std::vector<std::vector<int>> gen_count(e.runs, std::vector<int>(generations, 0));
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream s(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (line.back() == ',') cells.push_back("");
    if (cells.size() != 4 + n_genes + n_values || cells.back() != "1") continue;
    const int run = std::stoi(cells[0]), gen = std::stoi(cells[1]);
    const double fitness = sense * std::stod(cells[3 + n_genes]);
    if (run < 0 || run >= e.runs || gen < 0 || gen >= generations) continue;
    best_so_far[run][gen] = std::max(best_so_far[run][gen], fitness);
    gen_sum[run][gen] += fitness;
    ++gen_count[run][gen];
    std::vector<double> row(n_genes + 1);
    for (std::size_t g = 0; g < n_genes; ++g) row[g] = std::stod(cells[3 + g]);
    row[n_genes] = sense * fitness;
    rows.push_back(std::move(row));
  }

  PlotSeries best{"best so far (mean over runs)", {}, {}, {}, "#d62728"};
  PlotSeries mean{"generation mean (mean over runs)", {}, {}, {}, "#1f77b4"};
  std::vector<double> running(e.runs, lowest), last_mean(e.runs, 0.0);
  for (int g = 0; g < generations; ++g) {
    double b = 0, m = 0;
    int counted = 0;
    for (int r = 0; r < e.runs; ++r) {
      running[r] = std::max(running[r], best_so_far[r][g]);
      if (gen_count[r][g] > 0) last_mean[r] = gen_sum[r][g] / gen_count[r][g];
      if (running[r] == lowest) continue;
      b += running[r];
      m += last_mean[r];
      ++counted;
    }
    if (counted == 0) continue;
    best.x.push_back(g);
    best.y.push_back(sense * b / counted * axis.scale);
    mean.x.push_back(g);
    mean.y.push_back(sense * m / counted * axis.scale);
  }
  const bool hill = generation_unit(e) == "evaluation";  // one evaluation a step: no population mean
  PlotSpec convergence;
  convergence.title = "Convergence over " + std::to_string(e.runs) + " runs";
  convergence.x_label = generation_unit(e);
  convergence.y_label = axis.label;
  convergence.series = {best};
  if (!hill) convergence.series.push_back(mean);
  const std::filesystem::path dir(out_dir);
  write_file_atomically((dir / "convergence.svg").string(), render_svg(convergence));

  write_landscapes(e, rows, axis, dir);
}

}  // namespace finforge
