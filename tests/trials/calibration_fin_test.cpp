// Calibrations that reach what no data sheet publishes: a known fin damping scale and modulus factor
// recovered from simulated fins, and a fin set that cannot see the damping refusing it. Several
// hundred simulations: out of the sanitizer passes (label external), as the same fit's code paths are
// in calibration_fit_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "materials/material_database.h"
#include "sim/batch.h"
#include "sim/calibration.h"
#include "sim/design_io.h"
#include "sim/voxel_field.h"
#include "trials/calibration_fit.h"

namespace finforge {
namespace {

// Six fins of the paper's geometry, softest to stiffest, short runs; "measured" means from a hidden
// truth with the given coefficients and relative trial noise.
struct Lab {
  TrialPlan plan;
  FinMeans data;
};

Lab simulated_lab(double true_drag, double true_thrust, double noise, unsigned seed,
                  const std::function<void(FinDesign&)>& truth_also = {},
                  const std::vector<double>& moduli_gpa = {0.05, 0.15, 0.4, 0.9, 2.0, 4.0},
                  double damping_time_s = 0.01) {
  Lab lab;
  std::vector<FinDesign> truth;
  for (const double e_gpa : moduli_gpa) {
    PlannedFin f;
    f.id = std::to_string(e_gpa);
    f.id.insert(0, 1, 'E');
    f.design.fin.material.youngs_modulus_pa = e_gpa * 1e9;
    f.design.simulation.duration_s = 6.0;
    f.design.fin.damping_time_s = damping_time_s;
    lab.plan.fins.push_back(f);
    FinDesign t = f.design;
    t.body.surge_drag_coefficient = true_drag;
    t.water.fin_added_mass_coefficient = true_thrust;
    if (truth_also) truth_also(t);
    truth.push_back(t);
  }
  const auto r = simulate_all(truth, 2);
  std::mt19937 rng(seed);
  std::normal_distribution<double> z;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double v = r[i].steady_speed_m_s * 100, n = 5;
    double sum = 0, ss = 0;
    for (int k = 0; k < n; ++k) {
      const double y = v * (1 + noise * z(rng));
      sum += y, ss += y * y;
    }
    lab.data.mean_cm_s.push_back(sum / n);
    lab.data.sd_cm_s.push_back(std::sqrt(std::max(0.0, (ss - sum * sum / n) / (n - 1))));
    lab.data.n.push_back(5);
  }
  return lab;
}

// What the data sheet does not publish: a fin damping 4 x the loss factor's, a modulus half the sheet's.
TEST(Calibrate, RecoversAKnownDampingScaleAndModulusFactor) {
  // A retardation time of 40 ms (a loss factor of 0.23 at 0.9 Hz, a rubbery grade's) that is really 160 ms.
  const Lab damped = simulated_lab(
      0.3, 1.0, 0.005, 4, [](FinDesign& d) { d.fin.damping_scale = 4.0; }, {0.05, 0.15, 0.4, 0.9, 2.0, 4.0},
      0.04);
  Calibration c;
  calibrate(damped.plan, damped.data, "drag+damping", 2, c);
  ASSERT_TRUE(c.done);
  ASSERT_EQ(c.coefficients.size(), 2u);
  EXPECT_EQ(c.coefficients[1].key, "damping_scale");
  EXPECT_LT(c.coefficients[1].ci95_low, 4.0);
  EXPECT_GT(c.coefficients[1].ci95_high, 4.0);
  EXPECT_NEAR(c.coefficients[1].after, 4.0, 0.8);
  EXPECT_EQ(calibrated(damped.plan.fins[0].design, c).fin.damping_scale, c.coefficients[1].after);
  const Lab soft = simulated_lab(0.3, 1.0, 0.005, 5, [](FinDesign& d) { d.fin.modulus_factor = 0.5; });
  Calibration m;
  calibrate(soft.plan, soft.data, "drag+modulus", 2, m);
  ASSERT_TRUE(m.done);
  ASSERT_EQ(m.coefficients.size(), 2u);
  EXPECT_EQ(m.coefficients[1].key, "modulus_factor");
  EXPECT_LT(m.coefficients[1].ci95_low, 0.5);
  EXPECT_GT(m.coefficients[1].ci95_high, 0.5);
  // AICc finds the modulus factor among the candidates.
  Calibration chosen;
  calibrate(soft.plan, soft.data, "auto+fin", 2, chosen);
  ASSERT_TRUE(chosen.done);
  EXPECT_EQ(chosen.coefficients.back().key, "modulus_factor");
}

TEST(Calibrate, RigidFinsCannotIdentifyTheDampingAndSaySo) {
  const Lab rigid = simulated_lab(0.25, 1.0, 0.01, 6, {}, {2.0, 2.5, 3.0, 3.5, 4.0, 5.0});
  Calibration c;
  calibrate(rigid.plan, rigid.data, "drag+damping", 2, c);
  ASSERT_TRUE(c.done);
  ASSERT_EQ(c.coefficients.size(), 1u);  // the damping left out
  EXPECT_EQ(c.coefficients[0].key, "surge_drag_coefficient");
  ASSERT_FALSE(c.warnings.empty());
  EXPECT_NE(c.warnings[0].find("damping_scale: these fins cannot identify it"), std::string::npos)
      << c.warnings[0];
  EXPECT_EQ(calibrated(rigid.plan.fins[0].design, c).fin.damping_scale, 1.0);
}

// A J850 blend whose true stiffness follows another mixing law than the GEM finforge assumes:
// Lichtenecker's logarithmic rule, ln E = phi ln E_rigid + (1 - phi) ln E_soft, with no percolation at
// all (a structural gap, not a coefficient). Six uniform voxel fins measured, the percolation factor
// fitted: the GEM's rise moves to where the tank saw it, and two fractions never measured are predicted
// closer than before.
struct VoxelLab {
  TrialPlan plan, held_out;
  FinMeans data;
  std::vector<double> held_out_truth_cm_s;
};

VoxelLab lichtenecker_lab(const std::vector<double>& measured, const std::vector<double>& held_out) {
  const MaterialDatabase j850 =
      read_material_database("", FINFORGE_SOURCE_DIR "/materials/j850_printer.json");
  FinDesign base = read_design_file(FINFORGE_SOURCE_DIR "/examples/voxel_graded_fin.json", &j850);
  base.simulation.duration_s = 6.0;
  base.fin.segments = 6;
  const auto fins = [&](const std::vector<double>& fractions, TrialPlan& plan) {
    std::vector<FinDesign> truth;
    for (const double phi : fractions) {
      PlannedFin p;
      p.id = "phi" + std::to_string(phi);
      p.design = base;
      p.design.fin.voxel_field.points = {{0.0, phi}, {1.0, phi}};
      plan.fins.push_back(p);
      const VoxelField& field = p.design.fin.voxel_field;
      FinDesign t = p.design;
      t.fin.material = blend_material(field, phi);
      t.fin.material.youngs_modulus_pa = std::exp(phi * std::log(field.rigid.youngs_modulus_pa) +
                                                  (1.0 - phi) * std::log(field.soft.youngs_modulus_pa));
      t.fin.voxel_field = {};
      truth.push_back(t);
    }
    std::vector<double> v;
    for (const SimulationResult& r : simulate_all(truth, 2)) v.push_back(r.steady_speed_m_s * 100.0);
    return v;
  };
  VoxelLab lab;
  for (const double v : fins(measured, lab.plan)) {
    lab.data.mean_cm_s.push_back(v);
    lab.data.sd_cm_s.push_back(0.01 * v);
    lab.data.n.push_back(5);
  }
  lab.held_out_truth_cm_s = fins(held_out, lab.held_out);
  return lab;
}

TEST(Calibrate, PlacesTheVoxelBlendsPercolationFromMeasuredVoxelFins) {
  const VoxelLab lab = lichtenecker_lab({0.1, 0.25, 0.4, 0.55, 0.7, 0.85}, {0.33, 0.62});
  Calibration c;
  calibrate(lab.plan, lab.data, "drag+percolation", 2, c);
  ASSERT_TRUE(c.done) << c.skipped_because;
  ASSERT_EQ(c.coefficients.size(), 2u);
  EXPECT_EQ(c.coefficients[1].key, "percolation_factor");
  // Measured: phi_c x 1.50 (1.42 .. 1.59); the held-out errors 259 % -> 39 % (phi 0.33), 45 % -> 20 %
  // (0.62): the GEM's sharp rise cannot follow a law without one, but it moves to where the tank saw it.
  EXPECT_GT(c.coefficients[1].ci95_low, 1.0);
  EXPECT_LT(c.rms_after_cm_s, 0.5 * c.rms_before_cm_s);
  std::vector<FinDesign> before, after;
  for (const PlannedFin& p : lab.held_out.fins) {
    before.push_back(p.design);
    after.push_back(calibrated(p.design, c));
  }
  const auto b = simulate_all(before, 2), a = simulate_all(after, 2);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double truth = lab.held_out_truth_cm_s[i];
    const double err_before = std::abs(b[i].steady_speed_m_s * 100.0 / truth - 1.0);
    const double err_after = std::abs(a[i].steady_speed_m_s * 100.0 / truth - 1.0);
    EXPECT_LT(err_after, err_before) << lab.held_out.fins[i].id;
  }
  // Among auto+fin's candidates, AICc takes the percolation (measured: AICc 8.3 against 13.0 for the
  // drag alone and 15.4 for drag and thrust).
  Calibration chosen;
  calibrate(lab.plan, lab.data, "auto+fin", 2, chosen);
  ASSERT_TRUE(chosen.done);
  EXPECT_EQ(chosen.coefficients.back().key, "percolation_factor");
  // Rectangles of one catalogue material cannot see it, and say so.
  const Lab catalogue = simulated_lab(0.3, 1.0, 0.005, 7);
  Calibration plain;
  calibrate(catalogue.plan, catalogue.data, "drag+percolation", 2, plain);
  ASSERT_TRUE(plain.done);
  ASSERT_EQ(plain.coefficients.size(), 1u);
  ASSERT_FALSE(plain.warnings.empty());
  EXPECT_NE(plain.warnings[0].find("percolation_factor: these fins cannot identify it"), std::string::npos);
}

}  // namespace
}  // namespace finforge
