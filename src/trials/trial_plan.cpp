#include "trials/trial_plan.h"

#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/json_reader.h"
#include "core/random.h"
#include "core/svg_plot.h"
#include "core/thread_pool.h"
#include "materials/material_match.h"
#include "materials/speed_interval.h"
#include "sim/design_io.h"
#include "sim/simulation.h"
#include "trials/tank_resolution.h"
#include "trials/trial_part.h"
#include "trials/trial_statistics.h"

namespace finforge {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::string num(double v, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

// A text cell: a leading = + - @ gets a ' before it, so that no spreadsheet runs it as a formula (the
// sheet reader takes it off again); quoted when it holds a comma, quote or line break.
std::string csv_field(const std::string& text) {
  const bool formula = !text.empty() && std::string("=+-@").find(text[0]) != std::string::npos;
  const std::string s = formula ? "'" + text : text;
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A warning when the closest predicted speeds are too near to be told apart with these replicates.
void check_power(TrialPlan& plan) {
  const auto& fins = plan.fins;
  double closest = 1e300;
  std::size_t a = 0, b = 0;
  for (std::size_t i = 0; i < fins.size(); ++i)
    for (std::size_t j = i + 1; j < fins.size(); ++j) {
      const double d = std::abs(fins[i].predicted_cm_s - fins[j].predicted_cm_s);
      if (d < closest) closest = d, a = i, b = j;
    }
  if (fins.size() < 2) return;
  const double sd = plan.def.assumed_sd_m_s * 100.0;
  const double power = two_sample_power(closest, sd, plan.def.replicates);
  if (power >= 0.8) return;
  const int needed = replicates_for_power(closest, sd);
  plan.warnings.push_back("fins " + fins[a].id + " and " + fins[b].id + " are predicted only " +
                          num(closest, 3) + " cm/s apart: with " + std::to_string(plan.def.replicates) +
                          " replicates and sd " + num(sd, 3) + " cm/s the power to tell them apart is " +
                          num(power, 2) + "; " +
                          (needed >= 10000 ? std::string("no practical number of replicates")
                                           : std::to_string(needed) + " replicates") +
                          " would reach 0.8 (two-sided t test, alpha 0.05)");
}

// "A" .. "Z", "AA", "AB", ...
std::string letters(std::size_t i) {
  std::string s;
  for (std::size_t k = i + 1; k > 0; k = (k - 1) / 26)
    s.insert(s.begin(), static_cast<char>('A' + (k - 1) % 26));
  return s;
}

void assign_codes(TrialPlan& plan) {
  const std::vector<std::string> codes = blind_codes(plan.fins.size(), plan.def.seed);
  for (std::size_t i = 0; i < plan.fins.size(); ++i) plan.fins[i].code = codes[i];
}

// Calibrated designs carry the interval of their prediction.
void add_intervals(TrialPlan& plan, const MaterialDatabase& db) {
  ThreadPool pool(resolve_thread_count(plan.def.threads));
  for (PlannedFin& f : plan.fins) {
    if (!f.design.calibration) continue;
    const SpeedInterval s = predict_speed_interval(db, f.design, pool);
    f.predicted_low_95_cm_s = s.low_cm_s;
    f.predicted_high_95_cm_s = s.high_cm_s;
  }
}

}  // namespace

std::vector<std::string> blind_codes(std::size_t fins, std::uint64_t seed) {
  const auto order = block_orders(static_cast<int>(fins), 1, seed ^ 0xb11dULL).front();
  std::vector<std::string> codes(fins);
  for (std::size_t i = 0; i < fins; ++i) codes[order[i]] = letters(i);
  return codes;
}

const std::string& sheet_label(const TrialPlan& plan, const PlannedFin& fin) {
  return plan.def.blind && !fin.code.empty() ? fin.code : fin.id;
}

void validate(const TrialPlanDef& d) {
  if (d.replicates < 1 || d.replicates > 100)
    throw InputError("--replicates: " + std::to_string(d.replicates) +
                     " is out of range (expected 1 .. 100)");
  if (!(d.distance_m > 0))
    throw InputError("--distance: " + num(d.distance_m) + " m is not positive (expected > 0)");
  if (!(d.settle_s >= 0) || d.settle_s > 600)
    throw InputError("--settle: " + num(d.settle_s) + " s is out of range (expected 0 .. 600 s)");
  if (!(d.tank_length_m >= 0) || !std::isfinite(d.tank_length_m))
    throw InputError("--tank-length: " + num(d.tank_length_m) + " m is not a length (expected > 0)");
  if (!(d.assumed_sd_m_s > 0))
    throw InputError("--sd: " + num(d.assumed_sd_m_s * 100) + " cm/s is not positive");
}

FinDesign timed_as_in_the_tank(FinDesign d, const TrialPlanDef& def) {
  const double f = d.gait.frequency_hz;
  const long settle_cycles = static_cast<long>(std::ceil(def.settle_s * f - 1e-9));
  const int timed_cycles = std::max(1, static_cast<int>(std::lround(kTimedWindowS * f)));
  d.simulation.duration_s = static_cast<double>(settle_cycles + timed_cycles) / f;
  d.simulation.steady_cycles = timed_cycles;
  return d;
}

std::vector<std::vector<int>> block_orders(int fins, int replicates, std::uint64_t seed) {
  std::vector<std::vector<int>> orders;
  for (int b = 0; b < replicates; ++b) {
    std::vector<int> order(fins);
    for (int i = 0; i < fins; ++i) order[i] = i;
    SeededEngine engine(derive_run_seed(seed, b));
    for (int i = fins - 1; i > 0; --i)
      std::swap(order[i], order[engine.index(static_cast<std::size_t>(i) + 1)]);
    orders.push_back(order);
  }
  return orders;
}

TrialPlan make_trial_plan(const std::vector<std::string>& files, const TrialPlanDef& def,
                          const MaterialDatabase& db) {
  validate(def);
  if (files.empty()) throw InputError("designs: none given (expected at least one design file)");
  TrialPlan plan;
  plan.def = def;
  std::vector<FinDesign> designs;
  for (const std::string& f : files) designs.push_back(timed_as_in_the_tank(read_design_file(f, &db), def));
  if (def.converged) {
    ThreadPool pool(resolve_thread_count(def.threads));
    designs = converged_for_the_tank(std::move(designs), pool, def.interrupt);
  }
  std::set<std::string> ids;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::string& f = files[k];
    PlannedFin fin;
    fin.design_file = f;
    fin.design = designs[k];
    std::string id = std::filesystem::path(f).stem().string();
    // The fin's name goes into the sheet, the key, the figures and file names: a plain name only.
    check_plain_name(id, "designs: " + clip_for_message(f) + ": the fin's name");
    for (int k = 2; ids.count(id) > 0; ++k)
      id = std::filesystem::path(f).stem().string() + "_" + std::to_string(k);
    ids.insert(id);
    fin.id = id;
    // A fin the loaded printer cannot make is planned, with a word: it needs a cartridge change.
    std::set<std::string> codes{fin.design.fin.material.code};
    for (const FinBand& b : fin.design.fin.bands) codes.insert(b.material.code);
    for (const std::string& code : codes)
      if (const Material* m = code.empty() ? nullptr : db.find(code); m && !db.unjettable_reason(*m).empty())
        plan.warnings.push_back(fin.id + ": " + db.unjettable_reason(*m) +
                                ": print it after a cartridge change (or plan with --resins)");
    const PartDescription part = describe_part(db, fin.design);
    fin.part = part_text(part);
    fin.resins = part.resins;
    if (!fin.design.fin.material.code.empty())
      fin.material_name = db.at(fin.design.fin.material.code, f + ": fin.material").name;
    if (printed_from_database(db, fin.design)) {
      const PartSpeedRange r = part_speed_range(db, fin.design, def.threads, def.interrupt);
      fin.predicted_cm_s = r.nominal_cm_s;
      fin.predicted_min_cm_s = r.min_cm_s;
      fin.predicted_max_cm_s = r.max_cm_s;
      if (!r.all_valid)
        plan.warnings.push_back(fin.id +
                                ": a simulation over the modulus range and thickness error diverged");
      std::string warning;
      printable_thickness(db.printer(), std::min(part.root_thickness_m, part.tip_thickness_m),
                          part.widest_span_m, warning);
      if (!warning.empty()) plan.warnings.push_back(fin.id + ": " + warning);
    } else {
      const SimulationResult r = simulate(make_model(fin.design));
      fin.predicted_cm_s = fin.predicted_min_cm_s = fin.predicted_max_cm_s = r.steady_speed_m_s * 100.0;
      plan.warnings.push_back(fin.id +
                              ": the design names no material, so no speed range (bind one with "
                              "`finforge materials apply`)");
    }
    fin.expected_time_s = fin.predicted_cm_s > 0 ? def.distance_m / (fin.predicted_cm_s / 100.0) : 0.0;
    fin.tank_needed_m = tank_needed_m(def, fin);
    plan.fins.push_back(std::move(fin));
    if (def.progress != nullptr) (*def.progress)(plan.fins.size(), files.size());
  }
  check_tank(plan);
  if (def.blind) assign_codes(plan);
  const auto orders = block_orders(static_cast<int>(plan.fins.size()), def.replicates, def.seed);
  int trial = 1;
  for (int b = 0; b < def.replicates; ++b)
    for (const int f : orders[b]) plan.trials.push_back({trial++, b + 1, plan.fins[f].id});
  add_intervals(plan, db);
  check_power(plan);
  return plan;
}

nlohmann::json plan_to_json(const TrialPlan& p) {
  nlohmann::json j;
  j["format"] = "finforge-trial-plan-1";
  j["finforge_version"] = FINFORGE_VERSION;
  j["design"] = "randomised complete block: every block swims every fin once, in an order shuffled per block";
  j["replicates"] = p.def.replicates;
  j["seed"] = p.def.seed;
  j["distance_m"] = p.def.distance_m;
  j["settle_s"] = p.def.settle_s;
  j["assumed_sd_cm_s"] = p.def.assumed_sd_m_s * 100.0;
  if (p.def.tank_length_m > 0) j["tank_length_m"] = p.def.tank_length_m;
  if (!p.def.tab.empty()) j["tab"] = p.def.tab;
  j["predicted_speed"] = "mean speed over whole tail-beat cycles from the settle on (the timed window), cm/s";
  j["fins"] = nlohmann::json::array();
  if (p.def.blind) j["blind"] = true;  // absent: the open plans of before, unchanged
  if (p.def.converged) j["converged"] = true;
  for (const auto& f : p.fins) {
    j["fins"].push_back({{"fin", f.id},
                         {"design_file", f.design_file},
                         {"material", f.design.fin.material.code},
                         {"material_name", f.material_name},
                         {"predicted_speed_cm_s", f.predicted_cm_s},
                         {"predicted_min_cm_s", f.predicted_min_cm_s},
                         {"predicted_max_cm_s", f.predicted_max_cm_s},
                         {"expected_time_s", f.expected_time_s},
                         {"part", f.part},
                         {"resins", f.resins},
                         {"tank_needed_m", f.tank_needed_m},
                         {"design", design_to_json(f.design)}});
    if (p.def.blind) j["fins"].back()["code"] = f.code;
    if (f.design.calibration)
      j["fins"].back()["predicted_95_cm_s"] = {f.predicted_low_95_cm_s, f.predicted_high_95_cm_s};
  }
  j["trials"] = nlohmann::json::array();
  for (const auto& t : p.trials)
    j["trials"].push_back({{"trial", t.trial}, {"block", t.block}, {"fin", t.fin}});
  j["warnings"] = p.warnings;
  return j;
}

namespace {

// The plan's settings; absent keys keep the defaults (an absent "blind": the open plans of before).
void read_plan_def(JsonObjectReader& r, TrialPlanDef& def) {
  r.integer("replicates", def.replicates);
  long long seed = 1;
  r.integer("seed", seed);
  def.seed = static_cast<std::uint64_t>(seed);
  r.number("distance_m", def.distance_m);
  r.number("settle_s", def.settle_s);
  r.number("assumed_sd_cm_s", def.assumed_sd_m_s, 0.01);
  r.number("tank_length_m", def.tank_length_m);
  r.string("tab", def.tab);
  def.blind = false;
  r.boolean("blind", def.blind);
  r.boolean("converged", def.converged);
}

}  // namespace

TrialPlan plan_from_json(const nlohmann::json& doc, const std::string& source,
                         const MaterialCatalogue* catalogue) {
  TrialPlan p;
  JsonObjectReader r(doc, source);
  std::string text;
  r.string("format", text);
  if (text != "finforge-trial-plan-1")
    throw InputError(r.field("format") + ": '" + text +
                     "' is not a trial plan (expected finforge-trial-plan-1)");
  for (const char* ignored : {"finforge_version", "design", "predicted_speed"}) r.string(ignored, text);
  read_plan_def(r, p.def);
  const nlohmann::json* fins = r.child("fins");
  const nlohmann::json* trials = r.child("trials");
  if (fins == nullptr || !fins->is_array() || fins->empty())
    throw InputError(r.field("fins") + ": missing or empty");
  if (trials == nullptr || !trials->is_array()) throw InputError(r.field("trials") + ": missing");
  if (const nlohmann::json* w = r.child("warnings"); w != nullptr && w->is_array())
    for (const auto& s : *w)
      if (s.is_string()) p.warnings.push_back(s.get<std::string>());
  r.reject_unknown_keys();
  for (std::size_t i = 0; i < fins->size(); ++i) {
    JsonObjectReader f((*fins)[i], r.field("fins[" + std::to_string(i) + "]"));
    PlannedFin fin;
    f.string("fin", fin.id);
    f.string("design_file", fin.design_file);
    f.string("material", text);
    f.string("material_name", fin.material_name);
    f.number("predicted_speed_cm_s", fin.predicted_cm_s);
    f.number("predicted_min_cm_s", fin.predicted_min_cm_s);
    f.number("predicted_max_cm_s", fin.predicted_max_cm_s);
    f.number("expected_time_s", fin.expected_time_s);
    f.string("part", fin.part);
    f.number("tank_needed_m", fin.tank_needed_m);
    if (const nlohmann::json* resins = f.child("resins"); resins != nullptr && resins->is_array())
      for (const auto& code : *resins)
        if (code.is_string()) fin.resins.push_back(code.get<std::string>());
    f.string("code", fin.code);
    if (p.def.blind && fin.code.empty())
      throw InputError(f.field("code") + ": missing (expected a blind fin's code)");
    if (const nlohmann::json* ci = f.child("predicted_95_cm_s"); ci != nullptr) {
      if (!ci->is_array() || ci->size() != 2 || !(*ci)[0].is_number() || !(*ci)[1].is_number())
        throw InputError(f.field("predicted_95_cm_s") + ": expected [low, high] in cm/s");
      fin.predicted_low_95_cm_s = (*ci)[0].get<double>();
      fin.predicted_high_95_cm_s = (*ci)[1].get<double>();
    }
    const nlohmann::json* design = f.child("design");
    if (design == nullptr) throw InputError(f.field("design") + ": missing");
    fin.design = design_from_json(*design, f.field("design"), catalogue);
    f.reject_unknown_keys();
    p.fins.push_back(std::move(fin));
  }
  std::set<int> numbers;
  for (std::size_t i = 0; i < trials->size(); ++i) {
    JsonObjectReader t((*trials)[i], r.field("trials[" + std::to_string(i) + "]"));
    PlannedTrial trial;
    t.integer("trial", trial.trial);
    t.integer("block", trial.block);
    t.string("fin", trial.fin);
    t.reject_unknown_keys();
    if (trial.trial < 1 || !numbers.insert(trial.trial).second)
      throw InputError(t.field("trial") + ": " + std::to_string(trial.trial) +
                       (trial.trial < 1 ? " is not a trial number" : " appears twice") +
                       " (expected each trial numbered once, from 1)");
    if (std::none_of(p.fins.begin(), p.fins.end(), [&](const PlannedFin& f) { return f.id == trial.fin; }))
      throw InputError(t.field("fin") + ": '" + trial.fin + "' is not a fin of the plan");
    p.trials.push_back(trial);
  }
  if (p.trials.empty()) throw InputError(r.field("trials") + ": [] is empty (expected the planned trials)");
  return p;
}

const std::vector<std::string>& plan_csv_columns(bool blind) {
  static const std::vector<std::string> blind_columns = {
      "trial",    "block",    "fin",        "frequency_hz",    "amplitude_deg",
      "bias_deg", "settle_s", "distance_m", "measured_time_s", "measured_distance_m",
      "notes"};
  if (blind) return blind_columns;
  static const std::vector<std::string> columns = {"trial",
                                                   "block",
                                                   "fin",
                                                   "material",
                                                   "length_cm",
                                                   "height_cm",
                                                   "thickness_mm",
                                                   "frequency_hz",
                                                   "amplitude_deg",
                                                   "bias_deg",
                                                   "settle_s",
                                                   "distance_m",
                                                   "predicted_speed_cm_s",
                                                   "predicted_min_cm_s",
                                                   "predicted_max_cm_s",
                                                   "expected_time_s",
                                                   "measured_time_s",
                                                   "measured_distance_m",
                                                   "notes"};
  return columns;
}

std::string plan_to_csv(const TrialPlan& p) {
  std::ostringstream o;
  const auto& columns = plan_csv_columns(p.def.blind);
  for (std::size_t i = 0; i < columns.size(); ++i) o << (i ? "," : "") << columns[i];
  o << '\n';
  for (const auto& t : p.trials) {
    const PlannedFin& f = *std::find_if(p.fins.begin(), p.fins.end(), [&](auto& x) { return x.id == t.fin; });
    if (p.def.blind) {
      const GaitDef& g = f.design.gait;
      o << t.trial << ',' << t.block << ',' << csv_field(f.code) << ',' << num(g.frequency_hz) << ','
        << num(g.amplitude_rad * kDeg) << ',' << num(g.bias_rad * kDeg) << ',' << num(p.def.settle_s) << ','
        << num(p.def.distance_m) << ",,,\n";
      continue;
    }
    const FinDesign& d = f.design;
    o << t.trial << ',' << t.block << ',' << csv_field(f.id) << ',' << csv_field(d.fin.material.code) << ','
      << num(d.fin.length_m * 100) << ',' << num(d.fin.height_m * 100) << ',' << num(d.fin.thickness_m * 1e3)
      << ',' << num(d.gait.frequency_hz) << ',' << num(d.gait.amplitude_rad * kDeg) << ','
      << num(d.gait.bias_rad * kDeg) << ',' << num(p.def.settle_s) << ',' << num(p.def.distance_m) << ','
      << num(f.predicted_cm_s) << ',' << num(f.predicted_min_cm_s) << ',' << num(f.predicted_max_cm_s) << ','
      << num(f.expected_time_s) << ",,,\n";
  }
  return o.str();
}

void write_trial_plan(const TrialPlan& plan, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path d(dir);
  // Design paths relative to the plan's folder: the same plan written anywhere has the same bytes.
  TrialPlan relative = plan;
  for (PlannedFin& f : relative.fins)
    f.design_file =
        std::filesystem::absolute(f.design_file).lexically_relative(std::filesystem::absolute(d)).string();
  write_file_atomically((d / "plan.json").string(), plan_to_json(relative).dump(2) + "\n");
  write_file_atomically((d / "plan.csv").string(), plan_to_csv(plan));
  write_file_atomically((d / "sheet.html").string(),
                        plan.def.blind ? blind_sheet_html(plan) : plan_to_html(plan));
  if (plan.def.blind) write_file_atomically((d / "key.html").string(), key_sheet_html(plan));
}

std::string plan_to_html(const TrialPlan& p) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>finforge trial "
       "sheet</title>\n"
       "<style>@page{size:A4 landscape;margin:12mm}body{font-family:sans-serif;font-size:11px}"
       "table{border-collapse:collapse;width:100%}td,th{border:1px solid #444;padding:4px "
       "5px;text-align:left}"
       "td.fill{min-width:70px}tr{page-break-inside:avoid}.head td{border:none;padding:6px 8px 6px 0}"
       ".line{display:inline-block;min-width:150px;border-bottom:1px solid #000}</style></head><body>\n";
  o << "<h1>Test-tank trial sheet</h1>\n<table class=\"head\"><tr><td>Date: <span class=\"line\"></span></td>"
       "<td>Operator: <span class=\"line\"></span></td><td>Water temperature (&deg;C): <span "
       "class=\"line\"></span>"
       "</td></tr><tr><td>Servo settings checked (frequency, amplitude, bias): <span "
       "class=\"line\"></span></td>"
       "<td>Battery voltage (V): <span class=\"line\"></span></td><td>Robot / tank: <span "
       "class=\"line\"></span>"
       "</td></tr></table>\n";
  o << "<p>" << p.def.replicates
    << " blocks; every block swims every fin once in the order below (randomised, seed " << p.def.seed
    << "). Let the fish swim " << num(p.def.settle_s) << " s before timing, then time "
    << num(p.def.distance_m) << " m. Predicted speeds are the simulator's mean speeds over the first "
    << num(kTimedWindowS)
    << " s of timing (range over every band's modulus range and the printer's thickness error).</p>\n";
  for (const auto& w : p.warnings) o << "<p><b>Note:</b> " << xml_escape(w) << "</p>\n";
  o << "<table><thead><tr><th>trial</th><th>block</th><th>fin</th><th>part</th>"
       "<th>servo</th><th>predicted cm/s</th><th>expected s</th><th>measured time s</th>"
       "<th>measured distance m</th><th>notes</th></tr></thead><tbody>\n";
  for (const auto& t : p.trials) {
    const PlannedFin& f = *std::find_if(p.fins.begin(), p.fins.end(), [&](auto& x) { return x.id == t.fin; });
    const FinDesign& d = f.design;
    o << "<tr><td>" << t.trial << "</td><td>" << t.block << "</td><td>" << xml_escape(f.id) << "</td><td>"
      << xml_escape(f.part.empty() ? d.fin.material.code : f.part) << "</td><td>"
      << num(d.gait.frequency_hz, 3) << " Hz &plusmn;" << num(d.gait.amplitude_rad * kDeg, 3)
      << "&deg;</td><td>" << num(f.predicted_cm_s, 3) << " (" << num(f.predicted_min_cm_s, 3) << "&ndash;"
      << num(f.predicted_max_cm_s, 3) << ")</td><td>" << num(f.expected_time_s, 3)
      << "</td><td class=\"fill\"></td><td class=\"fill\"></td>"
      << "<td class=\"fill\" style=\"min-width:160px\"></td></tr>\n";
  }
  o << "</tbody></table>\n<p>Enter the results in plan.csv (measured_time_s, measured_distance_m, notes) and "
       "run "
       "<code>finforge trials analyze plan.json plan.csv</code>.</p>\n</body></html>\n";
  return o.str();
}

}  // namespace finforge
