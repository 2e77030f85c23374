#include "evolve/pareto_outputs.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/json_reader.h"
#include "core/svg_plot.h"
#include "optim/nsga2.h"
#include "optim/pareto.h"

namespace finforge {
namespace {

namespace fs = std::filesystem;

void append(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::app | std::ios::binary);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

std::uintmax_t size_of(const fs::path& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  return ec ? 0 : size;
}

std::string objective_columns(const ExperimentDef& e) {
  std::string out;
  for (const auto kind : e.objectives) out += "," + objective_info(kind).column;
  return out;
}

// Each member's legend entry: its material, or one of five equal modulus bands over the front.
struct ColourKeys {
  std::vector<std::string> keys;
  std::vector<int> bands;  // modulus bands: each member's, 0 (softest) .. 4
  bool modulus_bands = false;
};

ColourKeys colour_keys(const ExperimentDef& e, const std::vector<Individual>& members) {
  ColourKeys out;
  std::vector<double> moduli;
  for (const auto& m : members) {
    const FinDesign d = apply_genes(e, m.genes);
    out.keys.push_back(d.fin.material.code);
    moduli.push_back(d.fin.material.youngs_modulus_pa / 1e9);
  }
  if (moduli.empty() || !out.keys.front().empty()) return out;
  const auto [lo, hi] = std::minmax_element(moduli.begin(), moduli.end());
  const double width = (*hi - *lo) / 5.0;
  for (std::size_t i = 0; i < moduli.size(); ++i) {
    const int band = width > 0 ? std::min(4, static_cast<int>((moduli[i] - *lo) / width)) : 0;
    out.bands.push_back(band);
    std::ostringstream s;
    s << std::setprecision(3) << "E " << *lo + band * width << "-" << *lo + (band + 1) * width << " GPa";
    out.keys[i] = s.str();
  }
  out.modulus_bands = true;
  return out;
}

}  // namespace

double front_hypervolume(const Population& population, const std::vector<double>& reference) {
  std::vector<ObjectiveVector> points;
  for (const auto& m : first_front(population)) points.push_back(m.evaluation.objectives);
  return hypervolume(points, reference);
}

ParetoLog::ParetoLog(const ExperimentDef& e, const fs::path& dir)
    : e_(e), fronts_path_(dir / "fronts.csv"), hypervolume_path_(dir / "hypervolume.csv"), dir_(dir) {}

void ParetoLog::start() {
  std::string header = "generation,run,member";
  for (const auto& g : e_.genes) header += "," + g.name;
  write_file_atomically(fronts_path_.string(), header + objective_columns(e_) + "\n");
  write_file_atomically(hypervolume_path_.string(), "generation,run,hypervolume,archive_hypervolume\n");
}

void ParetoLog::resume(const nlohmann::json& cp) {
  const nlohmann::json& p = cp.at("pareto");
  for (const auto& [path, key] :
       {std::pair{fronts_path_, "fronts_bytes"}, {hypervolume_path_, "hypervolume_bytes"}}) {
    const auto bytes = p.at(key).get<std::uintmax_t>();
    if (size_of(path) < bytes)
      throw InputError(path.string() +
                       ": shorter than its checkpoint says (the folder is corrupt: start again in a "
                       "new one)");
    fs::resize_file(path, bytes);
  }
  reference_ = p.at("reference").get<std::vector<double>>();
  archive_.clear();
  for (const auto& run : p.at("archive")) {
    archive_.emplace_back();
    for (const auto& m : run)
      archive_.back().push_back(
          {m.at("genes").get<Genes>(),
           {m.at("objectives").at(0).get<double>(), true, m.at("objectives").get<std::vector<double>>()}});
  }
}

void ParetoLog::add_evaluated(int run, const std::vector<Individual>& evaluated) {
  if (archive_.size() <= static_cast<std::size_t>(run)) archive_.resize(run + 1);
  std::vector<Individual> candidates = archive_[run];
  for (const auto& m : evaluated)
    if (m.evaluation.valid) candidates.push_back(m);
  archive_[run] = first_front(Population{candidates, 0, {}});
}

nlohmann::json ParetoLog::checkpoint() const {
  nlohmann::json archive = nlohmann::json::array();
  for (const auto& run : archive_) {
    archive.push_back(nlohmann::json::array());
    for (const auto& m : run)
      archive.back().push_back({{"genes", m.genes}, {"objectives", m.evaluation.objectives}});
  }
  return {{"fronts_bytes", size_of(fronts_path_)},
          {"hypervolume_bytes", size_of(hypervolume_path_)},
          {"reference", reference_},
          {"archive", archive}};
}

std::vector<double> ParetoLog::reference_in_units() const {
  std::vector<double> out;
  for (std::size_t i = 0; i < reference_.size(); ++i)
    out.push_back(objective_info(e_.objectives[i]).maximise ? reference_[i] : -reference_[i]);
  return out;
}

void ParetoLog::after_generation(int generation, const std::vector<LockstepRun>& runs) {
  if (reference_.empty()) {
    // Given values first; a speed defaults to 0 cm/s, anything else to generation 0's worst value.
    for (std::size_t k = 0; k < e_.objectives.size(); ++k) {
      const ObjectiveInfo& info = objective_info(e_.objectives[k]);
      const double given = k < e_.hypervolume_reference.size() ? e_.hypervolume_reference[k] : std::nan("");
      double worst = info.maximise ? 0.0 : std::numeric_limits<double>::infinity();
      if (!info.maximise)
        for (const auto& run : runs)
          for (const auto& m : run.population.members)
            if (m.evaluation.valid) worst = std::min(worst, m.evaluation.objectives[k]);
      reference_.push_back(!std::isnan(given) ? (info.maximise ? given : -given)
                                              : (std::isinf(worst) ? 0.0 : worst));
    }
  }
  std::ostringstream fronts, volumes;
  fronts << std::setprecision(17);
  volumes << std::setprecision(17);
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::vector<Individual> front = first_front(runs[r].population);
    for (std::size_t i = 0; i < front.size(); ++i) {
      fronts << generation << ',' << r << ',' << i;
      for (const double g : front[i].genes) fronts << ',' << g;
      for (const double v : objectives_in_units(e_, front[i].evaluation)) fronts << ',' << v;
      fronts << '\n';
    }
    volumes << generation << ',' << r << ',' << front_hypervolume(runs[r].population, reference_) << ','
            << front_hypervolume(Population{r < archive_.size() ? archive_[r] : front, 0, {}}, reference_)
            << '\n';
  }
  append(fronts_path_, fronts.str());
  append(hypervolume_path_, volumes.str());
}

