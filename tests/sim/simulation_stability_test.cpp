// Stable everywhere a user may go: N 1..50, E 0.1 MPa .. 50 GPa, step 0.1 .. 5 ms.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "sim/simulation.h"

namespace finforge {
namespace {

class StabilityCorner : public testing::TestWithParam<std::tuple<int, double, double>> {};

TEST_P(StabilityCorner, StaysFiniteAndPhysical) {
  const auto [segments, modulus_pa, step_s] = GetParam();
  FinDesign d;
  d.fin.segments = segments;
  d.fin.material.youngs_modulus_pa = modulus_pa;
  d.simulation.time_step_s = step_s;
  // The fine step on the long chain costs most; one whole cycle still exercises it fully.
  d.simulation.duration_s = (segments >= 20 && step_s < 1e-3) ? 1.2 : 3.0;
  const SimulationResult r = simulate(make_model(d));
  ASSERT_TRUE(r.valid) << r.error;
  EXPECT_TRUE(std::isfinite(r.mean_speed_m_s));
  EXPECT_GT(r.mean_speed_m_s, -0.01);
  EXPECT_LT(r.mean_speed_m_s, 0.2);  // a 14 cm fish at 0.9 Hz does not swim 20 cm/s
  EXPECT_LT(std::abs(r.heading_change_rad), 0.5);
  EXPECT_LE(r.peak_servo_torque_n_m, d.gait.servo_torque_limit_n_m + 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Corners, StabilityCorner,
                         testing::Combine(testing::Values(1, 2, 10, 50),
                                          testing::Values(0.1e6, 1e6, 1.9e9, 50e9),
                                          testing::Values(1e-4, 5e-3)));

TEST(Stability, DistributedForcesAreStableOnTheLongChain) {
  for (const double modulus : {0.1e6, 50e9}) {
    FinDesign d;
    d.fin.segments = 50;
    d.fin.material.youngs_modulus_pa = modulus;
    d.simulation.hydro_distribution = HydroDistribution::kDistributed;
    d.simulation.time_step_s = 5e-3;
    d.simulation.duration_s = 3.0;
    const SimulationResult r = simulate(make_model(d));
    EXPECT_TRUE(r.valid) << r.error;
  }
}

TEST(Stability, ADivergingRunIsReportedInvalidWithAReason) {
  // 20 ms steps on a 50-segment chain driven at 20 Hz past its bounds: whatever happens must come back
  // as a result, not a crash; if it is invalid the reason is given.
  FinDesign d;
  d.fin.segments = 50;
  d.gait.frequency_hz = 20.0;
  d.gait.amplitude_rad = 1.3;
  d.simulation.time_step_s = 0.02;
  d.simulation.duration_s = 2.0;
  const SimulationResult r = simulate(make_model(d));
  if (!r.valid) {
    EXPECT_FALSE(r.error.empty());
  } else {
    EXPECT_TRUE(std::isfinite(r.mean_speed_m_s));
  }
}

}  // namespace
}  // namespace finforge
