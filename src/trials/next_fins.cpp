#include "trials/next_fins.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/json_reader.h"
#include "core/random.h"
#include "core/thread_pool.h"
#include "materials/material_match.h"
#include "optim/experiment_design.h"
#include "sim/calibration.h"
#include "sim/design_fields.h"
#include "sim/design_io.h"
#include "trials/tank_resolution.h"
#include "trials/trial_part.h"

namespace finforge {
namespace {

std::vector<std::string> resin_pair(const MaterialDatabase& db, const FinDesign& d, const NextOptions& o) {
  // The printer's state (--resins) unless the caller names a pair.
  const std::vector<std::string>& given = o.resins.empty() ? db.printer().loaded_resins : o.resins;
  if (!given.empty()) {
    if (given.size() != 2)
      throw InputError("--resins: " + std::to_string(given.size()) +
                       " given (expected two base resins, A,B)");
    for (const auto& r : given) db.at(r, "--resins");
    std::vector<std::string> pair = given;
    std::sort(pair.begin(), pair.end());
    return pair;
  }
  if (d.fin.material.code.empty())
    throw InputError("--resins: missing, and the calibrated design names no material (expected A,B)");
  std::vector<std::string> pair =
      resins_needed({&db.at(d.fin.material.code, "fin.material"), &db.at(db.printer().default_tab_material)});
  if (pair.size() != 2)
    throw InputError("--resins: the calibrated fin's " + d.fin.material.code + " and the tab's " +
                     db.printer().default_tab_material + " need " + std::to_string(pair.size()) +
                     " resins (expected a pair: give --resins A,B)");
  return pair;
}

// Three significant digits, as names and messages show a thickness or a frequency.
std::string short_number(double v) {
  std::ostringstream s;
  s << std::setprecision(3) << v;
  return s.str();
}

std::string mm(double m) {
  return short_number(m * 1e3);
}

std::vector<double> checked_frequencies(const NextOptions& o) {
  const DesignField& field = *find_design_field("gait", "frequency_hz");
  std::set<std::string> seen;  // by name: two frequencies that name alike would write one design file
  for (const double f : o.frequencies_hz) {
    if (!(f >= field.min && f <= field.max))
      throw InputError("--frequencies: " + short_number(f) + " Hz is out of range (expected " +
                       expected_text(field) + ")");
    if (!seen.insert(short_number(f)).second)
      throw InputError("--frequencies: " + short_number(f) +
                       " Hz is given twice (expected distinct frequencies)");
  }
  return o.frequencies_hz;
}

// The picks after the optimum, by the chosen criterion, from the calibration's covariance.
void choose_by_criterion(const CalibrationDef& cal, const NextOptions& o,
                         const std::vector<NextCandidate>& candidates, std::size_t count,
                         std::vector<std::size_t> forced, const std::vector<bool>& excluded,
                         NextChoice& choice) {
  const std::size_t p = cal.coefficients.size();
  std::vector<DesignCandidate> dc;
  for (const auto& c : candidates) {
    const SpeedInterval& s = c.interval;
    const double v = o.trial_sd_cm_s * o.trial_sd_cm_s / o.replicates +
                     s.model_gap_sd_cm_s * s.model_gap_sd_cm_s + s.modulus_sd_cm_s * s.modulus_sd_cm_s +
                     s.thickness_sd_cm_s * s.thickness_sd_cm_s;
    dc.push_back({s.gradient_cm_s, std::max(v, 1e-12)});
  }
  DesignChoice d;
  if (o.criterion == NextCriterion::kDOptimal) {
    Eigen::MatrixXd cov(p, p);
    for (std::size_t i = 0; i < p; ++i)
      for (std::size_t j = 0; j < p; ++j) cov(i, j) = cal.log_covariance[i * p + j];
    const Eigen::MatrixXd info = cov.completeOrthogonalDecomposition().pseudoInverse();
    std::vector<double> prior(p * p);
    for (std::size_t i = 0; i < p; ++i)
      for (std::size_t j = 0; j < p; ++j) prior[i * p + j] = info(i, j);
    d = greedy_d_optimal(prior, dc, count, forced, excluded);
    choice.gain_key = "log_det_gain";
    choice.criterion = "the predicted optimum, then greedy D-optimal on the calibrated log coefficients";
  } else {
    // Every candidate's relative variance counts alike: a 10 % error on a slow fin as on a fast one.
    std::vector<PredictionTarget> targets;
    for (const auto& c : candidates)
      targets.push_back({c.interval.gradient_cm_s,
                         1.0 / std::max(c.interval.nominal_cm_s * c.interval.nominal_cm_s, 1e-12)});
    d = greedy_prediction_optimal(cal.log_covariance, dc, targets, count, forced, excluded);
    choice.gain_key = "prediction_variance_gain";
    choice.criterion =
        "the predicted optimum, then greedy picks that most lower every candidate's relative prediction "
        "variance";
  }
  choice.picks = d.picks;
  choice.gain = d.gain;
}

// The candidates that may be picked (those not swum already, unless replicating); `measured` gets one
// flag a candidate.
std::vector<std::size_t> open_candidates(const std::vector<NextCandidate>& candidates, const NextOptions& o,
                                         std::vector<bool>& measured) {
  measured.assign(candidates.size(), false);
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    for (const FinDesign& m : o.measured) measured[i] = measured[i] || same_trial(m, candidates[i].design);
    if (o.replicate || !measured[i]) open.push_back(i);
  }
  if (open.empty())
    throw InputError("--measured: all " + std::to_string(candidates.size()) +
                     " candidates were swum already (expected one that was not: more --thicknesses or "
                     "--frequencies, or --replicate)");
  return open;
}

}  // namespace

