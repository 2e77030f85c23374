#include "sim/fin_design.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "sim/design_io.h"

namespace finforge {
namespace {

TEST(FinStiffness, MatchesThePapersFixedShapeOptimum) {
  // 1.9 GPa, 8 x 2.5 cm: the paper reports 1.35e-3 N m (with h = 0.3 mm, l = the whole fin).
  FinDef fin;
  fin.material.youngs_modulus_pa = 1.9e9;
  fin.length_m = 0.08;
  fin.height_m = 0.025;
  fin.thickness_m = 0.0003;
  EXPECT_NEAR(fin_stiffness(fin), 1.35e-3, 0.015 * 1.35e-3);  // 1.336e-3: the paper rounds
}

TEST(FinStiffness, MatchesThePapersEvolvedShape) {
  // 7.55 GPa, 14 x 1.43 cm: the paper reports 1.73e-3 N m.
  FinDef fin;
  fin.material.youngs_modulus_pa = 7.55e9;
  fin.length_m = 0.14;
  fin.height_m = 0.0143;
  fin.thickness_m = 0.0003;
  EXPECT_NEAR(fin_stiffness(fin), 1.73e-3, 0.01e-3);
}

TEST(JointStiffness, KeepsTheWholeFinComplianceForAnySegmentCount) {
  FinDef fin;
  for (const int n : {2, 3, 10, 50}) {
    fin.segments = n;
    const double series_compliance = (n - 1) / joint_stiffness(fin);
    EXPECT_NEAR(series_compliance * fin_stiffness(fin), 1.0, 1e-12) << n;
  }
  fin.segments = 1;
  EXPECT_EQ(joint_stiffness(fin), 0.0);
}

TEST(AddedMass, IsTheFlatPlateValueForThePaperFin) {
  // (pi/4) rho d^2 for d = 2.5 cm: 0.491 kg/m (flat-plate added mass; docs/physics-sources.md).
  EXPECT_NEAR(added_mass_per_length(FinDef{}, WaterDef{}), 0.491, 0.001);
}

TEST(Validate, NamesTheFieldValueAndRange) {
  FinDesign d;
  d.fin.length_m = -0.03;
  try {
    validate(d);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "fin.length_cm: -3 is out of range (expected 0.5 .. 100 cm)");
  }
}

TEST(Validate, RejectsEveryOutOfRangeInput) {
  const auto rejects = [](auto mutate) {
    FinDesign d;
    mutate(d);
    EXPECT_THROW(validate(d), InputError);
  };
  rejects([](FinDesign& d) { d.fin.height_m = 0; });
  // Values that pass "> 0" but no robot has: they would trip ODE's assertions or never finish.
  rejects([](FinDesign& d) { d.fin.thickness_m = 5e-324; });
  rejects([](FinDesign& d) { d.fin.thickness_m = 1e308; });
  rejects([](FinDesign& d) { d.fin.material.density_kg_m3 = 1e-300; });
  rejects([](FinDesign& d) { d.fin.material.youngs_modulus_pa = 1e308; });
  rejects([](FinDesign& d) { d.body.mass_kg = 1e308; });
  rejects([](FinDesign& d) { d.body.surge_drag_coefficient = 0; });
  rejects([](FinDesign& d) { d.simulation.time_step_s = 5e-324; });
  rejects([](FinDesign& d) { d.simulation.duration_s = 1e9; });
  rejects([](FinDesign& d) {  // an hour at 0.1 ms: 3.6e7 steps
    d.simulation.duration_s = 3600;
    d.simulation.time_step_s = 1e-4;
  });
  rejects([](FinDesign& d) { d.fin.thickness_m = -1e-3; });
  rejects([](FinDesign& d) { d.fin.material.youngs_modulus_pa = 0; });
  rejects([](FinDesign& d) { d.fin.segments = 0; });
  rejects([](FinDesign& d) { d.fin.segments = 51; });
  rejects([](FinDesign& d) { d.simulation.time_step_s = 0; });
  rejects([](FinDesign& d) { d.simulation.time_step_s = 0.021; });
  rejects([](FinDesign& d) { d.simulation.duration_s = 0; });
  rejects([](FinDesign& d) { d.gait.frequency_hz = -1; });
  rejects([](FinDesign& d) { d.body.mass_kg = 0; });
  FinDesign ok;
  EXPECT_NO_THROW(validate(ok));
}

TEST(DesignFile, RoundTripsEveryField) {
  FinDesign d;
  d.description = "round trip";
  d.fin.material.youngs_modulus_pa = 0.75e9;
  d.fin.segments = 7;
  d.fin.material.code = "RGD8530-DM";
  d.gait.bias_rad = 0.1;
  d.body.surge_drag_coefficient = 0.21;
  d.simulation.hydro_distribution = HydroDistribution::kDistributed;
  const FinDesign back = design_from_json(design_to_json(d), "test", nullptr);
  const nlohmann::json a = design_to_json(back).flatten(), b = design_to_json(d).flatten();
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [key, value] : b.items()) {
    ASSERT_TRUE(a.contains(key)) << key;
    if (value.is_number_float()) {
      EXPECT_NEAR(a[key].get<double>(), value.get<double>(), 1e-12 * std::abs(value.get<double>())) << key;
    } else {
      EXPECT_EQ(a[key], value) << key;
    }
  }
  EXPECT_EQ(back.fin.segments, 7);
  EXPECT_EQ(back.fin.material.code, "RGD8530-DM");
  EXPECT_NEAR(back.fin.material.youngs_modulus_pa, 0.75e9, 1e-3);
}

TEST(DesignFile, RejectsUnknownKeysAtAnyLevel) {
  EXPECT_THROW(design_from_json(nlohmann::json::parse(R"({"fin": {"lenght_cm": 8}})"), "t", nullptr),
               InputError);
  EXPECT_THROW(design_from_json(nlohmann::json::parse(R"({"fins": {}})"), "t", nullptr), InputError);
  try {
    design_from_json(nlohmann::json::parse(R"({"fin": {"lenght_cm": 8}})"), "d.json", nullptr);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("d.json: fin.lenght_cm: unknown key"), std::string::npos)
        << e.what();
  }
}

TEST(DesignFile, RejectsWrongTypesAndBadValues) {
  EXPECT_THROW(design_from_json(nlohmann::json::parse(R"({"fin": {"length_cm": "8"}})"), "t", nullptr),
               InputError);
  EXPECT_THROW(design_from_json(nlohmann::json::parse(R"({"fin": {"segments": 2.5}})"), "t", nullptr),
               InputError);
  EXPECT_THROW(
      design_from_json(nlohmann::json::parse(R"({"fin": {"youngs_modulus_gpa": -1}})"), "t", nullptr),
      InputError);
  EXPECT_THROW(
      design_from_json(nlohmann::json::parse(R"({"simulation": {"hydro_forces": "cfd"}})"), "t", nullptr),
      InputError);
  EXPECT_THROW(design_from_json(nlohmann::json::parse(R"([1, 2])"), "t", nullptr), InputError);
}

TEST(DesignFile, PartialFilesTakeDefaults) {
  const FinDesign d = design_from_json(nlohmann::json::parse(R"({"fin": {"length_cm": 14}})"), "t", nullptr);
  EXPECT_DOUBLE_EQ(d.fin.length_m, 0.14);
  EXPECT_DOUBLE_EQ(d.fin.height_m, FinDef{}.height_m);
}

}  // namespace
}  // namespace finforge
