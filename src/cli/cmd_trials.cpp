#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "core/json_reader.h"
#include "core/units.h"
#include "trials/trial_analysis.h"
#include "trials/trial_statistics.h"

namespace finforge::cli {
namespace {

struct TrialsArgs {
  std::vector<std::string> design_files;
  std::string replicates = "5", seed = "1", distance = "1m", settle = "20s", sd = "0.3cm/s", out = "trials";
  std::string difference;  // power
  std::string plan_file, sheet_file, analysis_out;
  bool no_calibration = false, fit_thrust = false, open = false;
  std::string coefficients = "drag";
  int threads = 0;
};

int run_plan(const TrialsArgs& a) {
  TrialPlanDef def;
  def.replicates = parse_integer(a.replicates, "--replicates");
  const int seed = parse_integer(a.seed, "--seed");
  if (seed < 0) throw InputError("--seed: " + a.seed + " is negative (expected >= 0)");
  def.seed = static_cast<std::uint64_t>(seed);
  def.distance_m = parse_quantity(a.distance, Dimension::kLength, "--distance");
  def.settle_s = parse_quantity(a.settle, Dimension::kTime, "--settle");
  def.assumed_sd_m_s = parse_quantity(a.sd, Dimension::kSpeed, "--sd");
  def.threads = a.threads;
  def.blind = !a.open;
  const TrialPlan plan = make_trial_plan(a.design_files, def, default_material_database());
  write_trial_plan(plan, a.out);
  for (const auto& w : plan.warnings) std::cerr << "warning: " << w << '\n';
  std::cout << std::left << (def.blind ? "code " : "") << std::setw(24) << "fin" << std::setw(14)
            << "material"
            << "predicted cm/s (range)   expected s\n";
  for (const auto& f : plan.fins) {
    std::ostringstream range;
    range << std::fixed << std::setprecision(2) << f.predicted_cm_s << " (" << f.predicted_min_cm_s << " .. "
          << f.predicted_max_cm_s << ")";
    if (def.blind) std::cout << std::setw(5) << f.code;
    std::cout << std::setw(24) << f.id << std::setw(14) << f.design.fin.material_code << std::setw(25)
              << range.str() << std::setprecision(3) << f.expected_time_s << '\n';
  }
  std::cout << plan.trials.size() << " trials in " << def.replicates << " randomised blocks; wrote " << a.out
            << (def.blind ? "/{plan.json,plan.csv,sheet.html,key.html} (blind: the sheet shows codes only)\n"
                          : "/{plan.json,plan.csv,sheet.html}\n");
  return 0;
}

int run_power(const TrialsArgs& a) {
  if (a.difference.empty()) throw InputError("--difference: missing (expected a speed such as 0.5cm/s)");
  const double difference = parse_quantity(a.difference, Dimension::kSpeed, "--difference") * 100.0;
  const double sd = parse_quantity(a.sd, Dimension::kSpeed, "--sd") * 100.0;
  if (!(difference > 0))
    throw InputError("--difference: " + a.difference + " is not positive (expected > 0)");
  if (!(sd > 0)) throw InputError("--sd: " + a.sd + " is not positive (expected > 0)");
  if (difference > 1000.0 || sd > 1000.0)
    throw InputError("--difference/--sd: " + a.difference + " / " + a.sd +
                     " is beyond any fish's speed (expected at most 10 m/s)");
  const int n = replicates_for_power(difference, sd);
  const double achieved = two_sample_power(difference, sd, n);
  if (achieved < 0.8) {
    std::cout << "no practical number of trials detects a difference of " << difference << " cm/s with sd "
              << sd << " cm/s: even " << n << " per fin give power " << std::setprecision(3) << achieved
              << " (two-sided two-sample t test, alpha 0.05; 0.8 wanted)\n";
    return 0;
  }
  std::cout << n << " trials per fin detect a difference of " << difference << " cm/s with sd " << sd
            << " cm/s (two-sided two-sample t test, alpha 0.05, power " << std::setprecision(3)
            << two_sample_power(difference, sd, n) << " >= 0.8)\n";
  return 0;
}

void print_uncertainty(const Calibration& c) {
  for (const auto& k : c.coefficients)
    std::cout << "  " << k.key << " = " << std::setprecision(4) << k.after << ", 95 % interval " << k.ci95_low
              << " .. " << k.ci95_high << " (log sd " << k.log_sd << ")\n";
  if (c.coefficients.size() == 2) std::cout << "  correlation of the two: " << c.correlation << '\n';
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

int run_analyze(const TrialsArgs& a) {
  const TrialPlan plan = plan_from_json(read_json_file(a.plan_file), a.plan_file);
  const std::string text = [&] {
    std::ifstream in(a.sheet_file, std::ios::binary);
    if (!in) throw InputError(a.sheet_file + ": cannot be read (expected the filled plan.csv)");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  const std::vector<MeasuredTrial> trials = read_filled_sheet(text, a.sheet_file, plan);
  AnalysisOptions options;
  options.calibrate = !a.no_calibration;
  options.fit_thrust = a.fit_thrust;
  if (a.coefficients != "drag" && a.coefficients != "drag+thrust" && a.coefficients != "auto")
    throw InputError("--coefficients: '" + a.coefficients +
                     "' is not known (expected drag, drag+thrust or auto)");
  if (a.fit_thrust && a.coefficients != "drag")
    throw InputError("--fit-thrust: given with --coefficients " + a.coefficients +
                     " (expected one of the two)");
  options.coefficients = a.coefficients;
  options.threads = a.threads;
  const TrialAnalysis analysis = analyze_trials(plan, trials, options);
  const std::string out = a.analysis_out.empty()
                              ? (std::filesystem::path(a.plan_file).parent_path() / "analysis").string()
                              : a.analysis_out;
  write_trial_analysis(analysis, out);
  if (!analysis.missing_trials.empty()) {
    std::cerr << "warning: " << analysis.missing_trials.size() << " planned trials not filled in:";
    for (const int t : analysis.missing_trials) std::cerr << ' ' << t;
    std::cerr << '\n';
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

}  // namespace

void register_trials(CLI::App& app, int& status) {
  auto a = std::make_shared<TrialsArgs>();
  CLI::App* c = app.add_subcommand("trials", "Test-tank trials: plan them, size them, analyse the results.");
  c->require_subcommand(1);

  CLI::App* plan = c->add_subcommand("plan", "A randomised complete block trial plan for printed fins.");
  plan->add_option("designs", a->design_files, "design files (JSON), each bound to a material")->required();
  plan->add_option("--replicates", a->replicates, "blocks: trials per fin [default: 5, as the paper]");
  plan->add_option("--seed", a->seed, "seed of the order within blocks [default: 1]");
  plan->add_option("--distance", a->distance, "timed distance [default: 1m]");
  plan->add_option("--settle", a->settle, "swimming before timing starts [default: 20s]");
  plan->add_option("--sd", a->sd, "assumed trial-to-trial sd for the power check [default: 0.3cm/s]");
  plan->add_option("--out", a->out, "output folder [default: trials]");
  plan->add_option("--threads", a->threads, "worker threads [default: all cores]");
  plan->add_flag("--open", a->open,
                 "the open sheet (fin names and predictions on it), for pilots; default: blind, by code");
  plan->callback([a, &status] { status = guarded([&] { return run_plan(*a); }); });

  CLI::App* power =
      c->add_subcommand("power", "Trials per fin to detect a speed difference (t test, power 0.8).");
  power->add_option("--difference", a->difference, "the difference to detect, e.g. 0.5cm/s")->required();
  power->add_option("--sd", a->sd, "trial-to-trial standard deviation [default: 0.3cm/s]");
  power->callback([a, &status] { status = guarded([&] { return run_power(*a); }); });

  CLI::App* analyze =
      c->add_subcommand("analyze", "Analyse a filled sheet against its plan; calibrate the simulator.");
  analyze->add_option("plan", a->plan_file, "plan.json")->required();
  analyze->add_option("sheet", a->sheet_file, "the filled plan.csv")->required();
  analyze->add_option("--out", a->analysis_out, "output folder [default: analysis/ beside the plan]");
  analyze->add_flag("--no-calibration", a->no_calibration, "skip fitting the body drag");
  analyze->add_flag("--fit-thrust", a->fit_thrust,
                    "also fit a fin force scale (the fin's added-mass coefficient)");
  analyze->add_option(
      "--coefficients", a->coefficients,
      "what to fit: drag, drag+thrust (= --fit-thrust) or auto (the smaller AICc) [default: drag]");
  analyze->add_option("--threads", a->threads, "worker threads [default: all cores]");
  analyze->callback([a, &status] { status = guarded([&] { return run_analyze(*a); }); });
}

}  // namespace finforge::cli