NextCriterion parse_next_criterion(const std::string& text, const std::string& field) {
  if (text == "prediction") return NextCriterion::kPrediction;
  if (text == "d-optimal") return NextCriterion::kDOptimal;
  throw InputError(field + ": '" + text + "' is not known (expected prediction or d-optimal)");
}

std::vector<FinDesign> swum_designs(const std::vector<std::string>& plan_files, const MaterialDatabase& db) {
  std::vector<FinDesign> out;
  for (const std::string& f : plan_files)
    for (const PlannedFin& fin : plan_from_json(read_json_file(f), f, &db).fins) out.push_back(fin.design);
  return out;
}

std::uint64_t round_seed(std::uint64_t seed, const FinDesign& calibrated) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a of the design as written
  for (const char c : design_to_json(calibrated).dump())
    h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  return seed ^ h;
}

std::vector<NextCandidate> printable_candidates(const MaterialDatabase& db, const FinDesign& d,
                                                const NextOptions& o) {
  const std::vector<std::string> pair = resin_pair(db, d, o);
  const std::vector<double> thicknesses =
      o.thicknesses_m.empty() ? std::vector<double>{1e-3, 1.5e-3, 2e-3} : o.thicknesses_m;
  const PrinterProfile& printer = db.printer();
  for (const double t : thicknesses)
    if (t < printer.min_feature_m || t > printer.max_thickness_to_height * d.fin.height_m)
      throw InputError("--thicknesses: " + mm(t) + " mm does not print on a " + mm(d.fin.height_m) +
                       " mm high fin (expected " + mm(printer.min_feature_m) + " .. " +
                       mm(printer.max_thickness_to_height * d.fin.height_m) + " mm)");
  const std::vector<double> frequencies = checked_frequencies(o);
  const Material& a = db.at(pair[0]);
  const Material& b = db.at(pair[1]);
  std::vector<NextCandidate> out;
  for (const Material* m : db.printable()) {
    if (resins_needed({m, &a, &b}) != pair) continue;
    for (const double t : thicknesses) {
      NextCandidate c;
      c.design = with_material(d, *m);
      c.design.fin.thickness_m = t;
      c.design.description = "trials next candidate: " + m->code + " at " + mm(t) + " mm";
      c.name = m->code + "_" + mm(t) + "mm";
      if (frequencies.empty()) out.push_back(std::move(c));
      for (const double f : frequencies) {
        NextCandidate at = c;
        at.design.gait.frequency_hz = f;
        at.design.description += ", " + short_number(f) + " Hz";
        at.name.append("_").append(short_number(f)).append("Hz");  // (GCC 12's -Wrestrict misreads "_" + s)
        out.push_back(std::move(at));
      }
    }
  }
  if (out.empty()) throw InputError("--resins: no printable material of " + pair[0] + " + " + pair[1]);
  return out;
}

std::vector<NextCandidate> given_candidates(const FinDesign& calibrated,
                                            const std::vector<FinDesign>& designs,
                                            const std::vector<std::string>& names) {
  std::vector<NextCandidate> out;
  for (std::size_t i = 0; i < designs.size(); ++i) {
    NextCandidate c{names[i], designs[i], {}};
    for (const auto& key : calibrated.calibration->coefficients)
      set_coefficient(c.design, key, coefficient(calibrated, key));
    c.design.calibration = calibrated.calibration;
    out.push_back(std::move(c));
  }
  return out;
}

