// The print's modulus spread in a speed interval, by source: a banded fin's grades (each code once, its
// bands moved together) and a voxel fin's resins and blend law, each alone.
#include "materials/speed_interval.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "materials/material_database.h"
#include "sim/design_io.h"
#include "sim/simulation.h"

namespace finforge {
namespace {

double steady_cm_s(const FinDesign& d) {
  return simulate(make_model(d)).steady_speed_m_s * 100.0;
}

double range_sd(double a, double nominal, double b) {
  return (std::max({a, nominal, b}) - std::min({a, nominal, b})) / std::sqrt(12.0);
}

FinDesign banded(const MaterialDatabase& db) {
  FinDesign d;
  d.fin.segments = 6;
  d.simulation.duration_s = 6.0;
  for (const auto& [end, code] : {std::pair{0.4, "FLX9895-DM"}, {0.7, "FLX9870-DM"}, {1.0, "FLX9895-DM"}})
    d.fin.bands.push_back({end, db.fin_material(code, "test")});
  return d;
}

TEST(SpeedIntervalSources, ABandedFinSpreadsEachGradeOnceWithAllItsBands) {
  const MaterialDatabase& db = default_material_database();
  ThreadPool pool(2);
  const FinDesign d = banded(db);
  const SpeedInterval s = predict_speed_interval(db, d, pool);
  ASSERT_TRUE(s.per_source);
  ASSERT_EQ(s.modulus_sources_sd_cm_s.size(), 2u);  // FLX9895-DM (two bands) and FLX9870-DM
  EXPECT_EQ(s.modulus_sources_sd_cm_s[0].first, "FLX9895-DM");
  EXPECT_EQ(s.modulus_sources_sd_cm_s[1].first, "FLX9870-DM");
  EXPECT_EQ(s.simulations, 1 + 2 * 2 + 2);  // nominal, two sources, the thickness error
  // The first source: both FLX9895-DM bands at its range's ends together, the middle band nominal.
  const FinMaterial& m = d.fin.bands[0].material;
  FinDesign low = d, high = d;
  for (const int i : {0, 2}) {
    low.fin.bands[i].material.youngs_modulus_pa = m.modulus_min_pa;
    high.fin.bands[i].material.youngs_modulus_pa = m.modulus_max_pa;
  }
  const double nominal = steady_cm_s(d);
  EXPECT_DOUBLE_EQ(s.nominal_cm_s, nominal);
  EXPECT_DOUBLE_EQ(s.modulus_sources_sd_cm_s[0].second,
                   range_sd(steady_cm_s(low), nominal, steady_cm_s(high)));
  const double a = s.modulus_sources_sd_cm_s[0].second, b = s.modulus_sources_sd_cm_s[1].second;
  EXPECT_GT(a, 0.0);
  EXPECT_GT(b, 0.0);
  EXPECT_DOUBLE_EQ(s.modulus_sd_cm_s, std::sqrt(a * a + b * b));
  EXPECT_GT(s.thickness_sd_cm_s, 0.0);  // a banded print has the printer's thickness error too
  EXPECT_TRUE(speed_interval_to_json(s).contains("sd_modulus_sources"));
}

TEST(SpeedIntervalSources, AVoxelFinSpreadsItsResinsAndItsBlendLawEachAlone) {
  const MaterialDatabase db = read_material_database("", FINFORGE_SOURCE_DIR "/materials/j850_printer.json");
  FinDesign d = read_design_file(FINFORGE_SOURCE_DIR "/examples/voxel_graded_fin.json", &db);
  d.simulation.duration_s = 6.0;
  ThreadPool pool(2);
  const SpeedInterval s = predict_speed_interval(db, d, pool);
  ASSERT_EQ(s.modulus_sources_sd_cm_s.size(), 4u);
  EXPECT_EQ(s.modulus_sources_sd_cm_s[0].first, d.fin.voxel_field.soft.code);
  EXPECT_EQ(s.modulus_sources_sd_cm_s[1].first, d.fin.voxel_field.rigid.code);
  EXPECT_EQ(s.modulus_sources_sd_cm_s[2].first, "blend percolation threshold");
  // The threshold alone, at the ends of its range: what the third source reports.
  FinDesign low = d, high = d;
  low.fin.voxel_field.law.percolation_threshold = d.fin.voxel_field.law.percolation_min;
  high.fin.voxel_field.law.percolation_threshold = d.fin.voxel_field.law.percolation_max;
  EXPECT_DOUBLE_EQ(s.modulus_sources_sd_cm_s[2].second,
                   range_sd(steady_cm_s(low), steady_cm_s(d), steady_cm_s(high)));
  for (const auto& [name, sd] : s.modulus_sources_sd_cm_s) EXPECT_GT(sd, 0.0) << name;
  EXPECT_GT(s.high_cm_s - s.low_cm_s, 0.0);
}

// The paper fin bound to FLX9895-DM, simulated 6 s.
FinDesign bound_fin(const MaterialDatabase& db) {
  FinDesign d;
  d.simulation.duration_s = 6.0;
  d.fin.material = db.fin_material("FLX9895-DM", "test");
  return d;
}

TEST(SpeedIntervalSources, AUniformBoundFinKeepsItsOneSourceAndItsJson) {
  const MaterialDatabase& db = default_material_database();
  ThreadPool pool(2);
  FinDesign d = bound_fin(db);
  const SpeedInterval s = predict_speed_interval(db, d, pool);
  EXPECT_FALSE(s.per_source);
  EXPECT_EQ(s.simulations, 5);
  FinDesign low = d, high = d;
  low.fin.material.youngs_modulus_pa = d.fin.material.modulus_min_pa;
  high.fin.material.youngs_modulus_pa = d.fin.material.modulus_max_pa;
  EXPECT_DOUBLE_EQ(s.modulus_sd_cm_s, range_sd(steady_cm_s(low), steady_cm_s(d), steady_cm_s(high)));
  EXPECT_FALSE(speed_interval_to_json(s).contains("sd_modulus_sources"));
}

// A calibration can end near a coefficient's range (a fin force scale of 9.8, its range 0.01 .. 10): the
// interval's derivative is one-sided there, not a +5 % design the simulator refuses.
TEST(SpeedIntervalSources, ACoefficientAtItsRangesEndGetsAOneSidedDerivative) {
  const MaterialDatabase& db = default_material_database();
  ThreadPool pool(2);
  FinDesign d = bound_fin(db);
  d.water.fin_added_mass_coefficient = 9.8;
  CalibrationDef c;
  c.coefficients = {"fin_added_mass_coefficient"};
  c.log_covariance = {0.01};
  d.calibration = c;
  const SpeedInterval s = predict_speed_interval(db, d, pool);
  ASSERT_TRUE(s.valid);
  FinDesign low = d;
  low.water.fin_added_mass_coefficient = 9.8 * std::exp(-kCoefficientLogStep);
  ASSERT_EQ(s.gradient_cm_s.size(), 1u);
  EXPECT_NEAR(s.gradient_cm_s[0], (steady_cm_s(d) - steady_cm_s(low)) / kCoefficientLogStep, 1e-9);
  EXPECT_GT(s.coefficients_sd_cm_s, 0.0);
}

}  // namespace
}  // namespace finforge
