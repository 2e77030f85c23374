#include "trials/simulated_lab.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>

#include "core/error.h"
#include "core/thread_pool.h"
#include "materials/material_match.h"
#include "sim/batch.h"
#include "sim/design_fields.h"
#include "trials/calibration_fit.h"
#include "trials/next_fins.h"
#include "trials/tank_resolution.h"

namespace finforge {
namespace {

// The paper's six-material validation set (Clark et al. 2012, Fig. 6): 8 x 2.5 x 0.1 cm.
const std::vector<std::string> kSixFins{"FLX980",     "FLX9860-DM", "FLX9885-DM",
                                        "FLX9895-DM", "RGD8530-DM", "RGD835"};
// The held-out fins: flexible fins (where the structural gap lives) at thicknesses between the
// candidates' 1, 1.5 and 2 mm, so that no round can print them.
const std::vector<std::pair<std::string, double>> kHeldOutFins{{"FLX9870-DM", 1.25e-3},
                                                               {"FLX9895-DM", 0.75e-3}};

struct Lab {
  const LabOptions& o;
  const MaterialDatabase& db;
  std::mt19937_64 rng;
  ThreadPool pool;
  TrialPlan plan;  // every fin printed so far: as planned (nominal), or as measured (measured_prints)
  std::vector<FinDesign> swum;  // the same fins as planned: what trials next must not pick again
  FinMeans data;
  long simulations = 0;

