// Lab predictions on converged chains: each fin climbs N, 2N, 4N, ... until its timed speed settles,
// a soft fin further than a rigid one; a converged plan says so and keeps its fins' chains.
#include "trials/tank_resolution.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/json_reader.h"
#include "materials/material_database.h"
#include "sim/design_io.h"
#include "sim/simulation.h"
#include "support/test_files.h"
#include "trials/trial_plan.h"

namespace finforge {
namespace {

using testing_support::scratch_dir;

FinDesign timed_fin(const std::string& code) {
  FinDesign d;
  d.fin.material.code = code;
  d.fin.material.youngs_modulus_pa = default_material_database().at(code).nominal_modulus_pa();
  return timed_as_in_the_tank(d, TrialPlanDef{});
}

double speed_at(FinDesign d, int segments) {
  d.fin.segments = segments;
  d.simulation.hydro_distribution = HydroDistribution::kDistributed;
  d.simulation.constraint_solver = ConstraintSolver::kChain;
  return simulate(make_model(d)).steady_speed_m_s;
}

TEST(TankResolution, ASoftFinClimbsFurtherThanARigidOneAndLandsNearTheFinestChain) {
  ThreadPool pool(2);
  const std::vector<FinDesign> fins{timed_fin("FLX9860-DM"), timed_fin("RGD835")};
  const std::vector<FinDesign> out = converged_for_the_tank(fins, pool);
  ASSERT_EQ(out.size(), 2u);
  for (const FinDesign& d : out) {
    EXPECT_EQ(d.simulation.hydro_distribution, HydroDistribution::kDistributed);
    EXPECT_EQ(d.simulation.constraint_solver, ConstraintSolver::kChain);
    EXPECT_EQ(d.simulation.duration_s, fins[0].simulation.duration_s);  // still timed as in the tank
    EXPECT_GE(d.fin.segments, 12);                                      // two doublings from 3 at least
  }
  EXPECT_GE(out[0].fin.segments, out[1].fin.segments);
  // Two doublings in a row within 1 % each: the rung is within a few percent of 48 segments, where
  // the paper's 3 lumped segments are not (the soft fin).
  for (const FinDesign& d : out) {
    const double converged = simulate(make_model(d)).steady_speed_m_s, finest = speed_at(d, 48);
    EXPECT_NEAR(converged, finest, 0.02 * finest) << d.fin.material.code << " on " << d.fin.segments;
  }
  const double lumped3 = simulate(make_model(fins[0])).steady_speed_m_s;
  EXPECT_GT(std::abs(lumped3 - speed_at(fins[0], 48)), 0.05 * speed_at(fins[0], 48));
}

TEST(TankResolution, TheSameChainsWhateverTheThreadCount) {
  const std::vector<FinDesign> fins{timed_fin("FLX9870-DM"), timed_fin("FLX9895-DM"), timed_fin("RGD835")};
  ThreadPool one(1), two(2);
  const std::vector<FinDesign> a = converged_for_the_tank(fins, one), b = converged_for_the_tank(fins, two);
  for (std::size_t i = 0; i < fins.size(); ++i) EXPECT_EQ(a[i].fin.segments, b[i].fin.segments);
  // The chain is the fin's own, not its file's: the rigid fin given on 48 segments climbs from 3 again.
  FinDesign fine = fins[2];
  fine.fin.segments = 48;
  EXPECT_EQ(converged_for_the_tank({fine}, one).front().fin.segments, a[2].fin.segments);
  EXPECT_LT(a[2].fin.segments, 48);
}

TEST(TankResolution, AConvergedPlanSaysSoAndKeepsItsFinsChains) {
  const auto dir = scratch_dir("converged_plan");
  FinDesign d;
  d.fin.material.code = "FLX9870-DM";
  d.fin.material.youngs_modulus_pa = default_material_database().at("FLX9870-DM").nominal_modulus_pa();
  const std::string file = (dir / "soft.json").string();
  write_design_file(file, d);
  TrialPlanDef def;
  def.replicates = 2;
  const TrialPlan plain = make_trial_plan({file}, def, default_material_database());
  EXPECT_FALSE(plan_to_json(plain).contains("converged"));  // plans of before: unchanged
  EXPECT_EQ(plain.fins[0].design.fin.segments, 3);
  def.converged = true;
  const TrialPlan plan = make_trial_plan({file}, def, default_material_database());
  const nlohmann::json j = plan_to_json(plan);
  EXPECT_EQ(j.at("converged"), true);
  EXPECT_GT(plan.fins[0].design.fin.segments, 3);
  EXPECT_NE(plan.fins[0].predicted_cm_s, plain.fins[0].predicted_cm_s);
  const TrialPlan back = plan_from_json(j, "plan.json", &default_material_database());
  EXPECT_TRUE(back.def.converged);
  EXPECT_EQ(back.fins[0].design.fin.segments, plan.fins[0].design.fin.segments);
  EXPECT_EQ(back.fins[0].design.simulation.constraint_solver, ConstraintSolver::kChain);
}

}  // namespace
}  // namespace finforge
