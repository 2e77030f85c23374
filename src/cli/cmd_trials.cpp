#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "core/files.h"
#include "core/json_reader.h"
#include "core/output_lock.h"
#include "core/progress.h"
#include "core/units.h"
#include "sim/design_io.h"
#include "trials/next_fins.h"
#include "trials/simulated_lab.h"
#include "trials/trial_analysis.h"
#include "trials/trial_statistics.h"

namespace finforge::cli {
namespace {

struct TrialsArgs {
  std::vector<std::string> design_files;
  std::string replicates = "5", seed = "1", distance = "1m", settle = "20s", sd = "0.3cm/s", out = "trials";
  std::string tank_length;  // plan
  bool print_key = false;
  std::string difference;  // power
  DatabaseFlags database;  // plan, analyze, next, lab
  bool open = false;
  // next
  std::string calibrated_file, thicknesses, frequencies, criterion = "prediction";
  std::vector<std::string> candidate_files, measured_plans;
  int fins = 3;
  bool random = false, replicate = false;
  // lab
  int labs = 1, rounds = 2;
  std::string arms = "both", truth = "in-family", lab_coefficients = "auto";
  bool quiet = false;
  bool converged = false;        // plan, next, lab
  bool measured_prints = false;  // lab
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
  if (!a.tank_length.empty()) {
    def.tank_length_m = parse_quantity(a.tank_length, Dimension::kLength, "--tank-length");
    if (!(def.tank_length_m > 0))
      throw InputError("--tank-length: " + a.tank_length + " is not positive (expected the tank's length)");
  }
  def.threads = a.threads;
  def.blind = !a.open;
  def.converged = a.converged;
  ProgressMeter meter("plan", "fins", stderr_progress_sink());  // stderr: stdout keeps the table
  const std::function<void(std::size_t, std::size_t)> progress = std::ref(meter);
  if (!a.quiet) def.progress = &progress;
  TrialPlan plan = make_trial_plan(a.design_files, def, *load_database(a.database));
  plan.def.progress = nullptr;
  const OutputFolderLock lock(a.out, "--out");
  write_trial_plan(plan, a.out);
  for (const auto& w : plan.warnings) std::cerr << "warning: " << w << '\n';
  // The code of each fin is the key: it goes to key.html only, unless asked (the planner may time).
  const bool codes = def.blind && a.print_key;
  std::cout << std::left << (codes ? "code " : "") << std::setw(24) << "fin" << std::setw(14) << "material"
            << "predicted cm/s (range)   expected s  tank m\n";
  for (const auto& f : plan.fins) {
    std::ostringstream range;
    range << std::fixed << std::setprecision(2) << f.predicted_cm_s << " (" << f.predicted_min_cm_s << " .. "
          << f.predicted_max_cm_s << ")";
    if (codes) std::cout << std::setw(5) << f.code;
    // A graded or voxel blade has no one code: the key's part line names its materials.
    const FinDef& fin = f.design.fin;
    const std::string material = !fin.material.code.empty() ? fin.material.code
                                 : !fin.voxel_field.empty() ? "voxel blend"
                                 : !fin.bands.empty()       ? std::to_string(fin.bands.size()) + " bands"
                                                            : "";
    std::cout << std::setw(24) << f.id << std::setw(14) << material << std::setw(25) << range.str()
              << std::setw(12) << std::setprecision(3) << f.expected_time_s << std::setprecision(3)
              << f.tank_needed_m << '\n';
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

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

NextOptions next_options(const TrialsArgs& a) {
  NextOptions o;
  o.fins = a.fins;
  for (const auto& t : split_list(a.thicknesses))
    o.thicknesses_m.push_back(parse_quantity(t, Dimension::kLength, "--thicknesses"));
  o.replicates = parse_integer(a.replicates, "--replicates");
  o.trial_sd_cm_s = parse_quantity(a.sd, Dimension::kSpeed, "--sd") * 100.0;
  if (!(o.trial_sd_cm_s > 0)) throw InputError("--sd: " + a.sd + " is not positive (expected > 0)");
  for (const auto& f : split_list(a.frequencies))
    o.frequencies_hz.push_back(parse_quantity(f, Dimension::kFrequency, "--frequencies"));
  o.criterion = parse_next_criterion(a.criterion, "--criterion");
  o.replicate = a.replicate;
  o.random = a.random;
  o.seed = static_cast<std::uint64_t>(parse_integer(a.seed, "--seed"));
  o.threads = a.threads;
  o.converged = a.converged;
  return o;
}

int run_next(const TrialsArgs& a) {
  check_output_path(a.out, "--out");
  const std::shared_ptr<const MaterialDatabase> database = load_database(a.database);
  const MaterialDatabase& db = *database;
  const FinDesign calibrated = read_design_file(a.calibrated_file, &db);
  if (!calibrated.calibration)
    throw InputError(a.calibrated_file +
                     ": calibration: missing (expected the calibrated.json of trials analyze)");
  NextOptions o = next_options(a);
  o.measured = swum_designs(a.measured_plans, db);
  const std::uint64_t plan_seed = o.seed;
  if (o.random) o.seed = round_seed(o.seed, calibrated);  // another draw each round, from one --seed
  std::vector<NextCandidate> candidates;
  if (a.candidate_files.empty()) {
    candidates = printable_candidates(db, calibrated, o);
  } else {
    std::vector<FinDesign> designs;
    std::vector<std::string> names;
    for (const auto& f : a.candidate_files) {
      designs.push_back(read_design_file(f, &db));
      names.push_back(std::filesystem::path(f).stem().string() + "_" + std::to_string(names.size() + 1));
    }
    candidates = given_candidates(calibrated, designs, names);
  }
  ProgressMeter meter("next", "simulations", stderr_progress_sink());  // stderr: stdout keeps the picks
  const BatchProgress progress = std::ref(meter);
  if (!a.quiet) o.progress = &progress;
  const NextChoice choice = choose_next_fins(db, calibrated, candidates, o);
  TrialPlanDef def;
  def.settle_s = o.settle_s;
  def.replicates = o.replicates;
  def.seed = plan_seed;
  def.assumed_sd_m_s = o.trial_sd_cm_s / 100.0;
  def.threads = a.threads;
  def.blind = !a.open;
  def.converged = o.converged;
  validate(def);  // before anything is written: a refusal leaves nothing behind
  const OutputFolderLock lock(a.out, "--out");
  write_next_fins(choice, def, db, a.out);
  std::cout << choice.candidates.size() << " candidates; " << choice.criterion << ":\n";
  for (std::size_t i = 0; i < choice.picks.size(); ++i) {
    const NextCandidate& c = choice.candidates[choice.picks[i]];
    std::cout << "  " << i + 1 << ". " << std::left << std::setw(24) << c.name << std::fixed
              << std::setprecision(2) << c.interval.nominal_cm_s << " cm/s (95 % " << c.interval.low_cm_s
              << " .. " << c.interval.high_cm_s << ")"
              << (choice.picks[i] == choice.optimum ? "  predicted optimum" : "") << std::defaultfloat
              << '\n';
  }
  std::cout << "wrote " << a.out << "/{next.json,designs/,plan.json,plan.csv,sheet.html"
            << (def.blind ? ",key.html" : "") << "}\n";
  return 0;
}

// "3.101 (2.104 .. 4.098)": rounded to the table's 3 decimals, never cut.
std::string interval_text(double value, double low, double high) {
  char text[96];
  std::snprintf(text, sizeof text, "%.3f (%.3f .. %.3f)", value, low, high);
  return text;
}

void print_lab(const std::string& arm, std::uint64_t seed, const LabResult& r, int name_width) {
  for (std::size_t i = 0; i < r.rounds.size(); ++i) {
    const LabRound& x = r.rounds[i];
    std::cout << std::left << std::setw(8) << arm << std::setw(6) << seed << std::setw(7) << i << std::setw(6)
              << x.fins_measured << std::setw(name_width) << x.best << std::fixed << std::setprecision(2)
              << std::setw(26) << interval_text(x.predicted_cm_s, x.low_cm_s, x.high_cm_s) << std::setw(8)
              << x.true_cm_s << std::setw(8) << 100 * x.error_fraction() << std::setw(7) << x.true_print_cm_s
              << std::setw(8) << (x.covers() ? "yes" : "NO") << std::setw(10) << 100 * x.held_out_error();
    for (const auto& k : x.coefficients)
      std::cout << (k == "surge_drag_coefficient"       ? "drag "
                    : k == "fin_added_mass_coefficient" ? "thrust "
                    : k == "damping_scale"              ? "fin-damping "
                    : k == "modulus_factor"             ? "modulus "
                                                        : "damping ");  // the body's yaw damping
    std::cout << std::defaultfloat << '\n';
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The lab's options from the flags, each checked.
LabOptions lab_options(const TrialsArgs& a) {
  if (a.labs < 1 || a.labs > 1000)
    throw InputError("--labs: " + std::to_string(a.labs) + " is out of range (expected 1 .. 1000)");
  if (a.arms != "both" && a.arms != "next" && a.arms != "random")
    throw InputError("--arms: '" + a.arms + "' is not known (expected both, next or random)");
  if (a.truth != "in-family" && a.truth != "out-of-family")
    throw InputError("--truth: '" + clip_for_message(a.truth) +
                     "' is not known (expected in-family or out-of-family)");
  check_calibration_model(a.lab_coefficients, "--coefficients");
  LabOptions o;
  o.truth.out_of_family = a.truth == "out-of-family";
  o.coefficients = a.lab_coefficients;
  o.rounds = a.rounds;
  o.fins_per_round = a.fins;
  o.replicates = parse_integer(a.replicates, "--replicates");
  o.threads = a.threads;
  o.converged = a.converged;
  o.measured_prints = a.measured_prints;
  o.criterion = parse_next_criterion(a.criterion, "--criterion");
  for (const auto& f : split_list(a.frequencies))
    o.frequencies_hz.push_back(parse_quantity(f, Dimension::kFrequency, "--frequencies"));
  for (const auto& t : split_list(a.thicknesses))
    o.thicknesses_m.push_back(parse_quantity(t, Dimension::kLength, "--thicknesses"));
  return o;
}

int run_lab(const TrialsArgs& a) {
  LabOptions o = lab_options(a);
  // A bad option leaves no folder behind; the best's column fits every candidate's name.
  int name_width = 22;
  for (const std::string& name : check_lab_options(o, *load_database(a.database)))
    name_width = std::max(name_width, static_cast<int>(name.size()) + 2);
  // The folder is taken before the labs run (minutes), not refused after them.
  std::optional<OutputFolderLock> lock;
  if (a.out != "trials") lock.emplace(a.out, "--out");
  const auto first = static_cast<std::uint64_t>(parse_integer(a.seed, "--seed"));
  // Progress on stderr: a lab takes a minute or more (stdout keeps the table).
  const auto started = std::chrono::steady_clock::now();
  int labs_done = 0;
  const int labs_total = a.labs * (a.arms == "both" ? 2 : 1);
  const std::function<void(int, long)> progress = [&](int round, long simulations) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const double done = labs_done + (round + 1.0) / (a.rounds + 1.0);
    std::cerr << "trials lab: lab " << labs_done + 1 << "/" << labs_total << ", round " << round << "/"
              << a.rounds << " done (" << simulations << " runs of the true robot), " << std::fixed
              << std::setprecision(0) << s << " s, about " << s / done * (labs_total - done) << " s left"
              << std::defaultfloat << '\n';
  };
  if (!a.quiet) o.on_round = &progress;
  std::cout << "arm     seed  round  fins  " << std::left << std::setw(name_width) << "predicted best"
            << "predicted cm/s (95 %)     true    error %  print  covers  held-out  fitted\n";
  nlohmann::json all = nlohmann::json::array();
  std::optional<FinDesign> first_model;
  std::map<std::string, std::vector<double>> final_error, held_out_error;
  std::map<std::string, std::pair<int, int>> best_cover, coverage;
  std::map<std::string, std::vector<double>> half_widths, candidate_errors;  // last round, every candidate
  for (int lab = 0; lab < a.labs; ++lab)
    for (const std::string arm : {"next", "random"}) {
      if (a.arms != "both" && a.arms != arm) continue;
      o.seed = first + static_cast<std::uint64_t>(lab);
      o.random = arm == "random";
      const LabResult r = run_simulated_lab(o, *load_database(a.database));
      ++labs_done;
      print_lab(arm, o.seed, r, name_width);
      all.push_back(lab_to_json(o, r));
      if (!first_model) first_model = r.final_model;
      final_error[arm].push_back(r.rounds.back().error_fraction());
      held_out_error[arm].push_back(r.rounds.back().held_out_error());
      best_cover[arm].first += r.rounds.back().covers() ? 1 : 0;
      ++best_cover[arm].second;
      coverage[arm].first += r.covered;
      coverage[arm].second += r.intervals;
      for (const auto& k : r.checked) {
        half_widths[arm].push_back((k.high_cm_s - k.low_cm_s) / 2 / k.nominal_cm_s);
        candidate_errors[arm].push_back(std::abs(k.nominal_cm_s - k.true_print_cm_s) / k.true_print_cm_s);
      }
    }
  for (const auto& [arm, errors] : final_error) {
    // The median of an even count is the mean of the middle two (it was the upper one).
    std::cout << arm << ": final predicted-best error median " << std::setprecision(3) << 100 * median(errors)
              << " %, max " << 100 * *std::max_element(errors.begin(), errors.end())
              << " %; its interval covered the truth in " << best_cover[arm].first << "/"
              << best_cover[arm].second << " labs; all candidates' 95 % intervals covered "
              << coverage[arm].first << "/" << coverage[arm].second << " ("
              << 100.0 * coverage[arm].first / std::max(1, coverage[arm].second) << " %)\n";
    if (o.truth.out_of_family)  // not in the in-family lab's output (as before)
      std::cout << arm << ": over every candidate, median error " << 100 * median(candidate_errors[arm])
                << " %, median 95 % half-width " << 100 * median(half_widths[arm])
                << " % of the prediction\n";
    const std::vector<double>& h = held_out_error[arm];
    std::cout << arm << ": the two held-out fins' worst error, last round: median " << 100 * median(h)
              << " %, max " << 100 * *std::max_element(h.begin(), h.end()) << " %, under 10 % in "
              << std::count_if(h.begin(), h.end(), [](double e) { return e < 0.10; }) << "/" << h.size()
              << " labs\n";
  }
  if (lock) {
    write_file_atomically((std::filesystem::path(a.out) / "lab.json").string(), all.dump(2) + "\n");
    write_design_file((std::filesystem::path(a.out) / "calibrated.json").string(), *first_model);
    std::cout << "wrote " << a.out << "/lab.json and " << a.out
              << "/calibrated.json (the first lab's last calibration)\n";
  }
  return 0;
}

constexpr const char* kFrequenciesHelp =
    "trials next's candidates at each servo frequency, e.g. 0.8Hz,1Hz,1.5Hz [default: the calibrated gait]";
constexpr const char* kCriterionHelp =
    "trials next's: prediction (every candidate's relative prediction variance) or d-optimal (the "
    "coefficients' log det) [default: prediction]";
constexpr const char* kConvergedHelp =
    "predict each fin on its converged chain (distributed forces, segments doubled until its speed "
    "settles within 1 %, up to 48) instead of its design file's";

void register_next(CLI::App& c, const std::shared_ptr<TrialsArgs>& a, int& status) {
  CLI::App* next = c.add_subcommand("next",
                                    "Which fins to print next: the predicted optimum, then those that most "
                                    "lower the uncertainty of every candidate's prediction.");
  next->add_option("calibrated", a->calibrated_file, "the calibrated.json of trials analyze")->required();
  next->add_option("--fins", a->fins, "how many fins to pick, 1 .. 50 [default: 3]");
  next->add_option(
      "--candidates", a->candidate_files,
      "design files to choose from [default: every material of the resin pair at each thickness]");
  next->add_option("--thicknesses", a->thicknesses,
                   "candidate thicknesses, e.g. 1mm,1.5mm,2mm [default: those]");
  next->add_option("--replicates", a->replicates, "trials per picked fin [default: 5]");
  next->add_option("--sd", a->sd, "assumed trial-to-trial sd [default: 0.3cm/s]");
  next->add_option("--frequencies", a->frequencies, kFrequenciesHelp);
  next->add_option("--criterion", a->criterion, kCriterionHelp);
  next->add_option("--measured", a->measured_plans,
                   "plan.json files of the fins swum already: they are not picked again");
  next->add_flag("--replicate", a->replicate, "measured fins may be picked again (replication)");
  next->add_flag("--random", a->random, "pick at random instead (a baseline)");
  next->add_option("--seed", a->seed, "seed of the plan's order (and of --random) [default: 1]");
  next->add_flag("--open", a->open, "the open sheet instead of the blind one");
  next->add_option("--out", a->out, "output folder [default: trials]");
  next->add_option("--threads", a->threads, "worker threads [default: all cores]");
  next->add_flag("--quiet", a->quiet, "no progress lines on stderr");
  next->add_flag("--converged", a->converged, kConvergedHelp);
  add_database_flags(*next, a->database);
  next->callback([a, &status] { status = guarded([&] { return run_next(*a); }); });
}

void register_lab(CLI::App& c, const std::shared_ptr<TrialsArgs>& a, int& status) {
  CLI::App* lab = c.add_subcommand("lab",
                                   "A simulated lab: a hidden true robot, the six paper fins, then rounds "
                                   "of trials next (or random picks).");
  lab->add_option("--labs", a->labs, "labs (seeds SEED, SEED + 1, ...), 1 .. 1000 [default: 1]");
  lab->add_option("--rounds", a->rounds, "trials next rounds after the six fins, 0 .. 5 [default: 2]");
  lab->add_option("--fins", a->fins, "fins per round, 1 .. 10 [default: 3]");
  lab->add_option("--replicates", a->replicates, "trials per fin [default: 5]");
  lab->add_option("--arms", a->arms, "next, random or both (the same seeds) [default: both]");
  lab->add_flag("--quiet", a->quiet, "no progress lines on stderr");
  lab->add_flag("--converged", a->converged,
                "the model predicts every fin on its converged chain (as plan's)");
  lab->add_flag("--measured-prints", a->measured_prints,
                "each print's thickness (calipers) and static modulus (a cantilever test) measured, and "
                "the calibration simulating the print as measured");
  lab->add_option("--truth", a->truth,
                  "in-family (finforge with other coefficients) or out-of-family (12 distributed segments, "
                  "the Munk term, other damping and moduli) [default: in-family]");
  lab->add_option("--coefficients", a->lab_coefficients,
                  "what each round fits: auto, auto+fin, drag+damping, ... [default: auto]");
  lab->add_option("--criterion", a->criterion, kCriterionHelp);
  lab->add_option("--frequencies", a->frequencies, kFrequenciesHelp);
  lab->add_option("--thicknesses", a->thicknesses,
                  "trials next's candidate thicknesses, e.g. 0.6mm,1mm,1.5mm,2mm [default: 1mm,1.5mm,2mm]");
  lab->add_option("--seed", a->seed, "first lab's seed [default: 1]");
  lab->add_option("--out", a->out, "folder for lab.json [default: none]");
  lab->add_option("--threads", a->threads, "worker threads [default: all cores]");
  add_database_flags(*lab, a->database);
  lab->callback([a, &status] { status = guarded([&] { return run_lab(*a); }); });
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
  plan->add_option("--tank-length", a->tank_length,
                   "the tank's length, e.g. 2m: every fin's settling swim and timed distance must fit");
  plan->add_flag("--print-key", a->print_key,
                 "also print each fin's code (the key) [default: key.html only]");
  plan->add_option("--out", a->out, "output folder [default: trials]");
  plan->add_option("--threads", a->threads, "worker threads [default: all cores]");
  plan->add_flag("--open", a->open,
                 "the open sheet (fin names and predictions on it), for pilots; default: blind, by code");
  plan->add_flag("--converged", a->converged, kConvergedHelp);
  plan->add_flag("--quiet", a->quiet, "no progress lines on stderr");
  add_database_flags(*plan, a->database);
  plan->callback([a, &status] { status = guarded([&] { return run_plan(*a); }); });

  register_next(*c, a, status);
  register_lab(*c, a, status);

  CLI::App* power =
      c->add_subcommand("power", "Trials per fin to detect a speed difference (t test, power 0.8).");
  power->add_option("--difference", a->difference, "the difference to detect, e.g. 0.5cm/s")->required();
  power->add_option("--sd", a->sd, "trial-to-trial standard deviation [default: 0.3cm/s]");
  power->callback([a, &status] { status = guarded([&] { return run_power(*a); }); });

  register_trials_measured(*c, status);
}

}  // namespace finforge::cli
