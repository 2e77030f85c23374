#include "evolve/experiment.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <numbers>

#include "core/json_reader.h"
#include "evolve/experiment_algorithms.h"
#include "evolve/field_errors.h"
#include "evolve/graded_genome.h"
#include "materials/material_database.h"
#include "materials/speed_interval.h"
#include "sim/design_fields.h"
#include "sim/design_io.h"
#include "sim/simulation.h"

namespace finforge {
namespace {

using field_errors::reject;
using field_errors::str;

// The printable materials named (all of them if none), softest first, with what the fin needs.
std::vector<FinMaterial> printable_choices(const MaterialDatabase& db, const std::vector<std::string>& codes,
                                           const std::string& field) {
  std::vector<FinMaterial> out;
  for (const Material* m : db.printable()) {
    const bool wanted = codes.empty() || std::find(codes.begin(), codes.end(), m->code) != codes.end();
    if (wanted) out.push_back(fin_material(*m));
  }
  for (std::size_t i = 0; i < codes.size(); ++i) {
    const Material& m = db.at(codes[i], field + "[" + std::to_string(i) + "]");
    if (!m.printable_alone)
      throw InputError(field + "[" + std::to_string(i) + "]: '" + m.code +
                       "' does not print on its own (expected a fin material)");
    db.check_jettable(m, field + "[" + std::to_string(i) + "]");  // named, it is never dropped silently
  }
  return out;
}

// A printable genome: a material gene, and thicknesses the printer can make.
void validate_printable(const ExperimentDef& e) {
  if (std::none_of(e.genes.begin(), e.genes.end(), [](auto& g) { return g.name == "material"; }))
    throw InputError(
        "genes: no 'material' gene in a printable experiment (expected {\"name\": \"material\"})");
  if (e.materials.empty()) throw InputError("materials: [] is empty (expected at least one material code)");
  const double min_feature_mm = experiment_database(e).printer().min_feature_m * 1e3;
  for (std::size_t i = 0; i < e.genes.size(); ++i)
    if (e.genes[i].name == "thickness_mm" && e.genes[i].min < min_feature_mm)
      reject("genes[" + std::to_string(i) + "].min", str(e.genes[i].min),
             ">= the printer's minimum feature, " + str(min_feature_mm) + " mm");
  const bool thickness_gene =
      std::any_of(e.genes.begin(), e.genes.end(), [](auto& g) { return g.name == "thickness_mm"; });
  if (!thickness_gene && e.design.fin.thickness_m * 1e3 < min_feature_mm)
    reject("design.fin.thickness_mm", str(e.design.fin.thickness_m * 1e3),
           ">= the printer's minimum feature, " + str(min_feature_mm) + " mm, in a printable experiment");
}

// "refine": {"top", "tolerance", "max_segments"}; absent: no refinement.
void read_refinement(JsonObjectReader& r, ExperimentDef& e) {
  const nlohmann::json* refine = r.child("refine");
  if (refine == nullptr) return;
  JsonObjectReader f(*refine, r.field("refine"));
  e.refine.top = 3;  // given without a count: the run's three best
  f.integer("top", e.refine.top);
  f.number("tolerance", e.refine.tolerance);
  f.integer("max_segments", e.refine.max_segments);
  f.reject_unknown_keys();
}

void validate_refinement(const ExperimentDef& e) {
  const RefinementDef& f = e.refine;
  if (f.top < 0 || f.top > 100) reject("refine.top", std::to_string(f.top), "0 .. 100 designs per run");
  if (!f.enabled()) return;
  if (!(f.tolerance > 0 && f.tolerance < 0.5))
    reject("refine.tolerance", str(f.tolerance), "0 .. 0.5 (a fraction)");
  if (f.max_segments < e.design.fin.segments || f.max_segments > 50)
    reject("refine.max_segments", std::to_string(f.max_segments),
           std::to_string(e.design.fin.segments) + " (the design's segments) .. 50");
}

// The design field a gene of this name sets (fin and gait rows marked as genes); nullptr for others.
const DesignField* gene_field(const std::string& name) {
  for (const DesignField* f : design_fields_with(kFieldGene))
    if (name == f->key && (f->flags & kFieldMaterial) == 0) return f;
  return nullptr;
}

}  // namespace

const std::vector<std::string>& known_gene_names() {
  // The design fields marked as genes (sim/design_fields.h), and the printable genome's material index.
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const DesignField* f : design_fields_with(kFieldGene)) out.push_back(f->key);
    out.push_back("material");
    return out;
  }();
  return names;
}