  // The true robot swimming one print of `design` (or the design as drawn).
  FinDesign print_of(const FinDesign& design, bool as_drawn = false) {
    FinDesign t = design;
    const Material* m = db.find(design.fin.material.code);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (const PropertyRange* e = m ? m->bending_modulus() : nullptr; e && !as_drawn)
      t.fin.material.youngs_modulus_pa = e->min + u(rng) * (e->max - e->min);
    const PrinterProfile& p = db.printer();
    if (!as_drawn)
      t.fin.thickness_m +=
          p.thickness_error_min_m + u(rng) * (p.thickness_error_max_m - p.thickness_error_min_m);
    // The truth is the robot, not the model: the coefficients a design carries from the lab's last
    // calibration are estimates and must not reach it (a fitted fin force scale of 8.45 times the truth's
    // own 1.25 was a robot no design file may describe, and a truth that moved with the fit).
    const FinDesign nominal;
    for (const DesignField& f : design_fields())
      if ((f.flags & kFieldCalibratable) != 0 && f.value != nullptr) f.value(t) = f.get(nominal);
    t.body.surge_drag_coefficient = o.truth.surge_drag_coefficient;
    t.water.fin_added_mass_coefficient *= o.truth.fin_force_scale;
    t.body.yaw_drag_coefficient_n_m_s2 *= o.truth.yaw_drag_scale;
    t.body.mass_kg *= o.truth.body_mass_scale;
    t.body.yaw_inertia_kg_m2 *= o.truth.body_mass_scale;
    if (o.truth.out_of_family) {
      t.fin.segments = o.truth.segments;
      t.simulation.hydro_distribution = HydroDistribution::kDistributed;
      t.body.added_mass_coupling = true;
      t.fin.damping_scale = o.truth.damping_scale;
      t.fin.modulus_factor = o.truth.modulus_factor;
    }
    t.calibration.reset();
    return t;
  }
  std::vector<double> speeds_of(const std::vector<FinDesign>& prints) {
    const auto r = simulate_all(prints, pool);
    simulations += static_cast<long>(r.size());
    std::vector<double> v;
    for (const auto& x : r) v.push_back(x.valid ? x.steady_speed_m_s * 100.0 : 0.0);
    return v;
  }
  std::vector<double> true_speeds(const std::vector<FinDesign>& designs, bool as_drawn = false) {
    std::vector<FinDesign> prints;
    for (const auto& d : designs) prints.push_back(print_of(d, as_drawn));
    return speeds_of(prints);
  }
  // The print as the lab measured it: its thickness by calipers, its static modulus by a cantilever test.
  FinDesign as_measured(FinDesign design, const FinDesign& print) {
    std::normal_distribution<double> z;
    design.fin.thickness_m = print.fin.thickness_m + o.truth.caliper_sd_m * z(rng);
    design.fin.material.youngs_modulus_pa =
        print.fin.material.youngs_modulus_pa * std::exp(o.truth.cantilever_modulus_sd * z(rng));
    return design;
  }
  // Prints and swims each design `replicates` times; adds them to the plan and the data.
  void measure(const std::vector<FinDesign>& designs, const std::vector<std::string>& names) {
    std::vector<FinDesign> prints;
    for (const auto& d : designs) prints.push_back(print_of(d));
    const std::vector<double> v = speeds_of(prints);
    std::normal_distribution<double> z;
    for (std::size_t i = 0; i < designs.size(); ++i) {
      double sum = 0, ss = 0;
      for (int k = 0; k < o.replicates; ++k) {
        const double y = v[i] * (1 + o.truth.trial_noise * z(rng));
        sum += y, ss += y * y;
      }
      const double n = o.replicates;
      PlannedFin f;
      f.id = names[i] + "_" + std::to_string(plan.fins.size() + 1);
      f.design = o.measured_prints ? as_measured(designs[i], prints[i]) : designs[i];
      f.design.calibration.reset();
      plan.fins.push_back(f);
      swum.push_back(designs[i]);
      swum.back().calibration.reset();
      data.mean_cm_s.push_back(sum / n);
      data.sd_cm_s.push_back(n > 1 ? std::sqrt(std::max(0.0, (ss - sum * sum / n) / (n - 1))) : 0.0);
      data.n.push_back(o.replicates);
    }
  }
};

// A paper fin as a plan simulates it: timed as the tank times it (the calibrated design and every
// candidate after it inherit the window, and so does the truth that swims their prints).
FinDesign paper_fin(const MaterialDatabase& db, const std::string& code) {
  FinDesign d;
  return timed_as_in_the_tank(with_material(d, db.at(code)), TrialPlanDef{});
}

// The held-out fins as the calibrated model predicts them (on their converged chains when the lab's
// model is), and their truth as drawn.
std::vector<LabRound::HeldOut> held_out(Lab& lab, const FinDesign& model) {
  std::vector<FinDesign> designs;
  for (const auto& [code, thickness] : kHeldOutFins) {
    FinDesign d = with_material(model, lab.db.at(code));
    d.fin.thickness_m = thickness;
    designs.push_back(d);
  }
  if (lab.o.converged) designs = converged_for_the_tank(std::move(designs), lab.pool);
  const std::vector<SimulationResult> predicted = simulate_all(designs, lab.pool);
  const std::vector<double> truth = lab.true_speeds(designs, true);
  std::vector<LabRound::HeldOut> out;
  for (std::size_t i = 0; i < designs.size(); ++i) {
    std::ostringstream name;  // as trials next names a candidate
    name << kHeldOutFins[i].first << "_" << std::setprecision(3) << kHeldOutFins[i].second * 1e3 << "mm";
    out.push_back({name.str(), predicted[i].valid ? predicted[i].steady_speed_m_s * 100.0 : 0.0, truth[i]});
  }
  return out;
}

// What each round's trials next is asked.
NextOptions next_options_of(const LabOptions& o) {
  NextOptions next;
  next.fins = o.fins_per_round;
  next.resins = {"FLX980", "RGD835"};
  next.replicates = o.replicates;
  next.random = o.random;
  next.threads = o.threads;
  next.converged = o.converged;
  next.criterion = o.criterion;
  next.frequencies_hz = o.frequencies_hz;
  next.thicknesses_m = o.thicknesses_m;
  return next;
}

}  // namespace

std::vector<std::string> check_lab_options(const LabOptions& o, const MaterialDatabase& db) {
  if (o.rounds < 0 || o.rounds > 5)
    throw InputError("--rounds: " + std::to_string(o.rounds) + " is out of range (expected 0 .. 5)");
  if (o.fins_per_round < 1 || o.fins_per_round > 10)
    throw InputError("--fins: " + std::to_string(o.fins_per_round) + " is out of range (expected 1 .. 10)");
  if (o.replicates < 2 || o.replicates > 100)
    throw InputError("--replicates: " + std::to_string(o.replicates) +
                     " is out of range (expected 2 .. 100)");
  // The candidates' thicknesses and frequencies: now, not after the first round's minutes.
  std::vector<std::string> names;
  for (const auto& c : printable_candidates(db, paper_fin(db, kSixFins.front()), next_options_of(o)))
    names.push_back(c.name);
  return names;
}

LabResult run_simulated_lab(const LabOptions& o, const MaterialDatabase& db) {
  check_lab_options(o, db);
  Lab lab{o, db, std::mt19937_64(o.seed), ThreadPool(resolve_thread_count(o.threads)), {}, {}, {}, 0};
  std::vector<FinDesign> six;
  for (const auto& code : kSixFins) six.push_back(paper_fin(db, code));
  NextOptions next = next_options_of(o);
  if (o.converged) six = converged_for_the_tank(std::move(six), lab.pool);
  lab.measure(six, kSixFins);
  LabResult result;
  for (int round = 0; round <= o.rounds; ++round) {
    Calibration c;
    calibrate(lab.plan, lab.data, o.coefficients, o.threads, c);
    if (!c.done) throw std::runtime_error("simulated lab: calibration failed: " + c.skipped_because);
    const FinDesign model = calibrated(six.front(), c);
    result.final_model = model;
    result.final_model.description = "The simulated lab's calibrated paper fin (finforge trials lab, seed " +
                                     std::to_string(o.seed) + ", after " +
                                     std::to_string(lab.plan.fins.size()) +
                                     " printed fins): its coefficients and their uncertainty.";
    next.seed = o.seed * 1000003ULL + static_cast<std::uint64_t>(round);
    next.measured.clear();
    next.measured = lab.swum;
    const NextChoice choice = choose_next_fins(db, model, printable_candidates(db, model, next), next);
    LabRound r;
    r.fins_measured = static_cast<int>(lab.plan.fins.size());
    for (const auto& k : c.coefficients) r.coefficients.push_back(k.key);
    const NextCandidate& best = choice.candidates[choice.optimum];
    r.best = best.name;
    r.predicted_cm_s = best.interval.nominal_cm_s;
    r.low_cm_s = best.interval.low_cm_s;
    r.high_cm_s = best.interval.high_cm_s;
    r.true_cm_s = lab.true_speeds({best.design}, true).front();
    r.true_print_cm_s = lab.true_speeds({best.design}).front();
    r.held_out = held_out(lab, model);
    if (round < o.rounds) {
      std::vector<FinDesign> picked;
      for (const auto k : choice.picks) {
        picked.push_back(choice.candidates[k].design);
        r.picked.push_back(choice.candidates[k].name);
      }
      lab.measure(picked, r.picked);
    } else {
      std::vector<FinDesign> all;
      for (const auto& cand : choice.candidates) all.push_back(cand.design);
      const std::vector<double> truth = lab.true_speeds(all);
      for (std::size_t i = 0; i < all.size(); ++i) {
        const SpeedInterval& s = choice.candidates[i].interval;
        ++result.intervals;
        result.checked.push_back(
            {choice.candidates[i].name, s.low_cm_s, s.nominal_cm_s, s.high_cm_s, truth[i]});
        result.covered += s.low_cm_s <= truth[i] && truth[i] <= s.high_cm_s ? 1 : 0;
      }
    }
    result.rounds.push_back(r);
    if (o.on_round != nullptr) (*o.on_round)(round, lab.simulations);
  }
  result.simulations = lab.simulations;
  return result;
}

namespace {

nlohmann::json held_out_json(const LabRound& r) {
  nlohmann::json out = nlohmann::json::array();
  for (const LabRound::HeldOut& h : r.held_out)
    out.push_back({{"fin", h.name},
                   {"predicted_cm_s", h.predicted_cm_s},
                   {"true_cm_s", h.true_cm_s},
                   {"error_fraction", h.error_fraction()}});
  return out;
}

}  // namespace

nlohmann::json lab_to_json(const LabOptions& o, const LabResult& r) {
  nlohmann::json rounds = nlohmann::json::array();
  for (const LabRound& x : r.rounds)
    rounds.push_back({{"fins_measured", x.fins_measured},
                      {"coefficients", x.coefficients},
                      {"predicted_best", x.best},
                      {"predicted_cm_s", x.predicted_cm_s},
                      {"predicted_95_cm_s", {x.low_cm_s, x.high_cm_s}},
                      {"true_cm_s", x.true_cm_s},
                      {"true_print_cm_s", x.true_print_cm_s},
                      {"error_fraction", x.error_fraction()},
                      {"covers", x.covers()},
                      {"picked_next", x.picked},
                      {"held_out", held_out_json(x)}});
  nlohmann::json checked = nlohmann::json::array();
  for (const auto& c : r.checked)
    checked.push_back({{"fin", c.name},
                       {"predicted_cm_s", c.nominal_cm_s},
                       {"predicted_95_cm_s", {c.low_cm_s, c.high_cm_s}},
                       {"true_print_cm_s", c.true_print_cm_s}});
  nlohmann::json out = {
      {"seed", o.seed},
      {"selection", o.random                                  ? "random"
                    : o.criterion == NextCriterion::kDOptimal ? "trials next, d-optimal"
                                                              : "trials next, prediction"},
      {"truth",
       {{"surge_drag_coefficient", o.truth.surge_drag_coefficient},
        {"fin_force_scale", o.truth.fin_force_scale},
        {"yaw_drag_scale", o.truth.yaw_drag_scale},
        {"body_mass_scale", o.truth.body_mass_scale},
        {"trial_noise", o.truth.trial_noise}}},
      {"rounds", rounds},
      {"coefficients", o.coefficients},
      {"coverage", {{"intervals", r.intervals}, {"covered", r.covered}, {"checked", checked}}}};
  if (o.truth.out_of_family)  // absent: the in-family lab's file of before
    out["truth"]["out_of_family"] = {{"segments", o.truth.segments},
                                     {"hydro_forces", "distributed"},
                                     {"added_mass_coupling", true},
                                     {"damping_scale", o.truth.damping_scale},
                                     {"modulus_factor", o.truth.modulus_factor}};
  if (o.measured_prints)  // absent: calibrated on the designs as planned, as before
    out["measured_prints"] = {{"caliper_sd_mm", o.truth.caliper_sd_m * 1e3},
                              {"cantilever_modulus_sd", o.truth.cantilever_modulus_sd}};
  return out;
}

}  // namespace finforge
