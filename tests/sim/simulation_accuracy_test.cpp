// Convergence in the step and in the number of segments.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/simulation.h"

namespace finforge {
namespace {

double mean_speed(FinDesign d) {
  const SimulationResult r = simulate(make_model(d));
  EXPECT_TRUE(r.valid) << r.error;
  return r.mean_speed_m_s;
}

class StepConvergence : public testing::TestWithParam<double> {};

TEST_P(StepConvergence, DefaultStepIsWithinOnePercentOfAQuarterStep) {
  FinDesign d;
  d.fin.material.youngs_modulus_pa = GetParam();
  const double coarse = mean_speed(d);
  d.simulation.time_step_s /= 4.0;
  const double fine = mean_speed(d);
  EXPECT_NEAR(coarse, fine, 0.01 * std::abs(fine)) << "coarse " << coarse << " fine " << fine;
}

INSTANTIATE_TEST_SUITE_P(AcrossModuli, StepConvergence, testing::Values(1e6, 13e6, 100e6, 1.9e9, 50e9));

TEST(SegmentConvergence, TenOrMoreSegmentsAgreeWithFiftyWithinTwoPercent) {
  // Documented tolerance: results for N >= 10 lie within 2 % of N = 50 (docs/physics.md, "Segments").
  for (const double modulus : {13e6, 1.9e9}) {
    FinDesign d;
    d.fin.material.youngs_modulus_pa = modulus;
    d.fin.segments = 50;
    const double reference = mean_speed(d);
    for (const int n : {10, 20}) {
      d.fin.segments = n;
      EXPECT_NEAR(mean_speed(d), reference, 0.02 * reference) << "N = " << n << ", E = " << modulus;
    }
  }
}

}  // namespace
}  // namespace finforge
