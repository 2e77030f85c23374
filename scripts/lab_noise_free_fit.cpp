// The out-of-family lab without its noise: the lab's model (converged chains) calibrated on the truth's
// exact speeds of 12 nominal fins (the six paper fins at 0.9 Hz and six at 1.4 Hz, a lab's usual picks),
// then the two held-out fins and 54 candidates predicted against the truth. What is left is the
// structural gap no coefficient reaches; what a lab sees beyond it is noise (docs/lab-loop.md).
// argv: the coefficients (calibration_fit.h's names, default drag+damping+modulus), 1 to give the model
// the Munk term. Built and run by scripts/lab_noise_free_fit.sh.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "materials/material_database.h"
#include "materials/material_match.h"
#include "sim/batch.h"
#include "trials/calibration_fit.h"
#include "trials/tank_resolution.h"
#include "trials/trial_plan.h"
using namespace finforge;
// The truth's print of a nominal design (simulated_lab.cpp's LabTruth, out of family).
static void truth(FinDesign& t) {
  t.body.surge_drag_coefficient = 0.2;
  t.water.fin_added_mass_coefficient = 1.25;
  t.body.yaw_drag_coefficient_n_m_s2 *= 2.0;
  t.body.mass_kg *= 1.1;
  t.body.yaw_inertia_kg_m2 *= 1.1;
  t.fin.segments = 12;
  t.simulation.hydro_distribution = HydroDistribution::kDistributed;
  t.body.added_mass_coupling = true;
  t.fin.damping_scale = 2.5;
  t.fin.modulus_factor = 0.8;
}
struct F {
  std::string code;
  double h, f;
};
int main(int argc, char** argv) {
  const std::string coefficients = argc > 1 ? argv[1] : "drag+damping+modulus";
  const bool munk = argc > 2 && std::string(argv[2]) == "1";
  const MaterialDatabase& db = default_material_database();
  ThreadPool pool(2);
  auto design = [&](const F& x) {
    FinDesign d;
    d = timed_as_in_the_tank(with_material(d, db.at(x.code)), TrialPlanDef{});
    d.fin.thickness_m = x.h;
    d.gait.frequency_hz = x.f;
    d.body.added_mass_coupling = munk;
    return d;
  };
  std::vector<F> measured{
      {"FLX980", 1e-3, .9},        {"FLX9860-DM", 1e-3, .9},    {"FLX9885-DM", 1e-3, .9},
      {"FLX9895-DM", 1e-3, .9},    {"RGD8530-DM", 1e-3, .9},    {"RGD835", 1e-3, .9},
      {"FLX9885-DM", 2e-3, 1.4},   {"FLX9895-DM", 1.5e-3, 1.4}, {"FLX9840-DM", 2e-3, 1.4},
      {"FLX9860-DM", 1.5e-3, 1.4}, {"RGD8530-DM", 1e-3, 1.4},   {"FLX9850-DM", 1.5e-3, 1.4}};
  std::vector<F> check{{"FLX9870-DM", 1.25e-3, .9}, {"FLX9895-DM", .75e-3, .9}};
  for (std::string c : {"FLX980", "FLX9840-DM", "FLX9850-DM", "FLX9860-DM", "FLX9870-DM", "FLX9885-DM",
                        "FLX9895-DM", "RGD8530-DM", "RGD835"})
    for (double h : {1e-3, 1.5e-3, 2e-3})
      for (double f : {.9, 1.4}) check.push_back({c, h, f});
  std::vector<FinDesign> md, cd, tt;
  for (auto& x : measured) md.push_back(design(x));
  for (auto& x : check) cd.push_back(design(x));
  md = converged_for_the_tank(md, pool);
  cd = converged_for_the_tank(cd, pool);
  for (auto d : md) {
    truth(d);
    tt.push_back(d);
  }
  for (auto d : cd) {
    truth(d);
    tt.push_back(d);
  }
  const auto tr = simulate_all(tt, pool);
  TrialPlan plan;
  FinMeans data;
  for (std::size_t i = 0; i < md.size(); ++i) {
    PlannedFin p;
    p.id = "f" + std::to_string(i);
    p.design = md[i];
    p.predicted_cm_s = 1;
    plan.fins.push_back(p);
    data.mean_cm_s.push_back(tr[i].steady_speed_m_s * 100);
    data.sd_cm_s.push_back(0.005 * data.mean_cm_s.back());
    data.n.push_back(5);
  }
  Calibration c;
  calibrate(plan, data, coefficients, 2, c);
  std::printf("%s munk=%d: gap %.3f", coefficients.c_str(), munk, c.model_gap_fraction);
  for (auto& k : c.coefficients)
    std::printf("  %s %.3f [%.3g, %.3g]", k.key.c_str(), k.after, k.ci95_low, k.ci95_high);
  std::printf("\n");
  for (std::size_t i = 0; i < md.size(); ++i)
    std::printf("  fit %-12s %.2fmm %.1fHz  %+.1f%%\n", measured[i].code.c_str(), measured[i].h * 1e3,
                measured[i].f, 100 * (c.calibrated_cm_s[i] / data.mean_cm_s[i] - 1));
  std::vector<FinDesign> pred;
  for (auto& d : cd) pred.push_back(calibrated(d, c));
  const auto pr = simulate_all(pred, pool);
  std::vector<double> errs;
  for (std::size_t i = 0; i < cd.size(); ++i) {
    const double t = tr[md.size() + i].steady_speed_m_s * 100, p = pr[i].steady_speed_m_s * 100;
    const double e = 100 * (p / t - 1);
    if (i >= 2) errs.push_back(std::abs(e));
    std::printf("  %s %-12s %.2fmm %.1fHz  truth %.3f  model %.3f  %+.1f%%\n", i < 2 ? "HELD" : "cand",
                check[i].code.c_str(), check[i].h * 1e3, check[i].f, t, p, e);
  }
  std::sort(errs.begin(), errs.end());
  std::printf("candidates: median |err| %.1f%%, max %.1f%%\n", errs[errs.size() / 2], errs.back());
}