void validate(const ExperimentDef& e) {
  if (e.runs < 1 || e.runs > 100000) reject("runs", std::to_string(e.runs), "1 .. 100000");
  if (e.genes.empty()) throw InputError("genes: [] is empty (expected at least one gene)");
  validate_algorithm_settings(e);
  const auto& known = known_gene_names();
  for (std::size_t i = 0; i < e.genes.size(); ++i) {
    const GeneDef& g = e.genes[i];
    const std::string field = "genes[" + std::to_string(i) + "]";
    if (std::find(known.begin(), known.end(), g.name) == known.end() && !is_graded_gene(g.name))
      throw InputError(field + ".name: '" + g.name +
                       "' is not a gene (expected one of: youngs_modulus_gpa, length_cm, height_cm, "
                       "thickness_mm, frequency_hz, amplitude_deg, bias_deg, material, or a shaped, graded "
                       "fin's span_k_cm, tip_thickness_mm, band_k_material, band_k_end, rigid_fraction_k)");
    if (g.name == "material" && !e.printable)
      throw InputError(field +
                       ".name: 'material' needs \"printable\": true (expected a printable experiment)");
    if (g.name == "youngs_modulus_gpa" && e.printable)
      throw InputError(field +
                       ".name: 'youngs_modulus_gpa' in a printable experiment (expected the gene "
                       "'material', which sets the modulus)");
    for (std::size_t j = 0; j < i; ++j)
      if (e.genes[j].name == g.name) throw InputError(field + ".name: '" + g.name + "' appears twice");
    if (!(g.min < g.max)) reject(field + ".max", str(g.max), "> min (" + str(g.min) + ")");
    if (!(g.mutation_variance >= 0)) reject(field + ".mutation_variance", str(g.mutation_variance), ">= 0");
  }
  const bool has_length =
      std::any_of(e.genes.begin(), e.genes.end(), [](auto& g) { return g.name == "length_cm"; });
  const bool has_height =
      std::any_of(e.genes.begin(), e.genes.end(), [](auto& g) { return g.name == "height_cm"; });
  if (e.printable) validate_printable(e);
  if (e.fixed_area_m2 < 0) reject("fixed_area_cm2", str(e.fixed_area_m2 * 1e4), ">= 0");
  if (!(e.min_root_span_m >= 0 && e.min_root_span_m < 1.0))
    reject("min_root_span_mm", str(e.min_root_span_m * 1e3), "0 .. 1000");
  const bool has_spans =
      std::any_of(e.genes.begin(), e.genes.end(), [](auto& g) { return g.name.rfind("span_", 0) == 0; });
  if (e.fixed_area_m2 > 0 && !has_length && !has_spans)
    throw InputError("fixed_area_cm2: " + str(e.fixed_area_m2 * 1e4) +
                     " needs a length_cm gene or span_k_cm genes (expected one)");
  validate_graded(e);
  if (e.fixed_area_m2 > 0 && has_height)
    throw InputError("fixed_area_cm2: set together with a height_cm gene (expected one or the other)");
  validate(e.design);
  validate_refinement(e);
}

