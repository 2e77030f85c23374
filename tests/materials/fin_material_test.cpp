// One fin, one description: a material code in a design file takes every property from the database it is
// read with, a value beside a code lies in that code's range, and the evolution, the cost of transport and
// the trials all use the fin that was described.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_reader.h"
#include "evolve/experiment.h"
#include "evolve/objectives.h"
#include "materials/material_database.h"
#include "sim/design_io.h"
#include "sim/simulation.h"

namespace finforge {
namespace {

const MaterialDatabase& db() {
  return default_material_database();
}

std::shared_ptr<const MaterialDatabase> one_material_db() {
  return std::make_shared<const MaterialDatabase>(
      read_material_database(FINFORGE_SOURCE_DIR "/tests/data/one_material_database.json"));
}

nlohmann::json banded(const nlohmann::json& band0) {
  return {
      {"fin", {{"segments", 6}, {"bands", {band0, {{"end_fraction", 1.0}, {"material", "FLX9870-DM"}}}}}}};
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FinMaterial, ABandByCodeIsTheBandWithTheDatabasesValuesWrittenOut) {
  const FinDesign by_code =
      design_from_json(banded({{"end_fraction", 0.4}, {"material", "FLX9895-DM"}}), "by code", &db());
  const FinMaterial m = db().fin_material("FLX9895-DM", "band");
  const FinDesign written_out = design_from_json(banded({{"end_fraction", 0.4},
                                                         {"material", "FLX9895-DM"},
                                                         {"youngs_modulus_gpa", m.youngs_modulus_pa * 1e-9},
                                                         {"density_kg_m3", m.density_kg_m3},
                                                         {"poisson_ratio", m.poisson_ratio},
                                                         {"loss_factor", m.loss_factor}}),
                                                 "written out", &db());
  const FinMaterial& a = by_code.fin.bands[0].material;
  EXPECT_EQ(a.code, "FLX9895-DM");
  // Not the fin's default 1.9 GPa: the data sheet's grade (tens of MPa), with its Poisson ratio and loss.
  EXPECT_LT(a.youngs_modulus_pa, 0.1e9);
  EXPECT_EQ(a.youngs_modulus_pa, m.youngs_modulus_pa);
  EXPECT_GT(a.poisson_ratio, 0.0);
  EXPECT_GT(a.loss_factor, 0.0);
  EXPECT_TRUE(same_physics(a, written_out.fin.bands[0].material));
  EXPECT_EQ(fin_stiffness(by_code.fin), fin_stiffness(written_out.fin));
  const SimulationResult r1 = simulate(make_model(by_code)), r2 = simulate(make_model(written_out));
  EXPECT_EQ(r1.mean_speed_m_s, r2.mean_speed_m_s);  // bit for bit
  // Written and read back, the design is the same fin.
  const FinDesign again = design_from_json(design_to_json(by_code), "again", &db());
  EXPECT_EQ(simulate(make_model(again)).mean_speed_m_s, r1.mean_speed_m_s);
}

TEST(FinMaterial, AValueOutsideTheCodesRangeIsRefusedNamingTheBandFieldAndRange) {
  const std::string e = error_of([] {
    design_from_json(banded({{"end_fraction", 0.4}, {"material", "FLX9895-DM"}, {"youngs_modulus_gpa", 1.9}}),
                     "d.json", &db());
  });
  EXPECT_NE(e.find("fin.bands[0].youngs_modulus_gpa"), std::string::npos) << e;
  EXPECT_NE(e.find("FLX9895-DM's range"), std::string::npos) << e;
  const std::string f = error_of([] {
    design_from_json({{"fin", {{"material", "RGD835"}, {"density_kg_m3", 2000}}}}, "d.json", &db());
  });
  EXPECT_NE(f.find("fin.density_kg_m3: 2000 is outside RGD835's range (expected 1170 .. 1180"),
            std::string::npos)
      << f;
  // Inside the range, a measured value is kept.
  const FinDesign measured =
      design_from_json({{"fin", {{"material", "RGD835"}, {"youngs_modulus_gpa", 2.5}}}}, "d.json", &db());
  EXPECT_DOUBLE_EQ(measured.fin.material.youngs_modulus_pa, 2.5e9);
  EXPECT_GT(measured.fin.material.poisson_ratio, 0.0);  // the rest from the database
}

TEST(FinMaterial, UnknownCodesAndCodesWithoutACatalogueAreRefused) {
  const std::string unknown = error_of([] {
    design_from_json({{"fin", {{"material", "NOPE"}}}}, "d.json", &db());
  });
  EXPECT_NE(unknown.find("fin.material: 'NOPE' is not in the materials database"), std::string::npos)
      << unknown;
  const std::string resin_only = error_of([] {
    design_from_json({{"fin", {{"material", "RGD515"}}}}, "d.json", &db());
  });
  EXPECT_FALSE(resin_only.empty());
  // With no database handed in, a code alone would silently be the default modulus: refused.
  const std::string alone = error_of([] {
    design_from_json({{"fin", {{"material", "RGD835"}}}}, "d.json", nullptr);
  });
  EXPECT_NE(alone.find("no materials database"), std::string::npos) << alone;
  EXPECT_NO_THROW(
      design_from_json({{"fin", {{"material", "RGD835"}, {"youngs_modulus_gpa", 2.4}}}}, "d", nullptr));
}

TEST(FinMaterial, TheCostOfTransportOfAShapedFinUsesItsIntegratedMass) {
  FinDesign d;
  d.fin.segments = 6;
  d.fin.span_profile = {{0.0, 0.02}, {1.0, 0.035}};
  d.fin.tip_thickness_m = 0.6e-3;
  d.fin.bands = {{0.5, {"", 20e6, 1100.0}}, {1.0, {"", 5e6, 1100.0}}};
  EXPECT_DOUBLE_EQ(fish_mass_kg(d), d.body.mass_kg + fin_mass(d.fin));
  // Not a rectangle's rho l d h: the flare and the taper change the plate's mass.
  EXPECT_GT(std::abs(fin_mass(d.fin) / (1100.0 * d.fin.length_m * d.fin.height_m * d.fin.thickness_m) - 1.0),
            0.05);
  // Denser bands make the fin heavier by exactly their integrated extra mass, and the cost of transport
  // divides by that fish. (They do not make it cost more: the water's added mass, ~17x the plate's, sets
  // the fin's dynamics, so speed and power barely move while the mass in the denominator grows.)
  FinDesign denser = d;
  denser.fin.bands[1].material.density_kg_m3 = 3000.0;
  EXPECT_GT(fin_mass(denser.fin), fin_mass(d.fin));
  const SimulationResult heavy = simulate(make_model(denser));
  ASSERT_TRUE(heavy.valid);
  const double rectangle_mass = 1100.0 * d.fin.length_m * d.fin.height_m * d.fin.thickness_m;
  const double cot = objective_value(ObjectiveKind::kCostOfTransport, denser, heavy);
  const double pg = heavy.mean_servo_power_w / (9.80665 * heavy.mean_speed_m_s);
  EXPECT_DOUBLE_EQ(cot, pg / (d.body.mass_kg + fin_mass(denser.fin)));
  EXPECT_GT(std::abs(cot / (pg / (d.body.mass_kg + rectangle_mass)) - 1.0), 1e-3);
  // The rectangle keeps its formula bit for bit.
  const FinDesign paper;
  EXPECT_EQ(fish_mass_kg(paper), paper.body.mass_kg + paper.fin.material.density_kg_m3 * paper.fin.length_m *
                                                          paper.fin.height_m * paper.fin.thickness_m);
}

TEST(FinMaterial, APrintableGenomePicksFromTheDatabaseItIsHanded) {
  const nlohmann::json doc = read_json_file(FINFORGE_SOURCE_DIR "/examples/printable_ga.json");
  const ExperimentDef embedded = experiment_from_json(
      doc, "printable_ga.json", shared_default_material_database(), FINFORGE_SOURCE_DIR "/examples");
  const ExperimentDef one =
      experiment_from_json(doc, "printable_ga.json", one_material_db(), FINFORGE_SOURCE_DIR "/examples");
  EXPECT_GT(embedded.materials.size(), 10u);
  ASSERT_EQ(one.materials.size(), 1u);
  EXPECT_EQ(one.materials[0].code, "RGD835");
  for (const double gene : {0.0, 0.99}) {
    Genes genes(one.genes.size(), 1.0);
    for (std::size_t i = 0; i < one.genes.size(); ++i)
      if (one.genes[i].name == "material") genes[i] = gene;
    EXPECT_EQ(apply_genes(one, genes).fin.material.code, "RGD835");
  }
  EXPECT_THROW(experiment_from_json(doc, "printable_ga.json", nullptr, "."), std::logic_error);
}

}  // namespace
}  // namespace finforge
