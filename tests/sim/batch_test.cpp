// simulate_all and the modulus sweep: the same numbers as one simulate() per design, whatever the
// thread count; and the steady window's arithmetic.
#include "sim/batch.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "sim/sweep.h"

namespace finforge {
namespace {

std::vector<FinDesign> three_stiffnesses() {
  std::vector<FinDesign> designs(3);
  designs[0].fin.material.youngs_modulus_pa = 2e6;
  designs[1].fin.material.youngs_modulus_pa = 13e6;
  designs[2].fin.material.youngs_modulus_pa = 1.9e9;
  for (auto& d : designs) d.simulation.duration_s = 3.0;
  return designs;
}

TEST(SimulateAll, EqualsOneSimulationPerDesignForAnyThreadCount) {
  const auto designs = three_stiffnesses();
  for (const int threads : {1, 2, 5}) {
    const auto results = simulate_all(designs, threads);
    ASSERT_EQ(results.size(), designs.size());
    for (std::size_t i = 0; i < designs.size(); ++i) {
      const SimulationResult one = simulate(make_model(designs[i]));
      EXPECT_TRUE(results[i].valid);
      EXPECT_EQ(results[i].mean_speed_m_s, one.mean_speed_m_s) << threads << " threads, design " << i;
      EXPECT_EQ(results[i].steady_speed_m_s, one.steady_speed_m_s);
      EXPECT_EQ(results[i].mean_servo_power_w, one.mean_servo_power_w);
    }
  }
  // Physics, not just plumbing: the rubber-like 13 MPa fin out-swims the 2 GPa one at 1 mm.
  const auto results = simulate_all(designs, 0);
  EXPECT_GT(results[1].mean_speed_m_s, results[2].mean_speed_m_s);
}

// The progress hook counts 1 .. N once each, one call at a time, and changes no number.
TEST(SimulateAll, ProgressCountsEveryRunOnceAndMovesNoNumber) {
  const auto designs = three_stiffnesses();
  std::vector<std::size_t> counts;
  const BatchProgress progress = [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(total, designs.size());
    counts.push_back(done);
  };
  const auto with = simulate_all(designs, 3, nullptr, &progress);
  EXPECT_EQ(counts, (std::vector<std::size_t>{1, 2, 3}));
  const auto without = simulate_all(designs, 3);
  for (std::size_t i = 0; i < designs.size(); ++i)
    EXPECT_EQ(with[i].mean_speed_m_s, without[i].mean_speed_m_s);
  counts.clear();
  const BatchProgress moduli = [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(total, 4u);
    counts.push_back(done);
  };
  sweep_modulus(designs[0], {1e6, 2e6, 3e6, 4e6}, SweepModel::kAnchored, 2, &moduli);  // the model counts too
  EXPECT_EQ(counts, (std::vector<std::size_t>{1, 2, 3, 4}));
}

TEST(SimulateAll, AnInvalidDesignThrowsItsInputErrorOnTheCaller) {
  auto designs = three_stiffnesses();
  designs[1].fin.segments = 0;
  EXPECT_THROW(simulate_all(designs, 2), InputError);
  EXPECT_TRUE(simulate_all(std::vector<FinDesign>{}, 2).empty());
}

TEST(ModulusSweep, RangeParsesWithUnitsAndRefusesBadRanges) {
  const auto v = parse_modulus_range("1MPa:3MPa:1MPa", "--sweep-modulus");
  ASSERT_EQ(v.size(), 3u);
  EXPECT_DOUBLE_EQ(v[2], 3e6);
  EXPECT_THROW(parse_modulus_range("1MPa:3MPa", "--sweep-modulus"), InputError);
  EXPECT_THROW(parse_modulus_range("3MPa:1MPa:1MPa", "--sweep-modulus"), InputError);
  EXPECT_THROW(parse_modulus_range("1MPa:3MPa:0MPa", "--sweep-modulus"), InputError);
  EXPECT_THROW(parse_modulus_range("1:3:1", "--sweep-modulus"), InputError);
}

TEST(ModulusSweep, ArgmaxIsTheFastestValidPointAndDoesNotDependOnThreads) {
  FinDesign base;
  base.simulation.duration_s = 3.0;
  const std::vector<double> moduli{1e6, 13e6, 1e9};
  const ModulusSweep one = sweep_modulus(base, moduli, SweepModel::kSimulation, 1);
  const ModulusSweep two = sweep_modulus(base, moduli, SweepModel::kSimulation, 2);
  EXPECT_EQ(sweep_csv(one), sweep_csv(two));
  EXPECT_EQ(one.best, 1u);  // the printed 1 mm fin is fastest near 10-15 MPa
  EXPECT_NE(sweep_summary(one).find("argmax: E = 0.013 GPa"), std::string::npos) << sweep_summary(one);
  const std::string csv = sweep_csv(one);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "youngs_modulus_gpa,fin_stiffness_n_m,speed_cm_s,steady_speed_cm_s,valid");
  const ModulusSweep anchored = sweep_modulus(base, moduli, SweepModel::kAnchored, 2);
  EXPECT_EQ(sweep_csv(anchored).substr(0, 48), "youngs_modulus_gpa,fin_stiffness_n_m,speed_cm_s,");
}

TEST(SteadyWindow, IsTheLastWholeCyclesThatFit) {
  // 10 s at 0.9 Hz: 9 whole cycles; the last 3 are cycles 6..9, i.e. 6.667 s .. 10 s.
  const SteadyWindow w = steady_window(2500, 0.004, 0.9, 3);
  EXPECT_EQ(w.end_step, 2500);
  EXPECT_EQ(w.start_step, 1667);
  // Asking for more cycles than fit takes all that fit; none fits: the whole run.
  EXPECT_EQ(steady_window(2500, 0.004, 0.9, 50).start_step, 0);
  const SteadyWindow none = steady_window(100, 0.004, 0.9, 3);
  EXPECT_EQ(none.start_step, 0);
  EXPECT_EQ(none.end_step, 100);
}

TEST(SteadyWindow, SpeedIsAlongTheMeanHeading) {
  // 0.3 m along +y over 10 s, heading +90 deg at both ends: 3 cm/s forward.
  const double half_pi = std::acos(0.0);
  EXPECT_NEAR(steady_speed_along_heading({0, 0, half_pi}, {0, 0.3, half_pi}, 10.0), 0.03, 1e-15);
  // Sideways motion is not forward speed.
  EXPECT_NEAR(steady_speed_along_heading({0, 0, 0}, {0, 0.3, 0}, 10.0), 0.0, 1e-15);
}

}  // namespace
}  // namespace finforge