namespace {

// A front member as front.json lists it: its genes, its objectives in their units, its stiffness.
nlohmann::json front_entry(const ExperimentDef& e, const Individual& m) {
  const FinDesign d = apply_genes(e, m.genes);
  nlohmann::json entry = {{"genes", nlohmann::json::object()},
                          {"objectives", objectives_to_json(e, m.evaluation)},
                          {"fin_stiffness_n_m", fin_stiffness(d.fin)}};
  for (std::size_t g = 0; g < e.genes.size(); ++g) entry["genes"][e.genes[g].name] = m.genes[g];
  if (!d.fin.material.code.empty()) entry["material"] = d.fin.material.code;
  return entry;
}

double hypervolume_of(const std::vector<Individual>& front, const std::vector<double>& reference) {
  std::vector<ObjectiveVector> points;
  for (const auto& m : front) points.push_back(m.evaluation.objectives);
  return hypervolume(points, reference);
}

// The refined candidates' own front over all runs, each with its figures on the last chain it reached.
std::vector<Individual> refined_front(const std::vector<RefinedCandidate>& refined) {
  std::vector<Individual> candidates;
  for (const RefinedCandidate& c : refined)
    if (c.refined.valid) candidates.push_back({c.coarse.genes, c.refined});
  return first_front(Population{candidates, 0, {}});
}

const RefinedCandidate& candidate_of(const std::vector<RefinedCandidate>& refined, const Individual& m) {
  for (const RefinedCandidate& c : refined)
    if (c.coarse.genes == m.genes && c.refined.valid) return c;
  throw std::logic_error("a refined front member that no candidate has");
}

// A front's points in the figure's units: objective 1 across, objective 0 up.
void add_points(const ExperimentDef& e, const Individual& m, PlotSeries& series) {
  const std::vector<double> values = objectives_in_units(e, m.evaluation);
  series.x.push_back(values[1] * objective_info(e.objectives[1]).axis_scale);
  series.y.push_back(values[0] * objective_info(e.objectives[0]).axis_scale);
}

// Markers of one front, one series per material or modulus band: materials in distinct hues, in the
// order met; bands softest first, each in its place on a sequential scale (soft is dark).
std::vector<PlotSeries> front_series(const ExperimentDef& e, const std::vector<Individual>& front) {
  const ColourKeys keys = colour_keys(e, front);
  static const std::vector<std::string> hues = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                                "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  static const std::vector<std::string> sequential = {"#3b0f70", "#3e4a89", "#26828e", "#35b779", "#b5de2b"};
  std::vector<PlotSeries> series(keys.modulus_bands ? sequential.size() : 0);
  for (std::size_t b = 0; b < series.size(); ++b) series[b].color = sequential[b];
  for (std::size_t i = 0; i < front.size(); ++i) {
    auto it = keys.modulus_bands ? series.begin() + keys.bands[i]
                                 : std::find_if(series.begin(), series.end(),
                                                [&](const auto& s) { return s.label == keys.keys[i]; });
    if (it == series.end()) {
      series.push_back({"", {}, {}, {}, hues[series.size() % hues.size()]});
      it = series.end() - 1;
    }
    it->label = keys.keys[i];
    add_points(e, front[i], *it);
  }
  std::erase_if(series, [](const PlotSeries& s) { return s.x.empty(); });  // bands no member is in
  for (PlotSeries& s : series) s.line = false, s.marker_radius = 3.0, s.opacity = 0.9;
  if (series.size() > 10) {  // too many keys for a legend: one series, unlabelled
    PlotSeries all{"front", {}, {}, {}, hues[0], false, 3.0, 0.9};
    for (const auto& s : series) {
      all.x.insert(all.x.end(), s.x.begin(), s.x.end());
      all.y.insert(all.y.end(), s.y.begin(), s.y.end());
    }
    series = {all};
  }
  return series;
}

// front.svg: objective 0 up, objective 1 across; with refinement, the refined front in colour over
// the coarse one in grey, so the move from one to the other shows. The legend names the colours (a
// title that also did ran off a 640 px figure once refined).
std::string front_figure(const ExperimentDef& e, const std::vector<Individual>& coarse,
                         const std::vector<Individual>& refined, std::size_t runs, int converged) {
  const bool is_refined = e.refine.enabled();
  const std::vector<Individual>& shown = is_refined ? refined : coarse;
  PlotSpec spec;
  spec.series = front_series(e, shown);
  std::ostringstream title;
  title << "Pareto front: " << shown.size() << " designs over " << runs << (runs == 1 ? " run" : " runs");
  if (is_refined) {
    PlotSeries grey{"coarse front, " + std::to_string(e.design.fin.segments) + " segments",
                    {},
                    {},
                    {},
                    "#b0b0b0",
                    false,
                    2.0,
                    0.7};
    for (const Individual& m : coarse) add_points(e, m, grey);
    spec.series.insert(spec.series.begin(), grey);
    title << ", refined on finer chains (" << converged << " of " << refined.size() << " converged)";
  }
  spec.title = title.str();
  spec.x_label = objective_info(e.objectives[1]).axis_label;
  spec.y_label = objective_info(e.objectives[0]).axis_label;
  return render_svg(spec);
}

}  // namespace

