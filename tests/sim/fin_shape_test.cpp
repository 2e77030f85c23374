// Shaped, graded fins: the planform, taper and bands give each segment and joint its own properties;
// a uniform fin, however it is written, is bit-identical to the paper's rectangle; results converge in N.
#include "sim/fin_shape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "sim/design_io.h"
#include "sim/simulation.h"

namespace finforge {
namespace {

constexpr double kPi = std::numbers::pi;

FinBand band(double end, double modulus_pa, double density = 1170.0) {
  return {end, {"", modulus_pa, density}};
}

FinDesign short_design() {
  FinDesign d;
  d.simulation.duration_s = 4.0;
  return d;
}

// Flared 2 -> 3.2 cm, tapered 1.5 -> 0.8 mm, stiff root, soft tip.
FinDesign graded_design(int segments) {
  FinDesign d = short_design();
  d.fin.segments = segments;
  d.fin.thickness_m = 1.5e-3;
  d.fin.tip_thickness_m = 0.8e-3;
  d.fin.span_profile = {{0.0, 0.020}, {1.0, 0.032}};
  d.fin.bands = {band(0.35, 16.9e6), band(0.7, 9.1e6), band(1.0, 5.3e6)};
  return d;
}

void expect_same_result(const SimulationResult& a, const SimulationResult& b) {
  EXPECT_EQ(a.mean_speed_m_s, b.mean_speed_m_s);
  EXPECT_EQ(a.steady_speed_m_s, b.steady_speed_m_s);
  EXPECT_EQ(a.mean_servo_power_w, b.mean_servo_power_w);
  EXPECT_EQ(a.peak_servo_torque_n_m, b.peak_servo_torque_n_m);
  EXPECT_EQ(a.fin_stiffness_n_m, b.fin_stiffness_n_m);
}

TEST(FinShape, AUniformFinWrittenAsProfileTaperAndBandsIsBitIdenticalToTheRectangle) {
  const FinDesign plain = short_design();
  FinDesign written = plain;
  written.fin.span_profile = {
      {0.0, plain.fin.height_m}, {0.5, plain.fin.height_m}, {1.0, plain.fin.height_m}};
  written.fin.tip_thickness_m = plain.fin.thickness_m;
  written.fin.bands = {band(0.4, plain.fin.material.youngs_modulus_pa),
                       band(1.0, plain.fin.material.youngs_modulus_pa)};
  EXPECT_TRUE(is_uniform(written.fin));
  expect_same_result(simulate(make_model(plain)), simulate(make_model(written)));
}

TEST(FinShape, TwoBandsOfOneMaterialEqualOneBand) {
  FinDesign one = graded_design(6);
  one.fin.bands = {band(1.0, 9.1e6)};
  FinDesign two = one;
  two.fin.bands = {band(0.45, 9.1e6), band(1.0, 9.1e6)};
  expect_same_result(simulate(make_model(one)), simulate(make_model(two)));
}

TEST(FinShape, AUniformChainHasTodaysJointStiffness) {
  FinDesign d = short_design();
  d.fin.segments = 5;
  const FinChain c = fin_chain(d);
  ASSERT_EQ(c.joint_stiffness_n_m.size(), 4u);
  for (const double k : c.joint_stiffness_n_m) EXPECT_EQ(k, 4.0 * fin_stiffness(d.fin));
}

TEST(FinShape, TaperedStiffnessMatchesTheClosedFormIntegral) {
  // Constant span and modulus, h linear from h0 to h1: integral of 12 ds / (E d h^3) over the chord is
  // 12 L / (E d (h1 - h0)) (1 / (2 h0^2) - 1 / (2 h1^2)).
  FinDef fin;
  fin.thickness_m = 1.5e-3;
  fin.tip_thickness_m = 0.6e-3;
  const double h0 = fin.thickness_m, h1 = fin.tip_thickness_m, E = fin.material.youngs_modulus_pa,
               d = fin.height_m;
  const double compliance = 12.0 * fin.length_m / (E * d * (h1 - h0)) * (0.5 / (h0 * h0) - 0.5 / (h1 * h1));
  EXPECT_NEAR(fin_stiffness(fin), 1.0 / compliance, 1e-9 / compliance);
}

TEST(FinShape, SegmentMassesAndAddedMassesIntegrateTheTrapezoid) {
  FinDesign d = short_design();
  d.fin.segments = 4;
  d.fin.span_profile = {{0.0, 0.02}, {1.0, 0.03}};
  const FinChain c = fin_chain(d);
  double plate = 0, added = 0;
  for (int i = 0; i < 4; ++i) {
    plate += c.plate_mass_kg[i];
    added += c.added_mass_kg[i];
  }
  const double L = d.fin.length_m, d0 = 0.02, d1 = 0.03;
  EXPECT_NEAR(plate, d.fin.material.density_kg_m3 * d.fin.thickness_m * L * 0.5 * (d0 + d1), 1e-15);
  EXPECT_NEAR(added, 0.25 * kPi * d.water.density_kg_m3 * L * (d0 * d0 + d0 * d1 + d1 * d1) / 3.0, 1e-12);
  EXPECT_LT(c.plate_mass_kg[0], c.plate_mass_kg[3]);  // the flare puts the mass aft
  // The tip force acts with the trailing-edge span.
  EXPECT_DOUBLE_EQ(c.tip_added_mass_per_length, 0.25 * kPi * d.water.density_kg_m3 * d1 * d1);
}

TEST(FinShape, EachJointGetsTheStiffnessOfItsOwnShare) {
  const FinChain c = fin_chain(graded_design(4));
  ASSERT_EQ(c.joint_stiffness_n_m.size(), 3u);
  // Stiff, thick, narrow root; soft, thin tip: the joints soften along the chord.
  EXPECT_GT(c.joint_stiffness_n_m[0], c.joint_stiffness_n_m[1]);
  EXPECT_GT(c.joint_stiffness_n_m[1], c.joint_stiffness_n_m[2]);
  // In series the shares make the whole chord: their compliances add up to the fin's, 1 / K_s.
  double compliance = 0;
  for (const double k : c.joint_stiffness_n_m) compliance += 1.0 / k;
  EXPECT_NEAR(compliance, 1.0 / fin_stiffness(graded_design(4).fin), 1e-9 * compliance);
}

TEST(FinShape, ATaperedGradedFinConvergesInTheNumberOfSegments) {
  const double ten = simulate(make_model(graded_design(10))).mean_speed_m_s;
  const double forty = simulate(make_model(graded_design(40))).mean_speed_m_s;
  EXPECT_GT(ten, 0.005);
  EXPECT_NEAR(ten, forty, 0.02 * forty);
}

std::string error_of(const std::string& fin_json) {
  try {
    design_from_json(nlohmann::json::parse(R"({"fin": )" + fin_json + "}"), "d.json", nullptr);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FinShape, BadProfilesTapersAndBandsAreRefusedNamingTheField) {
  EXPECT_NE(
      error_of(
          R"({"span_profile": [{"chord_fraction": 0, "span_cm": -1}, {"chord_fraction": 1, "span_cm": 2}]})")
          .find("fin.span_profile[0].span_cm: -1 is out of range"),
      std::string::npos);
  EXPECT_NE(
      error_of(
          R"({"span_profile": [{"chord_fraction": 0, "span_cm": 2}, {"chord_fraction": 0.7, "span_cm": 2},
                         {"chord_fraction": 0.5, "span_cm": 2}, {"chord_fraction": 1, "span_cm": 2}]})")
          .find("fin.span_profile[2].chord_fraction: 0.5 is out of range (expected > the previous point's"),
      std::string::npos);
  EXPECT_NE(error_of(R"({"tip_thickness_mm": 0})").find("d.json: fin.tip_thickness_mm: 0"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"bands": [{"end_fraction": 0.5}]})")
                .find("fin.bands[0].end_fraction: 0.5 is out of range"),
            std::string::npos);
  EXPECT_NE(
      error_of(R"({"bands": [{"end_fraction": 0.5, "colour": "red"}, {"end_fraction": 1}]})").find("colour"),
      std::string::npos);
}

TEST(FinShape, TheDesignFileKeepsTheShapeThroughARoundTrip) {
  const FinDesign d = graded_design(7);
  const FinDesign again = design_from_json(design_to_json(d), "again", nullptr);
  expect_same_result(simulate(make_model(d)), simulate(make_model(again)));
  EXPECT_EQ(design_to_json(again), design_to_json(d));
}

}  // namespace
}  // namespace finforge
