// `finforge trials analyze` and `trials import-track`: what comes back from the tank.
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "core/csv.h"
#include "core/files.h"
#include "core/json_reader.h"
#include "core/output_lock.h"
#include "core/progress.h"
#include "core/units.h"
#include "trials/track.h"
#include "trials/trial_analysis.h"

namespace finforge::cli {
namespace {

struct MeasuredArgs {
  std::vector<std::string> analyze_inputs;  // PLAN SHEET [PLAN SHEET ...]
  std::string analysis_out;
  DatabaseFlags database;
  bool no_calibration = false, fit_thrust = false, quiet = false;
  std::string coefficients = "drag";
  int threads = 0;
  std::string track_file, length_unit, fps, track_settle = "0s", track_out;
};

void print_uncertainty(const Calibration& c) {
  for (const auto& k : c.coefficients)
    std::cout << "  " << k.key << " = " << std::setprecision(4) << k.after << ", 95 % interval " << k.ci95_low
              << " .. " << k.ci95_high << " (log sd " << k.log_sd << ")\n";
  if (c.coefficients.size() >= 2)
    std::cout << "  most correlated: " << c.correlated[0] << " and " << c.correlated[1] << ", "
              << c.correlation << '\n';
  for (const auto& m : c.candidates)
    if (c.selection == "AICc") {
      std::cout << "  AICc of";
      for (const auto& k : m.keys) std::cout << ' ' << k;
      std::cout << ": " << m.aicc << '\n';
    }
  std::cout << "  model gap " << 100 * c.model_gap_fraction << " % of a fin's speed; " << c.residual_dof
            << " residual dof\n";
  for (const auto& w : c.warnings) std::cerr << "warning: " << w << '\n';
}

// PLAN SHEET pairs, each sheet read against its own plan.
std::vector<TrialSession> read_sessions(const std::vector<std::string>& inputs, const MaterialDatabase& db) {
  if (inputs.size() % 2 != 0)
    throw InputError("analyze: " + std::to_string(inputs.size()) +
                     " files (expected pairs: PLAN.json SHEET.csv [PLAN.json SHEET.csv ...])");
  std::vector<TrialSession> sessions;
  for (std::size_t i = 0; i < inputs.size(); i += 2) {
    TrialSession s;
    s.plan = plan_from_json(read_json_file(inputs[i]), inputs[i], &db);
    const std::string text = read_regular_file(inputs[i + 1], "sheet", kMaxSheetBytes);
    s.trials = read_filled_sheet(text, inputs[i + 1], s.plan);
    sessions.push_back(std::move(s));
  }
  return sessions;
}

void print_model(const TrialAnalysis& analysis) {
  const BlockModel& m = analysis.model;
  if (!m.fitted) {
    std::cout << "block model skipped: " << m.skipped_because << '\n';
    return;
  }
  std::cout << std::setprecision(3) << "block model (fin + block"
            << (analysis.covariates.empty() ? "" : " + covariates") << "): residual sd " << m.residual_sd_cm_s
            << " cm/s, " << m.residual_dof << " dof\n";
  for (const EffectTest& e : m.effects)
    std::cout << "  " << e.term << ": F(" << e.df << ", " << m.residual_dof << ") = " << e.f
              << ", p = " << e.p << ", sd " << e.sd_cm_s << " cm/s\n";
  for (const SlopeTest& s : m.slopes)
    std::cout << "  " << (s.term == "trial order" ? "drift with trial order" : s.term) << ": " << s.estimate
              << " +- " << s.se << " cm/s per "
              << (s.term == "trial order"  ? "trial"
                  : s.term.ends_with("_c") ? "deg C"
                                           : "V")
              << ", p = " << s.p << '\n';
  int differ = 0;
  for (const PairwiseComparison& p : m.pairs) differ += p.p_holm < 0.05 ? 1 : 0;
  std::cout << "  pairwise (Holm): " << differ << " of " << m.pairs.size() << " pairs differ at 0.05";
  int listed = 0;
  for (const PairwiseComparison& p : m.pairs)
    if (p.p_holm >= 0.05)
      std::cout << (listed++ == 0 ? "; not told apart: " : ", ") << analysis.fins[p.a].fin << " and "
                << analysis.fins[p.b].fin << " (" << std::showpos << p.difference_cm_s << std::noshowpos
                << " cm/s, p " << p.p_holm << ")";
  std::cout << '\n';
  for (const auto& w : analysis.warnings) std::cerr << "warning: " << w << '\n';
}

int run_analyze(const MeasuredArgs& a) {
  const std::shared_ptr<const MaterialDatabase> db = load_database(a.database);
  const std::vector<TrialSession> sessions = read_sessions(a.analyze_inputs, *db);
  AnalysisOptions options;
  options.calibrate = !a.no_calibration;
  options.fit_thrust = a.fit_thrust;
  check_calibration_model(a.coefficients, "--coefficients");
  if (a.fit_thrust && a.coefficients != "drag")
    throw InputError("--fit-thrust: given with --coefficients " + a.coefficients +
                     " (expected one of the two)");
  options.coefficients = a.coefficients;
  options.threads = a.threads;
  const std::string out =
      a.analysis_out.empty()
          ? (std::filesystem::path(a.analyze_inputs[0]).parent_path() / "analysis").string()
          : a.analysis_out;
  // stderr: stdout keeps the analysis. A calibration is a few fits of seconds each.
  ProgressMeter meter("analyze: calibration", "fits", stderr_progress_sink());
  const std::function<void(std::size_t, std::size_t)> progress = std::ref(meter);
  if (!a.quiet) options.progress = &progress;
  const TrialAnalysis analysis = analyze_sessions(sessions, options);
  const OutputFolderLock lock(out, "--out");
  write_trial_analysis(analysis, out);
  if (!analysis.missing_trials.empty()) {
    std::cerr << "warning: " << analysis.missing_trials.size() << " planned trials not filled in:";
    for (const int t : analysis.missing_trials) std::cerr << ' ' << t;
    std::cerr << '\n';
  }
  if (!analysis.missing_session_trials.empty()) {
    std::cerr << "warning: " << analysis.missing_session_trials.size() << " planned trials not filled in:";
    for (const auto& [session, trial] : analysis.missing_session_trials)
      std::cerr << " " << session << ":" << trial;
    std::cerr << " (session:trial)\n";
  }
  std::cout << std::left << std::setw(24) << "fin" << std::setw(4) << "n"
            << "mean +- ci95 (sd) cm/s    predicted   ratio\n";
  for (const auto& f : analysis.fins) {
    std::ostringstream m;
    m << std::fixed << std::setprecision(2) << f.mean_cm_s << " +- " << f.ci95_cm_s << " (" << f.sd_cm_s
      << ")";
    std::cout << std::setw(24) << f.fin << std::setw(4) << f.n << std::setw(26) << (f.n ? m.str() : "-")
              << std::setw(12) << std::setprecision(3) << f.predicted_cm_s
              << (f.n ? std::to_string(f.ratio) : "-") << '\n';
  }
  std::cout << "Spearman (predicted vs measured): " << analysis.spearman
            << "; measured/predicted overall: " << analysis.overall_ratio << '\n';
  print_model(analysis);
  const Calibration& c = analysis.calibration;
  if (c.done) {
    std::cout << "calibration: surge drag " << c.drag_before << " -> " << c.drag_after << ", fin force scale "
              << c.thrust_before << " -> " << c.thrust_after << "; rms error " << c.rms_before_cm_s << " -> "
              << c.rms_after_cm_s << " cm/s\n";
    print_uncertainty(c);
  } else if (!c.skipped_because.empty())
    std::cout << "calibration skipped: " << c.skipped_because << '\n';
  std::cout << "wrote " << out << "/{analysis.json,figure6.svg" << (c.done ? ",calibrated.json" : "")
            << "}\n";
  return 0;
}

int run_import_track(const MeasuredArgs& a) {
  TrackReadOptions o;
  o.length_unit = a.length_unit;
  if (!a.fps.empty()) {
    if (!parse_decimal(a.fps, o.frames_per_s) || !(o.frames_per_s > 0) || o.frames_per_s > 1e5)
      throw InputError("--fps: " + a.fps + " is out of range (expected 0 .. 100000 frames per second)");
  }
  const double settle_s = parse_quantity(a.track_settle, Dimension::kTime, "--settle");
  if (!(settle_s >= 0)) throw InputError("--settle: " + a.track_settle + " is negative (expected >= 0)");
  const Track track = read_track(read_regular_file(a.track_file, "track", kMaxTrackBytes), a.track_file, o);
  const TrackSpeed s = measure_track(track, settle_s, a.track_file);
  if (!a.track_out.empty()) {
    check_output_path(a.track_out, "--out");
    write_file_atomically(a.track_out, track_to_csv(track));
  }
  std::cout << a.track_file << " (" << track.layout << ", " << track.points.size()
            << " tracked points): " << std::fixed << std::setprecision(3) << 100 * s.speed_m_s
            << std::defaultfloat << " +- " << std::setprecision(2) << 100 * s.se_m_s << std::fixed
            << " cm/s (standard error) over " << std::setprecision(2) << s.window_start_s << " .. "
            << s.window_end_s << " s, " << s.points << " points; residual sd " << std::setprecision(3)
            << 1000 * s.residual_sd_m << " mm, lag-1 correlation " << std::setprecision(2)
            << s.lag1_correlation << std::defaultfloat << '\n';
  if (!a.track_out.empty())
    std::cout << "wrote " << a.track_out << " (time_s,x_m,y_m: name it in a sheet's track_file column)\n";
  return 0;
}

}  // namespace

void register_trials_measured(CLI::App& c, int& status) {
  auto a = std::make_shared<MeasuredArgs>();
  CLI::App* track =
      c.add_subcommand("import-track",
                       "The swimming speed of a tracked video (Tracker, DLTdv or time,x,y CSV): steady "
                       "window, straight-line fit, standard error.");
  track->add_option("track", a->track_file, "the tracker's CSV export")->required();
  track->add_option("--length-unit", a->length_unit, "m, cm or mm, when the header states none");
  track->add_option("--fps", a->fps, "frames per second, e.g. 100, for files without a time column (DLTdv)");
  track->add_option("--settle", a->track_settle,
                    "swimming after the first point before the steady window may start [default: 0s]");
  track->add_option("--out", a->track_out, "write the track as time_s,x_m,y_m, for a sheet's track_file");
  track->callback([a, &status] { status = guarded([&] { return run_import_track(*a); }); });

  CLI::App* analyze =
      c.add_subcommand("analyze",
                       "Analyse filled sheets against their plans (several sessions together); calibrate "
                       "the simulator.");
  analyze
      ->add_option("plan_and_sheet", a->analyze_inputs,
                   "plan.json and its filled plan.csv; more pairs (rounds, days) are analysed together")
      ->required();
  analyze->add_option("--out", a->analysis_out, "output folder [default: analysis/ beside the plan]");
  analyze->add_flag("--no-calibration", a->no_calibration, "skip fitting the body drag");
  analyze->add_flag("--fit-thrust", a->fit_thrust,
                    "also fit a fin force scale (the fin's added-mass coefficient)");
  analyze->add_option(
      "--coefficients", a->coefficients,
      "what to fit: drag, drag+thrust (= --fit-thrust), drag+damping, drag+modulus, drag+damping+modulus, "
      "drag+percolation (a voxel blend's), auto (the smaller AICc of drag and drag+thrust) or auto+fin (also "
      "the fin's damping and modulus, and the percolation when voxel fins are measured) [default: drag]");
  analyze->add_option("--threads", a->threads, "worker threads [default: all cores]");
  analyze->add_flag("--quiet", a->quiet, "no progress lines on stderr");
  add_database_flags(*analyze, a->database);
  analyze->callback([a, &status] { status = guarded([&] { return run_analyze(*a); }); });
}

}  // namespace finforge::cli
