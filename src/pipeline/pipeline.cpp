#include "pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <numbers>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/json_reader.h"
#include "core/output_lock.h"
#include "core/progress.h"
#include "core/thread_pool.h"
#include "evolve/evolution_runner.h"
#include "pipeline/number_text.h"
#include "pipeline/pipeline_report.h"
#include "pipeline/pipeline_voxel.h"
#include "sim/design_io.h"
#include "sim/root_strain.h"

namespace finforge {

namespace {

namespace fs = std::filesystem;

std::string str(double v) {
  return number_text(v);
}

nlohmann::json read_state(const fs::path& dir) {
  const fs::path path = dir / "pipeline_state.json";
  if (!fs::exists(path)) return {{"completed", nlohmann::json::array()}};
  nlohmann::json state = read_json_file(path.string());
  const auto strings = [](const nlohmann::json& j) {
    return j.is_array() && std::all_of(j.begin(), j.end(), [](const auto& x) { return x.is_string(); });
  };
  if (!state.is_object() || !strings(state.value("completed", nlohmann::json())) ||
      !state.value("settings", nlohmann::json::object()).is_object() ||
      !state.value("warnings", nlohmann::json::object()).is_object())
    throw InputError(path.string() +
                     ": not a finforge pipeline state (expected the file a run wrote; "
                     "--overwrite starts the run again)");
  return state;
}

bool stage_done(const nlohmann::json& state, const std::string& stage) {
  const auto& done = state["completed"];
  return std::find(done.begin(), done.end(), stage) != done.end();
}

// What each stage's outputs depend on, as recorded in the state file: a resume after a change re-runs
// from the first stage whose settings changed.
nlohmann::json stage_settings(const PipelineDef& p) {
  const auto section = [&](const char* key) {
    return p.source.contains(key) ? p.source[key] : nlohmann::json();
  };
  return {{"evolve", experiment_to_json(p.experiment)},
          {"match", section("match")},
          {"export", section("export")},
          {"trials", section("trials")},
          {"report", section("description")}};
}

// Drops the stages from the first one whose settings changed since the state was written; returns
// its name, or "" when nothing changed (or the state predates recorded settings).
std::string forget_changed_stages(nlohmann::json& state, const nlohmann::json& settings) {
  if (!state.contains("settings")) return "";
  std::string first;
  for (const std::string& stage : pipeline_stages())
    if (first.empty() && state["settings"].value(stage, nlohmann::json()) != settings[stage]) first = stage;
  if (first.empty()) return "";
  const auto& stages = pipeline_stages();
  const auto from = std::find(stages.begin(), stages.end(), first);
  nlohmann::json kept = nlohmann::json::array();
  for (const auto& done : state["completed"])
    if (std::find(stages.begin(), from, done.get<std::string>()) != from) kept.push_back(done);
  state["completed"] = kept;
  return first;
}

// A stage that fails leaves none of its outputs behind (the earlier stages' stay): a reader never
// mistakes half a stage for a result. The evolution keeps its checkpoint, which --resume carries on.
// Removes what a failed stage wrote: the files under its folder written since it started, and the folder
// if that empties it. Anything older (a file of the user's put there) is kept: finforge deletes only its own.
void discard_partial_outputs(const fs::path& dir, const std::string& stage, fs::file_time_type since) {
  std::error_code ec;
  const auto remove_if_new = [&](const fs::path& f) {
    if (fs::is_regular_file(fs::symlink_status(f, ec)) && fs::last_write_time(f, ec) >= since)
      fs::remove(f, ec);
  };
  const fs::path folder = dir / (stage == "report" ? "report" : stage);
  if (stage == "report") remove_if_new(dir / "report.html");
  if (stage == "evolve" || !fs::is_directory(fs::symlink_status(folder, ec))) return;  // evolve: resumable
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(folder, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    files.push_back(it->path());
  for (const auto& f : files) remove_if_new(f);
  for (auto f = files.rbegin(); f != files.rend(); ++f)
    if (fs::is_directory(fs::symlink_status(*f, ec)) && fs::is_empty(*f, ec)) fs::remove(*f, ec);
  if (fs::is_empty(folder, ec)) fs::remove(folder, ec);
}

void mark_done(nlohmann::json& state, const std::string& stage, const std::vector<std::string>& warnings,
               const fs::path& dir) {
  state["completed"].push_back(stage);
  state["warnings"][stage] = warnings;
  write_file_atomically((dir / "pipeline_state.json").string(), state.dump(2) + "\n");
}

// ---- the stages; each reads what the earlier ones wrote, so that any of them can be resumed ----

void stage_evolve(const PipelineDef& p, const PipelineOptions& o, const fs::path& dir) {
  EvolutionOptions e;
  e.out_dir = (dir / "evolve").string();
  e.threads = resolve_thread_count(p.threads);
  e.resume = o.resume && fs::exists(dir / "evolve" / "checkpoint.json");
  e.overwrite = o.overwrite;
  e.make_backend = o.make_backend;
  if (o.on_step_progress)
    e.on_generation = [&](const EvolutionProgress& g) {
      // The rate and the time left, as `evolve` prints them.
      const double rate = g.elapsed_s > 0 ? g.evaluations_done / g.elapsed_s : 0.0;
      const double left = rate > 0 ? (g.evaluations_total - g.evaluations_done) / rate : 0.0;
      std::ostringstream s;
      s << "  generation " << g.generation << "/" << g.generations_total << ": " << g.evaluations_done << "/"
        << g.evaluations_total << " evaluations, " << std::fixed << std::setprecision(0) << rate
        << " eval/s, " << left << " s left, best " << std::defaultfloat << str(g.best_fitness_cm_s)
        << " cm/s";
      o.on_step_progress(s.str());
    };
  run_evolution(p.experiment, e);
}

// The resins the materials are jetted from: the loaded ones where the printer has a state (a slot that
// FLX980 or FLX930 fills is FLX930 on a printer loaded with it), else the fewest that make them all.
std::string joined_resins(const MaterialDatabase& db, const std::vector<const Material*>& materials) {
  std::set<std::string> resins;
  if (db.printer().loaded_resins.empty()) {
    for (const std::string& r : resins_needed(materials)) resins.insert(r);
  } else {
    for (const Material* m : materials)
      for (const std::string& r : db.resins_for(*m)) resins.insert(r);
  }
  std::string out;
  for (const auto& r : resins) {
    const Material* m = db.find(r);
    out += (out.empty() ? "" : " and ") + r + (m ? " (" + m->name + ")" : "");
  }
  return out;
}

// A graded fin's bands are database materials already (its genome picks them from one resin pair):
// nothing to match, the bands are recorded.
void record_graded_bands(const MaterialDatabase& db, const FinDesign& best, const fs::path& dir) {
  nlohmann::json bands = nlohmann::json::array();
  double start = 0.0;
  for (const FinBand& b : best.fin.bands) {
    const Material& m = db.at(b.material.code, "fin.bands.material");
    bands.push_back({{"code", m.code},
                     {"name", m.name},
                     {"start_fraction", start},
                     {"end_fraction", b.end_fraction},
                     {"modulus_min_mpa", m.bending_modulus()->min / 1e6},
                     {"modulus_max_mpa", m.bending_modulus()->max / 1e6}});
    start = b.end_fraction;
  }
  FinDesign printable = best;
  printable.description =
      "Evolved shaped, graded fin, printed as evolved: every band is a database material of " +
      joined_resins(db, blade_materials(db, best)) + ".";
  fs::create_directories(dir / "match");
  const nlohmann::json j = {{"graded", true},
                            {"chosen", best.fin.bands.front().material.code},
                            {"bands", bands},
                            {"matches", nlohmann::json::array()}};
  write_file_atomically((dir / "match" / "matches.json").string(), j.dump(2) + "\n");
  write_design_file((dir / "match" / "printable_design.json").string(), printable);
}

void stage_match(const PipelineDef& p, const PipelineOptions& o, const fs::path& dir,
                 std::vector<std::string>& warnings) {
  const MaterialDatabase& db = *p.database;
  const FinDesign best = read_design_file((dir / "evolve" / "best_design.json").string(), &db);
  ProgressMeter meter("  match", "simulations",
                      [&](const std::string& line, bool) { o.on_step_progress(line); });
  const BatchProgress progress = std::ref(meter);
  if (!best.fin.voxel_field.empty()) {
    record_voxel_field(p, best, dir, o.on_step_progress ? &progress : nullptr);
    return;
  }
  if (is_graded(best.fin)) {
    record_graded_bands(db, best, dir);
    return;
  }
  MatchReport report = rank_materials(db, best.fin.material.youngs_modulus_pa);
  MatchOptions options = p.match;
  options.threads = p.threads;
  if (o.on_step_progress) options.progress = &progress;
  predict_matches(db, best, options, report);
  if (!report.warning.empty()) warnings.push_back("match: " + report.warning);
  // The first in the ranking that prints at its stiffness-matched thickness, else the first (ranked by
  // speed, every match prints at its own fastest thickness: the first).
  const auto chosen = std::find_if(report.matches.begin(), report.matches.end(),
                                   [](const MaterialMatch& m) { return m.thickness_warning.empty(); });
  const MaterialMatch& pick = chosen != report.matches.end() ? *chosen : report.matches.front();
  if (!pick.thickness_warning.empty())
    warnings.push_back("match: " + pick.material->code + ": " + pick.thickness_warning);
  FinDesign printable = bind_material(db, best, *pick.material, false);
  printable.fin.thickness_m = pick.printed_thickness_m;
  std::ostringstream d;
  d << "Evolved fin (" << str(best.fin.material.youngs_modulus_pa / 1e9) << " GPa at "
    << str(best.fin.thickness_m * 1e3) << " mm) bound to " << pick.material->code << " ("
    << pick.material->name << ") at " << str(pick.printed_thickness_m * 1e3) << " mm, "
    << (options.fastest
            ? "the fastest printable fin the simulator predicts on a printer loaded with " + db.loaded_text()
            : std::string("the thickness that keeps its stiffness K = E d h^3/(12 l)"))
    << (pick.thickness_warning.empty() ? "" : " as near as the printer allows") << ".";
  printable.description = d.str();
  // The report's "what printing costs": the fastest grade at the design's own thickness, beside the pick.
  const GradeAtThickness own = fastest_at_design_thickness(db, best, options, report);
  if (report.matches.size() > static_cast<std::size_t>(p.match_top)) report.matches.resize(p.match_top);
  nlohmann::json j = match_report_to_json(report);
  j["chosen"] = pick.material->code;
  j["at_design_thickness"] = {{"thickness_mm", own.thickness_m * 1e3}};
  if (own.material != nullptr)
    j["at_design_thickness"].update(
        {{"code", own.material->code}, {"name", own.material->name}, {"speed_cm_s", own.speed_cm_s}});
  else
    j["at_design_thickness"].update({{"prints", false}, {"why_not", own.why_not}});
  fs::create_directories(dir / "match");
  write_file_atomically((dir / "match" / "matches.json").string(), j.dump(2) + "\n");
  write_design_file((dir / "match" / "printable_design.json").string(), printable);
}

// The tab's material: the configured one when the fin and tab print in one job; else a rigid resin the
// blade is already mixed from (so that fin and tab share the printer's loaded resins).
std::string tab_material_for(const MaterialDatabase& db, const FinDesign& printable, const ExportOptions& o,
                             std::vector<std::string>& warnings) {
  // A voxel stack prints its tab in the field's rigid resin (export/voxel_export.h).
  if (!printable.fin.voxel_field.empty()) return printable.fin.voxel_field.rigid.code;
  const std::string configured = tab_material(db, o).code;  // one the loaded resins jet
  const std::vector<const Material*> blade = blade_materials(db, printable);
  const auto with = [&](const Material* extra) {
    std::vector<const Material*> all = blade;
    all.push_back(extra);
    return all;
  };
  const auto loaded = static_cast<std::size_t>(db.printer().model_materials_loaded);
  if (!o.tab.enabled || resins_needed(with(&db.at(configured, "tab_material"))).size() <= loaded)
    return configured;
  for (const auto& slot : blade.front()->resin_slots())
    for (const std::string& code : slot) {
      const Material* r = db.find(code);
      if (r && r->printable_alone && r->modulus_pa && r->modulus_pa->min > 1e9 &&
          resins_needed(with(r)).size() <= loaded) {
        warnings.push_back(
            "export: the tab is printed in " + code + " (" + r->name + "), a resin " + blade.front()->code +
            " is mixed from, so that fin and tab print in one job (" + configured + " would need " +
            std::to_string(resins_needed(with(&db.at(configured, "tab_material"))).size()) + " resins)");
        return code;
      }
    }
  return configured;
}

// The paper's reference fin: among the materials whose range contains the reference modulus (nearest
// nominal first), the first that prints in one job with the printable fin and its tab.
FinDesign reference_fin(const PipelineDef& p, const FinDesign& printable, const std::string& tab_code) {
  const MaterialDatabase& db = *p.database;
  const MatchReport ranked = rank_materials(db, p.reference_modulus_pa);
  const Material* m = ranked.matches.front().material;
  std::vector<const Material*> plate = blade_materials(db, printable);
  plate.push_back(&db.at(tab_code, "tab_material"));
  for (const MaterialMatch& candidate : ranked.matches) {
    if (!candidate.contains_target) break;
    std::vector<const Material*> with_reference = plate;
    with_reference.push_back(candidate.material);
    if (resins_needed(with_reference).size() <=
        static_cast<std::size_t>(db.printer().model_materials_loaded)) {
      m = candidate.material;
      break;
    }
  }
  FinDesign ref = printable;
  ref.fin = FinDef{};
  ref.fin.segments = printable.fin.segments;
  ref.fin.damping_time_s = printable.fin.damping_time_s;
  ref.fin.thickness_m = p.reference_thickness_m;
  if (!p.reference_at_paper_geometry) {  // the design's planform: only the stiffness differs
    ref.fin.length_m = printable.fin.length_m;
    ref.fin.height_m = printable.fin.height_m;
    ref.fin.span_profile = printable.fin.span_profile;
  }
  ref = bind_material(db, ref, *m, false);
  const FinDef paper;
  const bool paper_planform = ref.fin.length_m == paper.length_m && ref.fin.height_m == paper.height_m &&
                              ref.fin.span_profile.empty();
  ref.description = std::string(paper_planform ? "The paper's reference fin: 8 x 2.5 cm, "
                                               : "The paper's reference fin at this design's planform (" +
                                                     str(ref.fin.length_m * 100) + " cm long, " +
                                                     str(span_at(ref.fin, 0.0) * 100) + " -> " +
                                                     str(span_at(ref.fin, 1.0) * 100) + " cm span), ") +
                    str(p.reference_thickness_m * 1e3) + " mm thick as its printed fins, in " + m->code +
                    " (" + m->name + "), a material whose range contains " +
                    str(p.reference_modulus_pa / 1e9) + " GPa, the paper's simulated optimum.";
  return ref;
}

// A fin beats thousands of times: warn when the predicted surface strain at the clamp passes a quarter of
// the root material's elongation at break (an estimated fatigue margin for elastomers and blends).
void warn_of_root_strain(const MaterialDatabase& db, const FinDesign& printable,
                         std::vector<std::string>& warnings) {
  const Material& root = *blade_materials(db, printable).front();
  if (!root.elongation_at_break) return;
  const RootStrain r = peak_root_strain(printable);
  if (r.strain <= 0.25 * root.elongation_at_break->min) return;
  warnings.push_back("export: the predicted peak bending strain at the clamp is " + str(100 * r.strain) +
                     " % (the root joint's " + str(r.peak_joint_angle_rad * 180 / std::numbers::pi) +
                     " deg over one " + str(r.segment_length_m * 1e3) + " mm segment), over a quarter of " +
                     root.code + "'s elongation at break (" + str(100 * root.elongation_at_break->min) +
                     " .. " + str(100 * root.elongation_at_break->max) +
                     " %): a root bent so far for thousands of beats may tear; a thinner plate strains less");
}

// fin.stl (with its per-material files), fin.3mf, and the trial plate: trial_set.3mf when both fins
// print in one job, else one trial_set_jobN.3mf per job the printer needs; each plate also as one STL per
// fin and material (trial_set_<CODE-OR-NAME>_<MATERIAL>.stl), the Objet Studio way.
void stage_export(const PipelineDef& p, const fs::path& dir, std::vector<std::string>& warnings) {
  const MaterialDatabase& db = *p.database;
  const FinDesign printable = read_design_file((dir / "match" / "printable_design.json").string(), &db);
  ExportOptions options = p.export_options;
  options.tab.material_code = tab_material_for(db, printable, options, warnings);
  const bool voxel = !printable.fin.voxel_field.empty();
  const FinDesign reference =
      reference_fin(p, voxel ? rigid_stand_in(db, printable) : printable, options.tab.material_code);
  fs::create_directories(dir / "export");
  const auto keep = [&](const ExportSummary& s) {
    for (const auto& w : s.warnings) warnings.push_back("export: " + w);
  };
  if (voxel) {  // a voxel print job of its own; the reference fin is a plain part
    export_voxel_blade(p, printable, dir);
    keep(export_3mf({reference}, options, db, (dir / "export" / "reference.3mf").string()));
    write_design_file((dir / "export" / "reference_design.json").string(), reference);
    warnings.push_back(
        "export: the voxel fin prints as a GrabCAD Voxel Print job (export/voxel/, its "
        "discrete levels in export/fin.3mf), the reference fin as a job of its own "
        "(export/reference.3mf)");
    return;
  }
  keep(export_stl(printable, options, db, (dir / "export" / "fin.stl").string(), false));
  keep(export_3mf({printable}, options, db, (dir / "export" / "fin.3mf").string()));
  const std::vector<FinDesign> trial{printable, reference};
  // The plate's objects carry the names the trial sheet uses: blind codes, or the fins' names.
  options.object_names = p.trials.blind ? blind_codes(trial.size(), p.trials.seed)
                                        : std::vector<std::string>{"printable_design", "reference_design"};
  const auto jobs = split_into_jobs(trial, options, db);
  const auto plate_files = [&](const std::vector<FinDesign>& plate, const ExportOptions& o,
                               const std::string& stem) {
    keep(export_3mf(plate, o, db, (dir / "export" / (stem + ".3mf")).string()));
    // The same checks as the 3MF's, so its warnings would only repeat them.
    export_plate_stl(plate, o, db, (dir / "export" / (stem + ".stl")).string(), false);
  };
  if (jobs.size() == 1) {
    plate_files(trial, options, "trial_set");
  } else {
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      std::vector<FinDesign> plate;
      ExportOptions named = options;
      named.object_names.clear();
      for (const std::size_t i : jobs[j])
        plate.push_back(trial[i]), named.object_names.push_back(options.object_names[i]);
      plate_files(plate, named, "trial_set_job" + std::to_string(j + 1));
    }
    warnings.push_back("export: the trial fins need more resins than the " + db.printer().name +
                       " loads at once: " + std::to_string(jobs.size()) +
                       " plates, export/trial_set_job1.3mf .. job" + std::to_string(jobs.size()) +
                       ".3mf, one print job each");
  }
  write_design_file((dir / "export" / "reference_design.json").string(), reference);
  warn_of_root_strain(db, printable, warnings);
}

// The tab as the key shows it: "10 x 3 mm in RGD835, 2 holes of 2 mm, 10 mm apart".
std::string tab_text(const PipelineDef& p, const fs::path& dir) {
  const TabDef& tab = p.export_options.tab;
  if (!tab.enabled) return "none (the blade alone)";
  const MaterialDatabase& db = *p.database;
  const FinDesign printable = read_design_file((dir / "match" / "printable_design.json").string(), &db);
  std::vector<std::string> ignored;
  std::string text = str(tab.length_m * 1e3) + " x " + str(tab.thickness_m * 1e3) + " mm in " +
                     tab_material_for(db, printable, p.export_options, ignored);
  if (tab.hole_count > 0)
    text += ", " + std::to_string(tab.hole_count) + " holes of " + str(tab.hole_diameter_m * 1e3) + " mm, " +
            str(tab.hole_spacing_m * 1e3) + " mm apart";
  return text;
}

void stage_trials(const PipelineDef& p, const fs::path& dir, std::vector<std::string>& warnings) {
  const std::vector<std::string> files = {(dir / "match" / "printable_design.json").string(),
                                          (dir / "export" / "reference_design.json").string()};
  TrialPlanDef def = p.trials;
  def.threads = p.threads;
  def.tab = tab_text(p, dir);
  const TrialPlan plan = make_trial_plan(files, def, *p.database);
  for (const auto& w : plan.warnings) warnings.push_back("trials: " + w);
  write_trial_plan(plan, (dir / "trials").string());
}

}  // namespace

const std::vector<std::string>& pipeline_stages() {
  static const std::vector<std::string> stages = {"evolve", "match", "export", "trials", "report"};
  return stages;
}

PipelineResult run_pipeline(const PipelineDef& p, const PipelineOptions& o) {
  const OutputFolderLock lock(o.out_dir, "--out");
  const fs::path dir(o.out_dir);
  nlohmann::json state = o.resume ? read_state(dir) : nlohmann::json{{"completed", nlohmann::json::array()}};
  const nlohmann::json settings = stage_settings(p);
  if (!o.resume) {
    if (!o.overwrite && fs::exists(dir / "pipeline_state.json") && !read_state(dir)["completed"].empty())
      throw InputError(
          "--out: " + dir.string() +
          " holds an earlier run (expected a new folder, --resume, or --overwrite to start again)");
  } else if (const std::string first = forget_changed_stages(state, settings); !first.empty()) {
    if (o.on_progress)
      o.on_progress("the pipeline changed since the last run: re-running from stage " + first);
    if (first == "evolve") fs::remove_all(dir / "evolve");  // its checkpoint belongs to the old experiment
  }
  state["settings"] = settings;
  write_file_atomically((dir / "pipeline_state.json").string(), state.dump(2) + "\n");
  write_file_atomically((dir / "pipeline.json").string(), p.source.dump(2) + "\n");
  PipelineResult result;
  const auto& stages = pipeline_stages();
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const std::string& stage = stages[i];
    std::ostringstream tag_text;  // not "[" + string: GCC 12 warns falsely (-Wrestrict) on that
    tag_text << '[' << i + 1 << '/' << stages.size() << "] " << stage;
    const std::string tag = tag_text.str();
    if (stage_done(state, stage)) {
      result.stages_skipped.push_back(stage);
      if (o.on_progress) o.on_progress(tag + ": done earlier, skipped");
      continue;
    }
    if (o.on_progress) o.on_progress(tag + " ...");
    const auto start = std::chrono::steady_clock::now();
    // Less 50 ms: the kernel stamps files from a coarse clock, up to a tick behind this one.
    const fs::file_time_type stage_start = fs::file_time_type::clock::now() - std::chrono::milliseconds(50);
    std::vector<std::string> warnings;
    try {
      if (stage == "evolve") stage_evolve(p, o, dir);
      if (stage == "match") stage_match(p, o, dir, warnings);
      if (stage == "export") stage_export(p, dir, warnings);
      if (stage == "trials") stage_trials(p, dir, warnings);
      if (stage == "report")
        result.report_path = write_pipeline_report(p, dir.string(), state, resolve_thread_count(p.threads));
    } catch (const InputError& e) {
      discard_partial_outputs(dir, stage, stage_start);
      throw InputError("stage " + stage + ": " + e.what() + " (fix it and run again with --resume)");
    } catch (const nlohmann::json::exception&) {  // a file an earlier stage wrote, edited or corrupt
      discard_partial_outputs(dir, stage, stage_start);
      throw InputError(
          "stage " + stage +
          ": a file an earlier stage wrote has a field of the wrong type (expected finforge's own "
          "file; --overwrite starts the run again)");
    } catch (const std::exception& e) {
      discard_partial_outputs(dir, stage, stage_start);
      throw std::runtime_error("stage " + stage + ": " + e.what() + " (run again with --resume)");
    }
    mark_done(state, stage, warnings, dir);
    result.stages_run.push_back(stage);
    for (const auto& w : warnings) result.warnings.push_back(w);
    if (o.on_progress) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      o.on_progress(tag + ": done in " + str(s) + " s");
    }
  }
  if (result.report_path.empty()) result.report_path = (dir / "report.html").string();
  return result;
}

}  // namespace finforge