namespace {

void read_genes(JsonObjectReader& r, ExperimentDef& e) {
  const nlohmann::json* genes = r.child("genes");
  if (genes == nullptr) return;
  if (!genes->is_array()) throw InputError(r.field("genes") + ": is not an array (expected [ {...}, ... ])");
  for (std::size_t i = 0; i < genes->size(); ++i) {
    JsonObjectReader g((*genes)[i], r.field("genes[" + std::to_string(i) + "]"));
    GeneDef def;
    g.string("name", def.name);
    def.bounds_given = g.number("min", def.min);
    def.bounds_given = g.number("max", def.max) || def.bounds_given;
    g.number("mutation_variance", def.mutation_variance);
    g.reject_unknown_keys();
    e.genes.push_back(def);
  }
}

// "printable" and "materials": the material gene indexes the chosen printable materials.
void read_printable(JsonObjectReader& r, ExperimentDef& e) {
  r.boolean("printable", e.printable);
  std::vector<std::string> codes;
  if (const nlohmann::json* list = r.child("materials")) {
    if (!list->is_array() || !std::all_of(list->begin(), list->end(), [](auto& c) { return c.is_string(); }))
      throw InputError(r.field("materials") + ": is not an array of material codes");
    for (const auto& c : *list) codes.push_back(c.get<std::string>());
    if (!e.printable) throw InputError(r.field("materials") + ": given without \"printable\": true");
  }
  if (const nlohmann::json* list = r.child("resins")) {
    if (!list->is_array() || !std::all_of(list->begin(), list->end(), [](auto& c) { return c.is_string(); }))
      throw InputError(r.field("resins") + ": is not an array of two base-resin codes");
    for (const auto& c : *list) e.resins.push_back(c.get<std::string>());
    // The experiment's printer state: its genes choose only what those resins jet.
    e.database =
        std::make_shared<const MaterialDatabase>(e.database->with_file_resins(e.resins, r.field("resins")));
    e.band_materials = resin_pair_materials(*e.database, e.resins, r.field("resins"));
  }
  if (e.printable) e.materials = printable_choices(*e.database, codes, r.field("materials"));
  for (std::size_t i = 0; i < e.genes.size(); ++i) {
    GeneDef& g = e.genes[i];
    const bool band_material = g.name.rfind("band_", 0) == 0 && g.name.find("_material") != std::string::npos;
    if (!(g.name == "material" || band_material)) continue;
    const double choices = static_cast<double>(band_material ? e.band_materials.size() : e.materials.size());
    // A written experiment carries the derived bounds; other ones would be silently replaced.
    if (g.bounds_given && (g.min != 0.0 || g.max != choices))
      throw InputError("genes[" + std::to_string(i) + "]: min " + str(g.min) + ", max " + str(g.max) +
                       " (expected 0 and " + str(choices) +
                       ", the number of choices, or no min and max: a material gene indexes its choices)");
    g.min = 0.0;
    g.max = choices;
  }
}

// "design" (inline) or "design_file" (relative to the experiment's folder), not both.
void read_base_design(JsonObjectReader& r, const std::string& source, const std::string& base_dir,
                      ExperimentDef& e) {
  const nlohmann::json* design = r.child("design");
  std::string design_file;
  r.string("design_file", design_file);
  if (design != nullptr && !design_file.empty())
    throw InputError(r.field("design_file") + ": given together with design (expected one or the other)");
  if (design != nullptr) e.design = design_from_json(*design, source + ": design", e.database.get());
  if (!design_file.empty()) {
    const std::filesystem::path p = std::filesystem::path(design_file).is_absolute()
                                        ? std::filesystem::path(design_file)
                                        : std::filesystem::path(base_dir) / design_file;
    e.design = read_design_file(p.string(), e.database.get());
  }
}

}  // namespace

const MaterialDatabase& experiment_database(const ExperimentDef& e) {
  if (!e.database) throw std::logic_error("experiment: no materials database was handed to it");
  return *e.database;
}

ExperimentDef experiment_from_json(const nlohmann::json& document, const std::string& source,
                                   std::shared_ptr<const MaterialDatabase> database,
                                   const std::string& base_dir) {
  ExperimentDef e;
  e.database = std::move(database);
  experiment_database(e);
  JsonObjectReader r(document, source);
  r.string("description", e.description);
  r.integer("runs", e.runs);
  long long seed = 1;
  if (r.integer("seed", seed)) {
    if (seed < 0)
      throw InputError(r.field("seed") + ": " + std::to_string(seed) + " is out of range (expected >= 0)");
    e.seed = static_cast<std::uint64_t>(seed);
  }
  read_choice<FitnessKind>(r, "fitness",
                           {{"mean_speed", FitnessKind::kMeanSpeed},
                            {"steady_speed", FitnessKind::kSteadySpeed},
                            {"speed_lower_bound", FitnessKind::kSpeedLowerBound}},
                           "mean_speed, steady_speed or speed_lower_bound", e.fitness);
  read_genes(r, e);
  r.number("fixed_area_cm2", e.fixed_area_m2, 1e-4);
  r.number("min_root_span_mm", e.min_root_span_m, 1e-3);
  read_printable(r, e);
  read_algorithm_settings(r, e);
  read_base_design(r, source, base_dir, e);
  read_refinement(r, e);
  r.reject_unknown_keys();
  try {
    validate(e);
  } catch (const InputError& err) {
    throw InputError(source + ": " + err.what());
  }
  return e;
}

