// trials next: a fin swum already is the same trial whatever its chain, timing or calibration, and is not
// picked again (unless replicating); candidates may vary the gait; the prediction criterion picks the
// predicted optimum first, then fins that lower the candidates' prediction variance.
#include "trials/next_fins.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "core/error.h"
#include "materials/material_database.h"
#include "materials/material_match.h"
#include "sim/design_io.h"
#include "trials/trial_part.h"

namespace finforge {
namespace {

FinDesign calibrated_lab() {
  return read_design_file(FINFORGE_SOURCE_DIR "/examples/trials/calibrated_lab.json",
                          &default_material_database());
}

TEST(SameTrial, IgnoresChainTimingAndCoefficientsButNotThePartOrTheGait) {
  const FinDesign a = calibrated_lab();
  FinDesign b = timed_as_in_the_tank(a, TrialPlanDef{});
  b.fin.segments = 24;
  b.simulation.hydro_distribution = HydroDistribution::kDistributed;
  b.body.surge_drag_coefficient = 0.3;  // a later calibration's
  b.calibration.reset();
  b.description = "as planned";
  b.gait.amplitude_rad *= 1 + 2e-13;  // written and read back by an older writer: 14.999999999997 deg
  EXPECT_TRUE(same_trial(a, b));
  FinDesign thicker = b;
  thicker.fin.thickness_m = 1.5e-3;
  EXPECT_FALSE(same_trial(a, thicker));
  FinDesign faster = b;
  faster.gait.frequency_hz = 1.2;
  EXPECT_FALSE(same_trial(a, faster));
  FinDesign other = b;
  other.body.mass_kg *= 1.5;  // another robot
  EXPECT_FALSE(same_trial(a, other));
}

TEST(NextCandidates, EachMaterialAndThicknessAtEachFrequencyNamedByIt) {
  const MaterialDatabase& db = default_material_database();
  NextOptions o;
  o.resins = {"FLX980", "RGD835"};
  const std::size_t one_gait = printable_candidates(db, calibrated_lab(), o).size();
  o.frequencies_hz = {0.6, 1.5};
  const std::vector<NextCandidate> c = printable_candidates(db, calibrated_lab(), o);
  ASSERT_EQ(c.size(), 2 * one_gait);
  std::set<std::string> names;
  for (const NextCandidate& k : c) {
    names.insert(k.name);
    const double f = k.design.gait.frequency_hz;
    EXPECT_TRUE(f == 0.6 || f == 1.5) << f;
    EXPECT_NE(k.name.find(f == 0.6 ? "_0.6Hz" : "_1.5Hz"), std::string::npos) << k.name;
  }
  EXPECT_EQ(names.size(), c.size());
  o.frequencies_hz = {0.9, 0.9001};  // one name, one design file: refused
  EXPECT_THROW(printable_candidates(db, calibrated_lab(), o), InputError);
  o.frequencies_hz = {30.0};
  try {
    printable_candidates(db, calibrated_lab(), o);
    FAIL() << "a 30 Hz gait was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--frequencies: 30 Hz"), std::string::npos) << e.what();
  }
}

TEST(NextCandidates, AllSwumAlreadyIsRefusedBeforeAnySimulation) {
  const FinDesign cal = calibrated_lab();
  const std::vector<NextCandidate> c = given_candidates(cal, {cal}, {"the_fin"});
  NextOptions o;
  o.measured = {timed_as_in_the_tank(cal, TrialPlanDef{})};
  int simulated = 0;
  const BatchProgress progress = [&](std::size_t, std::size_t) { ++simulated; };
  o.progress = &progress;
  try {
    choose_next_fins(default_material_database(), cal, c, o);
    FAIL() << "a measured fin was offered again";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--measured: all 1 candidates were swum already"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(simulated, 0);
}

TEST(NextChoice, SkipsSwumFinsAndPicksTheOptimumFirstThenByPredictionVariance) {
  const FinDesign cal = calibrated_lab();
  std::vector<FinDesign> designs;
  std::vector<std::string> names;
  for (const char* code : {"FLX9860-DM", "FLX9885-DM", "FLX9895-DM", "RGD8530-DM"}) {
    designs.push_back(with_material(cal, default_material_database().at(code)));
    names.push_back(code);
  }
  NextOptions o;
  o.fins = 4;
  o.settle_s = 0.0;  // 10 s a simulation: a test's budget
  o.threads = 2;
  o.measured = {designs[0]};
  const NextChoice choice =
      choose_next_fins(default_material_database(), cal, given_candidates(cal, designs, names), o);
  ASSERT_EQ(choice.picks.size(), 3u);  // four candidates, one swum
  EXPECT_TRUE(choice.measured[0]);
  EXPECT_EQ(std::count(choice.picks.begin(), choice.picks.end(), 0u), 0);
  ASSERT_NE(choice.optimum, 0u);  // FLX9885-DM is the fastest of the four on this calibration
  EXPECT_EQ(choice.picks.front(), choice.optimum);
  EXPECT_EQ(choice.gain_key, "prediction_variance_gain");
  for (const double g : choice.gain) EXPECT_GE(g, 0.0);
  EXPECT_GT(choice.gain.front(), 0.0);
  // The optimum swum already is not forced first: its trials confirmed it.
  NextOptions swum_optimum = o;
  swum_optimum.measured = {designs[choice.optimum]};
  const NextChoice other =
      choose_next_fins(default_material_database(), cal, given_candidates(cal, designs, names), swum_optimum);
  EXPECT_EQ(other.optimum, choice.optimum);
  EXPECT_EQ(std::count(other.picks.begin(), other.picks.end(), choice.optimum), 0);
  EXPECT_EQ(other.picks.size(), 3u);
  // Replicating, the swum fin may be picked: all four are.
  o.replicate = true;
  const NextChoice again =
      choose_next_fins(default_material_database(), cal, given_candidates(cal, designs, names), o);
  EXPECT_EQ(again.picks.size(), 4u);
}

}  // namespace
}  // namespace finforge