NextChoice choose_next_fins(const MaterialDatabase& db, const FinDesign& calibrated,
                            std::vector<NextCandidate> candidates, const NextOptions& o) {
  if (o.fins < 1 || o.fins > 50)
    throw InputError("--fins: " + std::to_string(o.fins) + " is out of range (expected 1 .. 50)");
  if (!calibrated.calibration)
    throw InputError("calibration: missing (expected a design written by trials analyze)");
  NextChoice choice;
  // Which may be picked, before any simulation: a refusal costs nothing.
  std::vector<std::size_t> open = open_candidates(candidates, o, choice.measured);
  ThreadPool pool(resolve_thread_count(o.threads));
  TrialPlanDef tank;
  tank.settle_s = o.settle_s;
  std::vector<FinDesign> designs;
  for (auto& c : candidates) designs.push_back(timed_as_in_the_tank(c.design, tank));
  if (o.converged) designs = converged_for_the_tank(std::move(designs), pool, o.interrupt);
  for (std::size_t i = 0; i < candidates.size(); ++i) candidates[i].design = designs[i];
  const std::vector<SpeedInterval> intervals =
      predict_speed_intervals(db, designs, pool, o.interrupt, o.progress);
  for (std::size_t i = 0; i < candidates.size(); ++i) candidates[i].interval = intervals[i];
  for (std::size_t i = 1; i < candidates.size(); ++i)
    if (candidates[i].interval.nominal_cm_s > candidates[choice.optimum].interval.nominal_cm_s)
      choice.optimum = i;
  const std::size_t count = std::min<std::size_t>(o.fins, open.size());
  std::vector<bool> excluded(candidates.size(), true);
  for (const std::size_t i : open) excluded[i] = false;
  if (o.random) {
    SeededEngine engine(o.seed);
    for (std::size_t i = open.size() - 1; i > 0; --i) std::swap(open[i], open[engine.index(i + 1)]);
    choice.picks.assign(open.begin(), open.begin() + count);
    choice.gain.assign(count, 0.0);
    choice.criterion = "random (seed " + std::to_string(o.seed) + ")";
  } else {
    // The optimum first, unless it has been swum (its own trials have confirmed it already).
    std::vector<std::size_t> forced;
    if (!excluded[choice.optimum]) forced.push_back(choice.optimum);
    choose_by_criterion(*calibrated.calibration, o, candidates, count, forced, excluded, choice);
  }
  choice.candidates = std::move(candidates);
  return choice;
}

TrialPlan write_next_fins(const NextChoice& choice, const TrialPlanDef& def, const MaterialDatabase& db,
                          const std::string& dir) {
  const std::filesystem::path d(dir);
  std::filesystem::create_directories(d / "designs");
  std::vector<std::string> files;
  for (const std::size_t k : choice.picks) {
    files.push_back((d / "designs" / (choice.candidates[k].name + ".json")).string());
    write_design_file(files.back(), choice.candidates[k].design);
  }
  nlohmann::json j{{"criterion", choice.criterion}, {"candidates", nlohmann::json::array()}};
  for (std::size_t i = 0; i < choice.candidates.size(); ++i) {
    const NextCandidate& c = choice.candidates[i];
    nlohmann::json row{{"name", c.name},
                       {"material", c.design.fin.material.code},
                       {"thickness_mm", c.design.fin.thickness_m * 1e3},
                       {"predicted_speed_95_cm_s", speed_interval_to_json(c.interval)},
                       {"sensitivity_cm_s", c.interval.gradient_cm_s},
                       {"predicted_optimum", i == choice.optimum}};
    const auto at = std::find(choice.picks.begin(), choice.picks.end(), i);
    if (at != choice.picks.end()) {
      row["pick"] = at - choice.picks.begin() + 1;
      if (!choice.gain_key.empty()) row[choice.gain_key] = choice.gain[at - choice.picks.begin()];
    }
    if (choice.measured[i]) row["measured"] = true;
    j["candidates"].push_back(row);
  }
  write_file_atomically((d / "next.json").string(), j.dump(2) + "\n");
  const TrialPlan plan = make_trial_plan(files, def, db);
  write_trial_plan(plan, dir);
  return plan;
}

}  // namespace finforge