ExperimentDef read_experiment_file(const std::string& path,
                                   std::shared_ptr<const MaterialDatabase> database) {
  return experiment_from_json(read_json_file(path), path, std::move(database),
                              std::filesystem::path(path).parent_path().string());
}

nlohmann::json experiment_to_json(const ExperimentDef& e) {
  nlohmann::json j;
  j["description"] = e.description;
  j["runs"] = e.runs;
  j["seed"] = e.seed;
  write_algorithm_settings(e, j);
  j["fitness"] = e.fitness == FitnessKind::kMeanSpeed     ? "mean_speed"
                 : e.fitness == FitnessKind::kSteadySpeed ? "steady_speed"
                                                          : "speed_lower_bound";
  j["genes"] = nlohmann::json::array();
  for (const auto& g : e.genes)
    j["genes"].push_back(
        {{"name", g.name}, {"min", g.min}, {"max", g.max}, {"mutation_variance", g.mutation_variance}});
  if (e.fixed_area_m2 > 0) j["fixed_area_cm2"] = e.fixed_area_m2 * 1e4;
  if (e.min_root_span_m > 0) j["min_root_span_mm"] = e.min_root_span_m * 1e3;  // absent: earlier bytes
  if (!e.resins.empty()) j["resins"] = e.resins;
  if (e.printable) {
    j["printable"] = true;
    j["materials"] = nlohmann::json::array();
    for (const auto& m : e.materials) j["materials"].push_back(m.code);
  }
  j["design"] = design_to_json(e.design);
  if (e.refine.enabled())  // absent when off: experiments written before it keep their bytes
    j["refine"] = {
        {"top", e.refine.top}, {"tolerance", e.refine.tolerance}, {"max_segments", e.refine.max_segments}};
  return j;
}

FinDesign apply_genes(const ExperimentDef& e, const Genes& genes) {
  FinDesign d = e.design;
  for (std::size_t i = 0; i < e.genes.size(); ++i) {
    const std::string& n = e.genes[i].name;
    const double v = genes[i];
    if (n == "youngs_modulus_gpa") {
      // A free modulus is no longer the bound material's: only its density stays.
      d.fin.material = FinMaterial{"", v * 1e9, d.fin.material.density_kg_m3};
    } else if (n == "material" && !e.materials.empty()) {
      const double last = static_cast<double>(e.materials.size() - 1);
      d.fin.material = e.materials[static_cast<std::size_t>(std::clamp(std::floor(v), 0.0, last))];
    } else if (const DesignField* f = gene_field(n)) {
      f->value(d) = v * f->si_per_file;  // in the gene's units, as the file's field
    }
  }
  apply_graded_genes(e, genes, d);
  if (e.fixed_area_m2 > 0 && d.fin.length_m > 0) d.fin.height_m = e.fixed_area_m2 / d.fin.length_m;
  return d;
}

RootSpanRange root_span_range(const ExperimentDef& e) {
  // The root narrows as span_0 and the height fall, and, under a fixed area, as the later control spans
  // and the length grow; no other gene moves it. The two corners of the gene box bound it.
  const auto corner = [&](bool narrow) {
    Genes genes;
    for (const GeneDef& g : e.genes) {
      const bool widens = g.name == "span_0_cm" || g.name == "height_cm";
      const bool narrows = g.name == "length_cm" || (g.name.rfind("span_", 0) == 0 && !widens);
      genes.push_back(widens    ? (narrow ? g.min : g.max)
                      : narrows ? (narrow ? g.max : g.min)
                                : 0.5 * (g.min + g.max));
    }
    return span_at(apply_genes(e, genes).fin, 0.0);
  };
  return {corner(true), corner(false)};
}

std::vector<GeneBounds> FinProblem::bounds() const {
  std::vector<GeneBounds> b;
  for (const auto& g : experiment_.genes)
    b.push_back(
        {g.min, g.max,
         g.name == "material" || (is_graded_gene(g.name) && g.name.find("_material") != std::string::npos)});
  return b;
}

