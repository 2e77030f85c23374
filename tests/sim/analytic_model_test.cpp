#include "sim/analytic_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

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

TEST(AnchoredModel, TheExtrapolatedThrustConvergesAtSecondOrderInTheStep) {
  // Richardson's 2 T(dt) - T(2 dt) cancels the scheme's first-order error: halving the step quarters
  // what is left, and the default step's thrust is within 0.3 % of a step eight times finer (the speed,
  // where that thrust meets a drag rising as U^2, within 6e-4).
  const FinDesign d = paper_fin(1.0e9);
  const double stream = 0.03;
  const double reference = anchored_mean_thrust(d, stream, 3200);
  const double coarse = anchored_mean_thrust(d, stream, 200) - reference;
  const double fine = anchored_mean_thrust(d, stream, 400) - reference;
  EXPECT_GT(coarse / fine, 3.0);
  EXPECT_LT(coarse / fine, 5.0);
  EXPECT_LT(std::abs(anchored_mean_thrust(d, stream) - reference), 3e-3 * std::abs(reference));
  EXPECT_THROW(anchored_mean_thrust(d, stream, 3), std::invalid_argument);
}

TEST(AnchoredModel, AThrustIsThatOfThePeriodicStateWhereverItStarted) {
  // The root search starts each speed from the last one's state; the thrust at the balance speed must
  // not depend on that: it equals the thrust from rest to the cycles' tolerance. A soft fin, whose
  // start-up decays slowest, is the hard case (four fixed cycles left it 3 % off).
  for (const double modulus : {0.2e9, 1.0e9}) {
    const FinDesign d = paper_fin(modulus);
    const AnalyticPrediction p = predict_anchored(d);
    ASSERT_GT(p.speed_m_s, 0.005) << modulus;
    const double from_rest = anchored_mean_thrust(d, p.speed_m_s);
    EXPECT_NEAR(p.thrust_at_speed_n, from_rest, 1e-6 * std::abs(from_rest)) << modulus;
  }
}

}  // namespace
}  // namespace finforge
