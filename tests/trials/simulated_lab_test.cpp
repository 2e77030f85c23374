// The simulated lab (a hidden true robot): two rounds of trials next bring the predicted best fin within
// 10 % of the truth with an interval that covers it, and do better than the same number of random fins.
#include "trials/simulated_lab.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace finforge {
namespace {

TEST(SimulatedLab, TwoRoundsOfTrialsNextFindTheBestFinWithinTenPercentAndBeatRandomPicks) {
  double next_error = 0.0, random_error = 0.0;
  for (const std::uint64_t seed : {1, 2}) {
    LabOptions o;
    o.seed = seed;
    const LabResult next = run_simulated_lab(o, default_material_database());
    o.random = true;
    const LabResult random = run_simulated_lab(o, default_material_database());
    ASSERT_EQ(next.rounds.size(), 3u);
    EXPECT_EQ(next.rounds.back().fins_measured, 12);
    const LabRound& last = next.rounds.back();
    EXPECT_LT(last.error_fraction(), 0.10) << "seed " << seed;
    EXPECT_TRUE(last.covers()) << last.low_cm_s << " .. " << last.high_cm_s << " vs " << last.true_print_cm_s;
    EXPECT_LE(last.error_fraction(), next.rounds.front().error_fraction()) << "seed " << seed;
    // No fin is swum twice: none of the six (1 mm) is picked, nor a fin of an earlier round. The first
    // pick of a round is the predicted optimum unless it was swum already.
    for (const LabResult* arm : {&next, &random}) {
      std::set<std::string> swum{"FLX980_1mm",     "FLX9860-DM_1mm", "FLX9885-DM_1mm",
                                 "FLX9895-DM_1mm", "RGD8530-DM_1mm", "RGD835_1mm"};
      for (const LabRound& r : arm->rounds) {
        if (&r != &arm->rounds.back()) {
          EXPECT_EQ(r.picked.size(), 3u);
        }
        if (arm == &next && !r.picked.empty() && swum.count(r.best) == 0) {
          EXPECT_EQ(r.picked.front(), r.best);
        }
        for (const std::string& p : r.picked) EXPECT_TRUE(swum.insert(p).second) << p << " swum twice";
      }
    }
    // The six-fin round is the same for both arms.
    EXPECT_EQ(next.rounds.front().predicted_cm_s, random.rounds.front().predicted_cm_s);
    // The held-out fins are predicted after every calibration, never printed, and (in family, where
    // only coefficients differ) predicted within 10 % after the two rounds.
    for (const LabRound& r : next.rounds) {
      ASSERT_EQ(r.held_out.size(), 2u);
      for (const auto& h : r.held_out) {
        EXPECT_GT(h.predicted_cm_s, 0.0) << h.name;
        EXPECT_GT(h.true_cm_s, 0.0) << h.name;
        for (const LabRound& q : next.rounds)
          EXPECT_EQ(std::count(q.picked.begin(), q.picked.end(), h.name), 0) << h.name;
      }
    }
    EXPECT_LT(last.held_out_error(), 0.10) << "seed " << seed;
    next_error += last.error_fraction();
    random_error += random.rounds.back().error_fraction();
    EXPECT_GT(next.intervals, 0);
  }
  EXPECT_LT(next_error, random_error);
}

// The out-of-family truth differs in structure: its speeds are not finforge's at any drag, and its file
// says how it differs; prints measured on the bench change the calibration, not the truth.
TEST(SimulatedLab, TheOutOfFamilyTruthDiffersInStructureAndSaysHow) {
  LabOptions o;
  o.rounds = 0;
  std::vector<std::pair<int, long>> said;  // the progress a lab reports after each round
  const std::function<void(int, long)> on_round = [&](int round, long runs) {
    said.emplace_back(round, runs);
  };
  o.on_round = &on_round;
  const LabResult in = run_simulated_lab(o, default_material_database());
  ASSERT_EQ(said.size(), 1u);
  EXPECT_EQ(said[0].first, 0);
  EXPECT_EQ(said[0].second, in.simulations);
  o.on_round = nullptr;
  // Each print measured on the bench: the same truth and trials, a calibration on the prints as measured.
  o.measured_prints = true;
  const LabResult measured = run_simulated_lab(o, default_material_database());
  EXPECT_EQ(measured.rounds.front().held_out[0].true_cm_s, in.rounds.front().held_out[0].true_cm_s);
  EXPECT_NE(measured.rounds.front().held_out[0].predicted_cm_s, in.rounds.front().held_out[0].predicted_cm_s);
  EXPECT_EQ(lab_to_json(o, measured)["measured_prints"]["caliper_sd_mm"], 0.01);
  o.measured_prints = false;
  o.truth.out_of_family = true;
  const LabResult out = run_simulated_lab(o, default_material_database());
  EXPECT_NE(in.rounds.front().true_cm_s, out.rounds.front().true_cm_s);
  const nlohmann::json j = lab_to_json(o, out);
  EXPECT_EQ(j["truth"]["out_of_family"]["segments"], 12);
  EXPECT_EQ(j["truth"]["out_of_family"]["added_mass_coupling"], true);
  ASSERT_EQ(j["rounds"][0]["held_out"].size(), 2u);
  EXPECT_EQ(j["rounds"][0]["held_out"][0]["fin"], "FLX9870-DM_1.25mm");
  EXPECT_EQ(j["rounds"][0]["held_out"][1]["fin"], "FLX9895-DM_0.75mm");
  o.truth.out_of_family = false;
  EXPECT_FALSE(lab_to_json(o, in)["truth"].contains("out_of_family"));
}

}  // namespace
}  // namespace finforge