namespace {

// The lowest mean speed of the design at its material's modulus bounds and nominal value, cm/s;
// NaN when one of them does not simulate.
double worst_case_speed_cm_s(const ExperimentDef& e, const Genes& genes, const FinDesign& design,
                             const SimulationResult& nominal) {
  double worst = nominal.mean_speed_m_s;
  const auto simulate_at = [&](const std::function<void(FinDesign&)>& shift) {
    FinDesign shifted = design;
    shift(shifted);
    const SimulationResult r = simulate(make_model(shifted));
    worst = r.valid ? std::min(worst, r.mean_speed_m_s) : std::nan("");
  };
  for (std::size_t i = 0; i < e.genes.size(); ++i) {
    if (e.genes[i].name != "material") continue;
    const double last = static_cast<double>(e.materials.size() - 1);
    const FinMaterial& m = e.materials[static_cast<std::size_t>(std::clamp(std::floor(genes[i]), 0.0, last))];
    for (const double modulus : {m.modulus_min_pa, m.modulus_max_pa})
      simulate_at([&](FinDesign& d) { d.fin.material.youngs_modulus_pa = modulus; });
  }
  // A graded fin: every band at the soft end of its range, then every band at the stiff end.
  for (const bool soft : {true, false}) {
    if (design.fin.bands.empty() || e.band_materials.empty()) break;
    simulate_at([&](FinDesign& d) {
      for (FinBand& b : d.fin.bands)
        for (const FinMaterial& m : e.band_materials)
          if (m.code == b.material.code)
            b.material.youngs_modulus_pa = soft ? m.modulus_min_pa : m.modulus_max_pa;
    });
  }
  return worst * 100.0;
}

// The low end of the design's 95 % steady-speed interval, cm/s; NaN when a variant diverges. Run serially:
// the evaluation is already one job of the batch evaluator's threads.
double speed_lower_bound_cm_s(const MaterialDatabase& db, const FinDesign& design) {
  const SpeedInterval s = predict_speed_interval(db, design);
  return s.valid ? s.low_cm_s : std::nan("");
}

}  // namespace

std::size_t FinProblem::objective_count() const {
  return std::max<std::size_t>(1, experiment_.objectives.size());
}

Evaluation FinProblem::evaluate(const Genes& genes) const {
  const FinDesign design = apply_genes(experiment_, genes);
  try {
    validate(design);
  } catch (const InputError&) {
    return {0.0, false};  // e.g. a modulus of exactly 0 at the bound
  }
  if (span_at(design.fin, 0.0) < experiment_.min_root_span_m) return {0.0, false};  // the tab's holes
  const SimulationResult r = simulate(make_model(design));
  if (!r.valid) return {0.0, false};
  if (objective_count() == 1) {
    if (experiment_.fitness == FitnessKind::kSpeedLowerBound) {
      const double lcb = speed_lower_bound_cm_s(experiment_database(experiment_), design);
      return std::isfinite(lcb) ? Evaluation{lcb, true} : Evaluation{0.0, false};
    }
    const double speed =
        experiment_.fitness == FitnessKind::kMeanSpeed ? r.mean_speed_m_s : r.steady_speed_m_s;
    return {speed * 100.0, true};
  }
  std::vector<double> objectives;
  for (const ObjectiveKind kind : experiment_.objectives) {
    const double value = kind == ObjectiveKind::kWorstCaseSpeed
                             ? worst_case_speed_cm_s(experiment_, genes, design, r)
                         : kind == ObjectiveKind::kSpeedLowerBound
                             ? speed_lower_bound_cm_s(experiment_database(experiment_), design)
                             : objective_value(kind, design, r);
    // A fish that does not move forward has no cost of transport: ranked behind every valid design.
    if (!std::isfinite(value) || (kind == ObjectiveKind::kCostOfTransport && !(r.mean_speed_m_s > 0)))
      return {0.0, false};
    objectives.push_back(objective_info(kind).maximise ? value : -value);
  }
  return {objectives.front(), true, objectives};
}

std::vector<double> objectives_in_units(const ExperimentDef& e, const Evaluation& evaluation) {
  std::vector<double> out;
  for (std::size_t i = 0; i < e.objectives.size() && i < evaluation.objectives.size(); ++i)
    out.push_back(objective_info(e.objectives[i]).maximise ? evaluation.objectives[i]
                                                           : -evaluation.objectives[i]);
  return out;
}

nlohmann::json objectives_to_json(const ExperimentDef& e, const Evaluation& evaluation) {
  if (!evaluation.valid) return nullptr;
  nlohmann::json out = nlohmann::json::object();
  const std::vector<double> values = objectives_in_units(e, evaluation);
  for (std::size_t k = 0; k < values.size(); ++k) out[objective_info(e.objectives[k]).column] = values[k];
  return out;
}

}  // namespace finforge
