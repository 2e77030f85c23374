#include "sim/analytic_model.h"

#include <gtest/gtest.h>

namespace finforge {
namespace {

FinDesign paper_fin(double modulus_pa) {
  FinDesign d;
  d.fin.thickness_m = 0.0003;
  d.fin.material.youngs_modulus_pa = modulus_pa;
  return d;
}

TEST(AnchoredModel, RigidFinThrustAtRestMatchesTheTipFormula) {
  // A rigid plate (N = 1) pivoting at its base: tip lateral speed L theta', mean thrust m <v^2>/2 at
  // small angles; the segment's own reactive force has no mean x-component to first order.
  FinDesign d = paper_fin(1.9e9);
  d.fin.segments = 1;
  d.gait.amplitude_rad = 0.05;
  const double tip_speed_amplitude = d.fin.length_m * d.gait.amplitude_rad * 2 * 3.14159265358979 * 0.9;
  const double expected =
      0.25 * added_mass_per_length(d.fin, d.water) * tip_speed_amplitude * tip_speed_amplitude;
  EXPECT_NEAR(anchored_mean_thrust(d, 0.0), expected, 0.03 * expected);
}

TEST(AnchoredModel, ThrustFallsWithStreamSpeedAndBalancesDrag) {
  const FinDesign d = paper_fin(1.0e9);
  const AnalyticPrediction p = predict_anchored(d);
  EXPECT_GT(p.thrust_at_rest_n, 0.0);
  EXPECT_GT(p.speed_m_s, 0.005);
  EXPECT_LT(p.thrust_at_speed_n, p.thrust_at_rest_n);
  const double drag =
      0.5 * 1000 * d.body.surge_drag_coefficient * d.body.wetted_area_m2 * p.speed_m_s * p.speed_m_s;
  EXPECT_NEAR(p.thrust_at_speed_n, drag, 0.02 * drag);
}

TEST(AnchoredModel, IntermediateStiffnessIsFastest) {
  const double soft = predict_anchored(paper_fin(0.02e9)).speed_m_s;
  const double mid = predict_anchored(paper_fin(1.0e9)).speed_m_s;
  const double stiff = predict_anchored(paper_fin(50e9)).speed_m_s;
  EXPECT_GT(mid, 1.2 * soft);
  EXPECT_GT(mid, 1.2 * stiff);
}

}  // namespace
}  // namespace finforge
