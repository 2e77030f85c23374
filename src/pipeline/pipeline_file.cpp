// The pipeline file: its reader, the database key, and every stage's settings checked before the first
// stage runs.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "core/files.h"
#include "core/json_reader.h"
#include "export/fin_mesh.h"
#include "pipeline/number_text.h"
#include "pipeline/pipeline.h"

namespace finforge {

extern const char* const kEmbeddedDefaultPipelineJson;

namespace {

namespace fs = std::filesystem;

std::string str(double v) {
  return number_text(v);
}

}  // namespace

namespace {

// "resins": the printer's state for the whole pipeline, over the printer file's (a different --resins is
// refused).
std::shared_ptr<const MaterialDatabase> read_resins_key(JsonObjectReader& r,
                                                        std::shared_ptr<const MaterialDatabase> db) {
  const nlohmann::json* list = r.child("resins");
  if (list == nullptr) return db;
  if (!list->is_array() || !std::all_of(list->begin(), list->end(), [](auto& c) { return c.is_string(); }))
    throw InputError(r.field("resins") +
                     ": is not an array of base-resin codes (expected [\"FLX930\", \"RGD835\"])");
  std::vector<std::string> codes;
  for (const auto& c : *list) codes.push_back(c.get<std::string>());
  return std::make_shared<const MaterialDatabase>(db->with_file_resins(codes, r.field("resins")));
}

// "database": {"materials_file", "printer_file"} (relative to the pipeline file; either may be left out
// for the embedded one); absent, the database the caller handed in.
std::shared_ptr<const MaterialDatabase> read_database_key(JsonObjectReader& r, const std::string& base_dir,
                                                          std::shared_ptr<const MaterialDatabase> fallback) {
  const nlohmann::json* key = r.child("database");
  if (key == nullptr) {
    if (!fallback) throw std::logic_error("pipeline: no materials database was handed to the reader");
    return fallback;
  }
  JsonObjectReader dr(*key, r.field("database"));
  std::string materials, printer;
  const auto relative = [&](std::string& path) {
    if (!path.empty() && !fs::path(path).is_absolute()) path = (fs::path(base_dir) / path).string();
  };
  dr.string("materials_file", materials);
  dr.string("printer_file", printer);
  dr.reject_unknown_keys();
  relative(materials);
  relative(printer);
  return std::make_shared<const MaterialDatabase>(read_material_database(materials, printer));
}

// Every stage's settings, checked before the first stage runs: a bad tab or replicate count must not
// cost an evolution first.
void validate_stage_settings(const PipelineDef& p, const std::string& source) {
  const MaterialDatabase& db = *p.database;
  const TabDef& tab = p.export_options.tab;
  if (tab.enabled) {
    if (!(tab.length_m > 0) || !std::isfinite(tab.length_m))
      throw InputError(source + ": export.tab_length_mm: " + str(tab.length_m * 1e3) + " (expected > 0)");
    if (!(tab.thickness_m > 0) || !(tab.thickness_m <= db.printer().tray_z_m))
      throw InputError(source + ": export.tab_thickness_mm: " + str(tab.thickness_m * 1e3) +
                       " (expected 0 .. " + str(db.printer().tray_z_m * 1e3) + " mm, the printer's height)");
    if (!tab.material_code.empty()) db.at(tab.material_code, source + ": export.tab_material");
  }
  try {
    validate(p.trials);
  } catch (const InputError& e) {
    throw InputError(source + ": trials: " + e.what());
  }
}

// The tab's holes must fit the evolved fin's root: refused at once when no genome's root can hold them,
// else the evolution counts a narrower root as infeasible, instead of failing at export after it.
void fit_roots_to_holes(PipelineDef& p, const std::string& source) {
  const TabDef& tab = p.export_options.tab;
  if (!tab.enabled || tab.hole_count == 0) return;
  try {
    validate_holes(root_span_range(p.experiment).widest_m, tab);
  } catch (const InputError& e) {
    throw InputError(source + ": export.holes: '" + p.holes + "': " + std::string(e.what()).substr(9) +
                     ", the widest root the genome can evolve (expected fewer, smaller or closer holes, or " +
                     "root genes that reach wider)");
  }
  p.experiment.min_root_span_m = std::max(p.experiment.min_root_span_m, root_span_for_holes_m(tab));
}

// "trials": the plan's settings and the reference fin.
void read_trials_key(JsonObjectReader& r, PipelineDef& p) {
  const nlohmann::json* t = r.child("trials");
  if (t == nullptr) return;
  JsonObjectReader tr(*t, r.field("trials"));
  tr.integer("replicates", p.trials.replicates);
  long long seed = 1;
  if (tr.integer("seed", seed)) p.trials.seed = static_cast<std::uint64_t>(std::max(0LL, seed));
  tr.number("distance_m", p.trials.distance_m);
  tr.number("settle_s", p.trials.settle_s);
  tr.number("assumed_sd_cm_s", p.trials.assumed_sd_m_s, 0.01);
  tr.number("reference_modulus_gpa", p.reference_modulus_pa, 1e9);
  tr.number("reference_thickness_mm", p.reference_thickness_m, 1e-3);
  std::string geometry = "design";
  tr.string("reference_geometry", geometry);
  if (geometry != "design" && geometry != "paper")
    throw InputError(tr.field("reference_geometry") + ": '" + clip_for_message(geometry) +
                     "' is not known (expected design or paper)");
  p.reference_at_paper_geometry = geometry == "paper";
  tr.number("tank_length_m", p.trials.tank_length_m);
  if (!(p.trials.tank_length_m >= 0))
    throw InputError(tr.field("tank_length_m") + ": not a length (expected > 0, or absent)");
  tr.reject_unknown_keys();
  if (!(p.reference_modulus_pa > 0)) throw InputError(tr.field("reference_modulus_gpa") + ": not positive");
  if (!(p.reference_thickness_m > 0)) throw InputError(tr.field("reference_thickness_mm") + ": not positive");
}

}  // namespace

PipelineDef pipeline_from_json(const nlohmann::json& doc, const std::string& source,
                               std::shared_ptr<const MaterialDatabase> database,
                               const std::string& base_dir) {
  PipelineDef p;
  p.source = doc;
  p.match.robust = true;
  JsonObjectReader r(doc, source);
  r.string("description", p.description);
  p.database = read_database_key(r, base_dir, std::move(database));
  p.database = read_resins_key(r, std::move(p.database));
  const nlohmann::json* experiment = r.child("experiment");
  std::string experiment_file;
  r.string("experiment_file", experiment_file);
  if ((experiment == nullptr) == experiment_file.empty())
    throw InputError(r.field("experiment") + ": give exactly one of experiment and experiment_file");
  if (experiment != nullptr) {
    p.experiment = experiment_from_json(*experiment, source + ": experiment", p.database, base_dir);
  } else {
    const fs::path f = fs::path(experiment_file).is_absolute() ? fs::path(experiment_file)
                                                               : fs::path(base_dir) / experiment_file;
    p.experiment = read_experiment_file(f.string(), p.database);
  }
  if (const nlohmann::json* m = r.child("match")) {
    JsonObjectReader mr(*m, r.field("match"));
    mr.boolean("robust", p.match.robust);
    mr.integer("samples", p.match.samples);
    long long seed = 1;
    if (mr.integer("seed", seed)) p.match.seed = static_cast<std::uint64_t>(std::max(0LL, seed));
    mr.integer("top", p.match_top);
    std::string rank = "stiffness";
    mr.string("rank", rank);
    if (rank != "stiffness" && rank != "speed")
      throw InputError(mr.field("rank") + ": '" + clip_for_message(rank) +
                       "' is not known (expected stiffness or speed)");
    p.match.fastest = rank == "speed";
    mr.reject_unknown_keys();
    if (p.match_top < 1)
      throw InputError(mr.field("top") + ": " + std::to_string(p.match_top) + " (expected >= 1)");
    if (p.match.samples < 0 || p.match.samples > 1000)
      throw InputError(mr.field("samples") + ": " + std::to_string(p.match.samples) +
                       " (expected 0 .. 1000)");
  }
  if (const nlohmann::json* e = r.child("export")) {
    JsonObjectReader er(*e, r.field("export"));
    er.boolean("tab", p.export_options.tab.enabled);
    er.number("tab_length_mm", p.export_options.tab.length_m, 1e-3);
    er.number("tab_thickness_mm", p.export_options.tab.thickness_m, 1e-3);
    er.string("tab_material", p.export_options.tab.material_code);
    if (er.string("holes", p.holes) && !p.holes.empty())
      parse_holes(p.holes, er.field("holes"), p.export_options.tab);
    er.reject_unknown_keys();
  }
  read_trials_key(r, p);
  r.integer("threads", p.threads);
  r.reject_unknown_keys();
  if (p.threads < 0)
    throw InputError(r.field("threads") + ": " + std::to_string(p.threads) + " (expected >= 0)");
  validate_stage_settings(p, source);
  fit_roots_to_holes(p, source);
  return p;
}

PipelineDef read_pipeline_file(const std::string& path, std::shared_ptr<const MaterialDatabase> database) {
  return pipeline_from_json(read_json_file(path), path, std::move(database),
                            fs::path(path).parent_path().string());
}

PipelineDef default_pipeline(std::shared_ptr<const MaterialDatabase> database) {
  return pipeline_from_json(parse_json_text(kEmbeddedDefaultPipelineJson, "pipeline_default.json (embedded)"),
                            "pipeline_default.json (embedded)", std::move(database));
}

}  // namespace finforge
