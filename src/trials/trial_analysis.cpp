#include "trials/trial_analysis.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

#include "core/csv.h"
#include "core/error.h"
#include "core/files.h"
#include "core/json_reader.h"
#include "core/svg_plot.h"
#include "core/thread_pool.h"
#include "optim/nelder_mead.h"
#include "sim/batch.h"
#include "sim/design_fields.h"
#include "sim/design_io.h"
#include "trials/track.h"
#include "trials/trial_statistics.h"

namespace finforge {
namespace {

FinDesign with_coefficients(FinDesign design, double surge_drag, double fin_force_scale) {
  design.body.surge_drag_coefficient = surge_drag;
  design.water.fin_added_mass_coefficient = fin_force_scale;
  return design;
}

double steady_cm_s(const SimulationResult& r) {
  return r.valid ? r.steady_speed_m_s * 100.0 : 0.0;
}

// A text cell finforge wrote with a ' before a leading = + - @ (so a spreadsheet shows it as text,
// not a formula), as it was.
std::string unneutralised(const std::string& cell) {
  return cell.size() > 1 && cell[0] == '\'' && std::string("=+-@").find(cell[1]) != std::string::npos
             ? cell.substr(1)
             : cell;
}

// A decimal number as a spreadsheet writes it ("12.5", "1e-3"): no hex ("0x11" would read as 17), no
// "inf" or "nan".
double positive_number(const std::string& text, const std::string& where, const std::string& expected) {
  double v = 0.0;
  if (!parse_decimal(text, v))
    throw InputError(where + ": '" + text + "' is not a number (expected " + expected + ")");
  if (!(v > 0)) throw InputError(where + ": " + text + " is not positive (expected " + expected + ")");
  return v;
}

// A per-trial covariate (water temperature, battery voltage): any finite decimal number.
double finite_number(const std::string& text, const std::string& where) {
  double v = 0.0;
  if (!parse_decimal(text, v))
    throw InputError(where + ": '" + text + "' is not a number (expected a decimal number, or empty)");
  return v;
}

// A trial measured from a tracked video: the track's path is relative to the sheet's folder; the steady
// window starts the plan's settle time after the track's first point.
// `unit` (the optional track_length_unit column) is that of x and y when the track's header has none.
void read_tracked_speed(const std::string& file, const std::string& unit, const std::string& at,
                        const std::string& sheet, const TrialPlan& plan, MeasuredTrial& t) {
  if (!unit.empty() && unit != "m" && unit != "cm" && unit != "mm")
    throw InputError(at + ", column track_length_unit: '" + clip_for_message(unit, 20) +
                     "' is not a length unit (expected m, cm or mm)");
  const std::filesystem::path path = std::filesystem::path(sheet).parent_path() / file;
  const std::string text = read_regular_file(path.string(), at + ", column track_file", kMaxTrackBytes);
  const Track track = read_track(text, path.string(), {unit, 0.0});
  const TrackSpeed speed = measure_track(track, plan.def.settle_s, path.string());
  t.tracked_speed_cm_s = speed.speed_m_s * 100.0;
  t.tracked_se_cm_s = speed.se_m_s * 100.0;
  t.time_s = speed.window_end_s - speed.window_start_s;
  t.distance_m = speed.speed_m_s * t.time_s;
}

// A print's measured thickness or modulus (`scale`: the column's unit in SI), within the design field's
// range (`key`, fin section); 0 where the cell is empty.
double print_measurement(const std::string& text, const std::string& where, const char* key, double scale,
                         const std::string& expected) {
  if (text.empty()) return 0.0;
  const double v = positive_number(text, where, expected) * scale;
  const DesignField& field = *find_design_field("fin", key);
  const double file_units = v / field.si_per_file;
  if (file_units < field.min || file_units > field.max) {
    std::ostringstream m;
    m << where << ": " << text << " is out of range (expected " << field.min * field.si_per_file / scale
      << " .. " << field.max * field.si_per_file / scale << ")";
    throw InputError(m.str());
  }
  return v;
}

// The row's measurement (a stopwatch time and distance, or a track) and covariates; false: not swum yet.
bool read_measurement(const std::function<std::string(const char*)>& cell, const std::string& at,
                      const std::string& source, const TrialPlan& plan, MeasuredTrial& t) {
  for (const std::string& name : covariate_columns()) {
    const std::string text = cell(name.c_str());
    t.covariates.push_back(text.empty() ? std::numeric_limits<double>::quiet_NaN()
                                        : finite_number(text, at + ", column " + name));
  }
  t.print_thickness_m = print_measurement(cell("print_thickness_mm"), at + ", column print_thickness_mm",
                                          "thickness_mm", 1e-3, "millimetres > 0");
  t.print_modulus_pa = print_measurement(cell("print_modulus_mpa"), at + ", column print_modulus_mpa",
                                         "youngs_modulus_gpa", 1e6, "megapascals > 0");
  const std::string time = cell("measured_time_s"), distance = cell("measured_distance_m");
  t.notes = cell("notes");
  if (const std::string track = cell("track_file"); !track.empty()) {
    if (!time.empty() || !distance.empty())
      throw InputError(at + ", column track_file: given with a stopwatch time (expected one of the two)");
    read_tracked_speed(track, cell("track_length_unit"), at, source, plan, t);
    return true;
  }
  if (time.empty() && distance.empty()) return false;  // not swum yet
  if (time.empty() || distance.empty())
    throw InputError(at + ", column " + (time.empty() ? "measured_time_s" : "measured_distance_m") +
                     ": empty while the other measurement is filled in (expected both or neither)");
  t.time_s = positive_number(time, at + ", column measured_time_s", "seconds > 0");
  t.distance_m = positive_number(distance, at + ", column measured_distance_m", "metres > 0");
  return true;
}

// The plan with each fin as printed where the sheet measured its print (the mean of its rows' values): a
// print's own modulus, anywhere in its grade's range, and its thickness error move a soft fin's speed
// more than the trials' noise does (docs/lab-loop.md). A banded, voxel or tapered fin has no one modulus
// or thickness to measure.
TrialPlan as_printed(const TrialPlan& plan, const std::vector<MeasuredTrial>& trials) {
  TrialPlan out = plan;
  for (PlannedFin& f : out.fins) {
    double h = 0, e = 0;
    int nh = 0, ne = 0;
    for (const MeasuredTrial& t : trials)
      if (t.fin == f.id) {
        if (t.print_thickness_m > 0) h += t.print_thickness_m, ++nh;
        if (t.print_modulus_pa > 0) e += t.print_modulus_pa, ++ne;
      }
    if (nh + ne == 0) continue;
    const FinDef& fin = f.design.fin;
    if (!fin.bands.empty() || !fin.voxel_field.empty() || fin.tip_thickness_m > 0)
      throw InputError("fin " + f.id + ", column " + (nh > 0 ? "print_thickness_mm" : "print_modulus_mpa") +
                       ": the fin is banded, voxel-graded or tapered (expected a uniform fin: one thickness, "
                       "one modulus)");
    if (nh > 0) f.design.fin.thickness_m = h / nh;
    if (ne > 0) f.design.fin.material.youngs_modulus_pa = e / ne;
  }
  return out;
}

// The calibrated design: the fastest measured fin with the fitted coefficients and their uncertainty.
void write_calibrated_design(const TrialPlan& plan, const std::vector<FinResult>& fins, Calibration& c) {
  std::size_t best = 0;
  for (std::size_t i = 0; i < fins.size(); ++i)
    if (fins[i].n > 0 && (fins[best].n == 0 || fins[i].mean_cm_s > fins[best].mean_cm_s)) best = i;
  FinDesign& d = c.calibrated_design;
  d = calibrated(plan.fins[best].design, c);
  std::ostringstream text;
  int measured = 0;
  for (const auto& f : fins) measured += f.n > 0 ? 1 : 0;
  text << "Calibrated by finforge trials analyze to " << measured << " measured fins: body surge drag "
       << c.drag_before << " -> " << c.drag_after << ", fin force scale " << c.thrust_before << " -> "
       << c.thrust_after << "; the fin is " << plan.fins[best].id << " (fastest measured). "
       << plan.fins[best].design.description;
  d.description = text.str();
}

nlohmann::json calibration_json(const Calibration& c) {
  nlohmann::json j{{"surge_drag_coefficient", {{"before", c.drag_before}, {"after", c.drag_after}}},
                   {"fin_added_mass_coefficient", {{"before", c.thrust_before}, {"after", c.thrust_after}}},
                   {"rms_error_cm_s", {{"before", c.rms_before_cm_s}, {"after", c.rms_after_cm_s}}}};
  nlohmann::json fitted = nlohmann::json::array();
  for (const auto& k : c.coefficients)
    fitted.push_back(
        {{"key", k.key}, {"value", k.after}, {"log_sd", k.log_sd}, {"ci95", {k.ci95_low, k.ci95_high}}});
  nlohmann::json candidates = nlohmann::json::array();
  for (const auto& m : c.candidates)
    candidates.push_back({{"coefficients", m.keys},
                          {"weighted_rss_cm2_s2", m.weighted_rss},
                          {"aicc", std::isnan(m.aicc) ? nlohmann::json(nullptr) : nlohmann::json(m.aicc)}});
  j["uncertainty"] = {
      {"method", c.calibrated_design.calibration ? c.calibrated_design.calibration->method : ""},
      {"fitted", fitted},
      {"correlation", c.coefficients.size() >= 2 ? nlohmann::json(c.correlation) : nullptr},
      {"most_correlated", c.correlated},
      {"residual_dof", c.residual_dof},
      {"model_gap_fraction", c.model_gap_fraction},
      {"selection", c.selection},
      {"candidates", candidates},
      {"warnings", c.warnings}};
  return j;
}

}  // namespace

double steady_speed_cm_s(const FinDesign& design, double surge_drag, double fin_force_scale) {
  return steady_cm_s(simulate(make_model(with_coefficients(design, surge_drag, fin_force_scale))));
}

std::vector<MeasuredTrial> read_filled_sheet(const std::string& csv_text, const std::string& source,
                                             const TrialPlan& plan) {
  const std::string csv = normalised_csv_text(csv_text);
  std::istringstream in(csv);
  std::string line;
  if (!std::getline(in, line)) throw InputError(source + ": empty (expected the header of plan.csv)");
  const std::vector<std::string> header = split_csv(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) column[trim(header[i])] = i;
  for (const char* needed : {"trial", "fin", "measured_time_s", "measured_distance_m", "notes"})
    if (column.count(needed) == 0)
      throw InputError(source + ": line 1: column " + needed +
                       " is missing (expected the columns of plan.csv)");
  std::map<int, const PlannedTrial*> planned;
  for (const auto& t : plan.trials) planned[t.trial] = &t;
  std::map<int, int> seen_on;
  std::vector<MeasuredTrial> out;
  for (int number = 2; std::getline(in, line); ++number) {
    if (trim(line).empty() || trim(line) == "\r") continue;
    bool open_quote = false;
    const std::vector<std::string> cells = split_csv(line, &open_quote);
    const std::string at = source + ": line " + std::to_string(number);
    if (open_quote) throw InputError(at + ": a quote is not closed (expected \"...\" around a cell)");
    if (cells.size() > header.size())
      throw InputError(at + ": " + std::to_string(cells.size()) + " cells under " +
                       std::to_string(header.size()) +
                       " columns (expected one cell a column: a decimal comma such as 101,99 must be "
                       "written 101.99 or quoted)");
    // "" for an optional column the sheet does not have.
    const auto cell = [&](const char* name) {
      const auto i = column.find(name);
      return i != column.end() && i->second < cells.size() ? unneutralised(trim(cells[i->second]))
                                                           : std::string();
    };
    MeasuredTrial t;
    t.line = number;
    const std::string trial_text = cell("trial");
    std::size_t used = 0;
    try {
      t.trial = std::stoi(trial_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != trial_text.size())
      throw InputError(at + ", column trial: '" + trial_text + "' is not a trial number");
    const auto p = planned.find(t.trial);
    if (p == planned.end())
      throw InputError(at + ", column trial: " + trial_text + " is not a trial of the plan (expected 1 .. " +
                       std::to_string(plan.trials.size()) + ")");
    if (const auto s = seen_on.find(t.trial); s != seen_on.end())
      throw InputError(at + ", column trial: " + trial_text + " appears again (first on line " +
                       std::to_string(s->second) + ")");
    seen_on[t.trial] = number;
    // A blind sheet names the fin by its code: decoded here.
    const PlannedFin& fin = *std::find_if(plan.fins.begin(), plan.fins.end(),
                                          [&](const PlannedFin& f) { return f.id == p->second->fin; });
    const std::string label = cell("fin");
    if (label != sheet_label(plan, fin))
      throw InputError(at + ", column fin: '" + label + "' but trial " + trial_text + " of the plan swims '" +
                       sheet_label(plan, fin) + "' (the sheet does not match the plan)");
    t.fin = fin.id;
    t.block = p->second->block;
    if (read_measurement(cell, at, source, plan, t)) out.push_back(t);
  }
  return out;
}

TrialAnalysis analyze_trials(const TrialPlan& plan, const std::vector<MeasuredTrial>& trials,
                             const AnalysisOptions& options) {
  TrialAnalysis a;
  std::map<int, bool> filled;
  for (const auto& t : trials) filled[t.trial] = true;
  for (const auto& t : plan.trials)
    if (!filled.count(t.trial)) a.missing_trials.push_back(t.trial);
  std::vector<double> predicted, measured;
  double log_ratio_sum = 0.0;
  int with_ratio = 0;
  for (const PlannedFin& f : plan.fins) {
    std::vector<double> speeds;
    for (const auto& t : trials)
      if (t.fin == f.id) speeds.push_back(t.speed_cm_s());
    const Summary s = summarize(speeds);
    FinResult r{
        f.id, s.n, s.mean, s.sd, s.ci95_half, f.predicted_cm_s, f.predicted_min_cm_s, f.predicted_max_cm_s,
        0.0};
    if (s.n > 0 && f.predicted_cm_s > 0) {
      r.ratio = s.mean / f.predicted_cm_s;
      log_ratio_sum += std::log(r.ratio);
      ++with_ratio;
    }
    if (s.n > 0) {
      predicted.push_back(f.predicted_cm_s);
      measured.push_back(s.mean);
    }
    a.fins.push_back(r);
  }
  fit_model(trials, plan, a);
  a.spearman = spearman(predicted, measured);
  a.overall_ratio = with_ratio > 0 ? std::exp(log_ratio_sum / with_ratio) : 0.0;
  if (options.calibrate) {
    FinMeans data;
    for (const FinResult& f : a.fins) {
      data.mean_cm_s.push_back(f.mean_cm_s);
      data.sd_cm_s.push_back(f.sd_cm_s);
      data.n.push_back(f.n);
    }
    calibrate(as_printed(plan, trials), data, options.fit_thrust ? "drag+thrust" : options.coefficients,
              options.threads, a.calibration, options.interrupt, options.progress);
    if (a.calibration.done) write_calibrated_design(plan, a.fins, a.calibration);
  }
  return a;
}

nlohmann::json analysis_to_json(const TrialAnalysis& a) {
  nlohmann::json j;
  j["fins"] = nlohmann::json::array();
  for (std::size_t i = 0; i < a.fins.size(); ++i) {
    const FinResult& f = a.fins[i];
    nlohmann::json row{{"fin", f.fin},
                       {"n", f.n},
                       {"predicted_speed_cm_s", f.predicted_cm_s},
                       {"predicted_min_cm_s", f.predicted_min_cm_s},
                       {"predicted_max_cm_s", f.predicted_max_cm_s}};
    row["mean_speed_cm_s"] = f.n > 0 ? nlohmann::json(f.mean_cm_s) : nlohmann::json(nullptr);
    row["sd_cm_s"] = f.n > 1 ? nlohmann::json(f.sd_cm_s) : nlohmann::json(nullptr);
    row["ci95_cm_s"] = f.n > 1 ? nlohmann::json(f.ci95_cm_s) : nlohmann::json(nullptr);
    row["measured_over_predicted"] = f.ratio > 0 ? nlohmann::json(f.ratio) : nlohmann::json(nullptr);
    if (a.calibration.done) row["calibrated_speed_cm_s"] = a.calibration.calibrated_cm_s[i];
    j["fins"].push_back(row);
  }
  j["spearman"] = std::isfinite(a.spearman) ? nlohmann::json(a.spearman) : nlohmann::json(nullptr);
  j["measured_over_predicted"] =
      a.overall_ratio > 0 ? nlohmann::json(a.overall_ratio) : nlohmann::json(nullptr);
  if (a.sessions > 1) {
    j["sessions"] = a.sessions;
    j["missing_trials"] = nlohmann::json::array();
    for (const auto& [session, trial] : a.missing_session_trials)
      j["missing_trials"].push_back({{"session", session}, {"trial", trial}});
    for (std::size_t i = 0; i < a.prints.size(); ++i) {
      nlohmann::json prints = nlohmann::json::array();
      for (const FinPrint& p : a.prints[i])
        prints.push_back(
            {{"session", p.session},
             {"fin", p.fin},
             {"label", p.label},
             {"n", p.n},
             {"mean_speed_cm_s", p.n > 0 ? nlohmann::json(p.mean_cm_s) : nlohmann::json(nullptr)}});
      j["fins"][i]["prints"] = prints;
    }
  } else {
    j["missing_trials"] = a.missing_trials;
  }
  j["model"] = block_model_json(a);
  if (!a.warnings.empty()) j["warnings"] = a.warnings;
  const Calibration& c = a.calibration;
  if (c.done)
    j["calibration"] = calibration_json(c);
  else
    j["calibration"] = {{"skipped", c.skipped_because.empty() ? "not asked" : c.skipped_because}};
  return j;
}

std::string analysis_figure_svg(const TrialAnalysis& a) {
  PlotSpec spec;
  spec.title = "Measured (mean +- 95 % CI) and predicted speed per fin";
  spec.x_label = "fin, in plan order";
  spec.y_label = "speed, cm/s";
  spec.width = std::max(640, 110 * static_cast<int>(a.fins.size()));
  PlotSeries bars{"measured", {}, {}, {}, "#7f9fc8", false, 0, 1.0, 0.55};
  PlotSeries predicted{"predicted (simulator)", {}, {}, {}, "#d62728", false, 5, 1.0, 0};
  PlotSeries calibrated{"calibrated simulator", {}, {}, {}, "#2ca02c", false, 4, 1.0, 0};
  for (std::size_t i = 0; i < a.fins.size(); ++i) {
    const FinResult& f = a.fins[i];
    spec.x_categories.push_back(f.fin);
    if (f.n > 0) {
      bars.x.push_back(static_cast<double>(i));
      bars.y.push_back(f.mean_cm_s);
      bars.y_error.push_back(f.ci95_cm_s);
    }
    predicted.x.push_back(static_cast<double>(i) - 0.1);
    predicted.y.push_back(f.predicted_cm_s);
    if (a.calibration.done) {
      calibrated.x.push_back(static_cast<double>(i) + 0.1);
      calibrated.y.push_back(a.calibration.calibrated_cm_s[i]);
    }
  }
  spec.series = {bars, predicted};
  if (a.calibration.done) spec.series.push_back(calibrated);
  return render_svg(spec);
}

void write_trial_analysis(const TrialAnalysis& a, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path d(dir);
  write_file_atomically((d / "analysis.json").string(), analysis_to_json(a).dump(2) + "\n");
  write_file_atomically((d / "figure6.svg").string(), analysis_figure_svg(a));
  if (a.calibration.done)
    write_design_file((d / "calibrated.json").string(), a.calibration.calibrated_design);
}

}  // namespace finforge