void ParetoLog::finish(const std::vector<LockstepRun>& runs, const std::vector<RefinedCandidate>& refined,
                       nlohmann::json& results) const {
  // The front over all runs: every run's first front, merged and sorted again.
  std::vector<Individual> candidates;
  for (const auto& run : runs)
    for (auto& m : first_front(run.population)) candidates.push_back(std::move(m));
  const std::vector<Individual> merged = first_front(Population{candidates, 0, {}});
  nlohmann::json front = nlohmann::json::array();
  for (const auto& m : merged) front.push_back(front_entry(e_, m));
  nlohmann::json reference = nlohmann::json::object();
  const std::vector<double> ref_units = reference_in_units();
  for (std::size_t k = 0; k < ref_units.size(); ++k)
    reference[objective_info(e_.objectives[k]).column] = ref_units[k];
  nlohmann::json file = {{"reference", reference}, {"front", front}};
  results["front"] = front;
  results["hypervolume_reference"] = reference;
  results["hypervolume"] = hypervolume_of(merged, reference_);

  // Refined: the reported front is the refined one; the coarse one stays beside it, named so.
  const std::vector<Individual> refined_members = refined_front(refined);
  int settled = 0;
  if (e_.refine.enabled()) {
    nlohmann::json fine = nlohmann::json::array();
    for (const auto& m : refined_members) {
      const RefinedCandidate& c = candidate_of(refined, m);
      settled += c.converged ? 1 : 0;
      fine.push_back(front_entry(e_, m));
      fine.back()["segments"] = c.segments;
      fine.back()["converged"] = c.converged;
      fine.back()["coarse_objectives"] = objectives_to_json(e_, c.coarse.evaluation);
    }
    for (nlohmann::json* j : {&file, &results}) {
      (*j)["coarse_front"] = front;
      (*j)["coarse_segments"] = e_.design.fin.segments;
      (*j)["front"] = fine;
    }
    results["coarse_hypervolume"] = results["hypervolume"];
    results["hypervolume"] = hypervolume_of(refined_members, reference_);
  }
  write_file_atomically((dir_ / "front.json").string(), file.dump(2) + "\n");
  write_file_atomically((dir_ / "front.svg").string(),
                        front_figure(e_, merged, refined_members, runs.size(), settled));
}

}  // namespace finforge
