// The genes of a shaped, graded fin: bands from one resin pair, sorted boundaries, the fixed area, and
// the errors that name the field.
#include "evolve/graded_genome.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.h"
#include "materials/material_database.h"
#include "sim/fin_shape.h"

namespace finforge {
namespace {

ExperimentDef graded_example() {
  return read_experiment_file(FINFORGE_SOURCE_DIR "/examples/shaped_graded_ga.json",
                              shared_default_material_database());
}

std::size_t gene(const ExperimentDef& e, const std::string& name) {
  for (std::size_t i = 0; i < e.genes.size(); ++i)
    if (e.genes[i].name == name) return i;
  throw std::logic_error("no gene " + name);
}

TEST(GradedGenome, ThePaperScaleExampleIsTheSameGenomeAtThePapersProtocol) {
  const ExperimentDef paper = read_experiment_file(
      FINFORGE_SOURCE_DIR "/examples/shaped_graded_ga_paper.json", shared_default_material_database());
  EXPECT_EQ(paper.runs, 30);
  EXPECT_EQ(std::get<GeneticParams>(paper.algorithm).population, 125);
  EXPECT_EQ(std::get<GeneticParams>(paper.algorithm).generations, 100);
  EXPECT_EQ(paper.genes.size(), graded_example().genes.size());
}

TEST(GradedGenome, EveryBandMaterialPrintsWithTheResinPair) {
  const ExperimentDef e = graded_example();
  ASSERT_GT(e.band_materials.size(), 5u);
  const MaterialDatabase& db = default_material_database();
  for (std::size_t i = 1; i < e.band_materials.size(); ++i)
    EXPECT_LE(e.band_materials[i - 1].youngs_modulus_pa,
              e.band_materials[i].youngs_modulus_pa);  // softest first
  for (const auto& m : e.band_materials) {
    const std::vector<std::string> resins = resins_needed({&db.at(m.code)});
    for (const auto& r : resins)
      EXPECT_TRUE(r == "FLX930" || r == "FLX980" || r == "RGD835") << m.code << " " << r;
  }
  EXPECT_TRUE(FinProblem(e).bounds()[gene(e, "band_1_material")].integer);
  EXPECT_EQ(FinProblem(e).bounds()[gene(e, "band_1_material")].upper,
            static_cast<double>(e.band_materials.size()));
}

TEST(GradedGenome, GenesMakeSortedBandsAndAProfileAtTheFixedArea) {
  const ExperimentDef e = graded_example();
  Genes g(e.genes.size());
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = 0.5 * (e.genes[i].min + e.genes[i].max);
  g[gene(e, "span_0_cm")] = 2.0;
  g[gene(e, "span_1_cm")] = 2.0;
  g[gene(e, "span_2_cm")] = 4.0;
  g[gene(e, "band_0_end")] = 0.8;  // given out of order: sorted when applied
  g[gene(e, "band_1_end")] = 0.3;
  g[gene(e, "band_0_material")] = static_cast<double>(e.band_materials.size()) - 0.5;  // the stiffest
  g[gene(e, "band_2_material")] = 0.2;                                                 // the softest
  const FinDesign d = apply_genes(e, g);
  ASSERT_EQ(d.fin.bands.size(), 3u);
  EXPECT_DOUBLE_EQ(d.fin.bands[0].end_fraction, 0.3);
  EXPECT_DOUBLE_EQ(d.fin.bands[1].end_fraction, 0.8);
  EXPECT_DOUBLE_EQ(d.fin.bands[2].end_fraction, 1.0);
  EXPECT_EQ(d.fin.bands[0].material.code, e.band_materials.back().code);
  EXPECT_EQ(d.fin.bands[2].material.code, e.band_materials.front().code);
  ASSERT_EQ(d.fin.span_profile.size(), 3u);
  EXPECT_NEAR(planform_area_m2(d.fin), 20e-4, 1e-12);
  EXPECT_NEAR(d.fin.span_profile[2].span_m / d.fin.span_profile[0].span_m, 2.0, 1e-12);  // shape kept
  EXPECT_GT(d.fin.tip_thickness_m, 0.0);
  validate(d);  // a valid design
  EXPECT_TRUE(FinProblem(e).evaluate(g).valid);
}

// Under the fixed area (20 cm^2 over 8 cm: a mean span of 2.5 cm) the three control spans 1 .. 5 cm
// make the root narrowest at (1, 5, 5): a trapezoid mean of 4 cm, scaled by 2.5 / 4; widest at (5, 1, 1).
TEST(GradedGenome, TheRootSpanRangeBoundsEveryGenomeOfTheFixedArea) {
  const ExperimentDef e = graded_example();
  const RootSpanRange range = root_span_range(e);
  EXPECT_NEAR(range.narrowest_m, 0.01 * 2.5 / 4.0, 1e-12);
  EXPECT_NEAR(range.widest_m, 0.05 * 2.5 / 2.0, 1e-12);
  std::mt19937_64 engine(7);
  for (int k = 0; k < 300; ++k) {
    Genes g;
    for (const GeneDef& def : e.genes) g.push_back(std::uniform_real_distribution(def.min, def.max)(engine));
    const double root = span_at(apply_genes(e, g).fin, 0.0);
    EXPECT_GE(root, range.narrowest_m - 1e-12);
    EXPECT_LE(root, range.widest_m + 1e-12);
  }
}

// A tab's hole row needs 13.2 mm of root: a fin narrower is infeasible, a wider one evaluates as before.
TEST(GradedGenome, AMinimumRootSpanMakesANarrowerFinInfeasible) {
  ExperimentDef e = graded_example();
  Genes g(e.genes.size());
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = 0.5 * (e.genes[i].min + e.genes[i].max);
  g[gene(e, "span_0_cm")] = 1.0, g[gene(e, "span_1_cm")] = 5.0, g[gene(e, "span_2_cm")] = 5.0;  // 6.25 mm
  Genes wide = g;
  wide[gene(e, "span_0_cm")] = 5.0, wide[gene(e, "span_1_cm")] = 1.0, wide[gene(e, "span_2_cm")] = 1.0;
  const Evaluation before = FinProblem(e).evaluate(wide);
  ASSERT_TRUE(FinProblem(e).evaluate(g).valid);
  e.min_root_span_m = 13.2e-3;
  EXPECT_FALSE(FinProblem(e).evaluate(g).valid);
  const Evaluation after = FinProblem(e).evaluate(wide);
  ASSERT_TRUE(after.valid);
  EXPECT_EQ(after.fitness, before.fitness);
  EXPECT_EQ(experiment_to_json(e).at("min_root_span_mm").get<double>(), 13.2);
}

ExperimentDef parse(const std::string& extra) {
  return experiment_from_json(
      nlohmann::json::parse(R"({"resins": ["FLX930", "RGD835"], "design_file": "paper_fin.json", )" + extra +
                            "}"),
      "exp.json", shared_default_material_database(), FINFORGE_SOURCE_DIR "/examples");
}

std::string error_of(const std::string& extra) {
  try {
    parse(extra);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GradedGenome, RefusesBadGradedExperimentsNamingTheField) {
  EXPECT_NE(error_of(R"("genes": [{"name": "band_0_material"}, {"name": "band_2_material"}])")
                .find("band_k_material indices must run 0 .. 1"),
            std::string::npos);
  EXPECT_NE(error_of(R"("genes": [{"name": "span_0_cm", "min": 1, "max": 4}])").find("one span_k_cm gene"),
            std::string::npos);
  EXPECT_NE(error_of(R"("genes": [{"name": "band_0_material"}, {"name": "band_1_material"},
                                  {"name": "band_0_end", "min": 0.2, "max": 1.5}])")
                .find("band_0_end bounds 0.2 .. 1.5"),
            std::string::npos);
  EXPECT_NE(
      error_of(
          R"("genes": [{"name": "band_0_material"}, {"name": "tip_thickness_mm", "min": 0.2, "max": 1}])")
          .find("minimum feature"),
      std::string::npos);
  const auto resins_error = [](const std::string& resins) {
    try {
      experiment_from_json(
          nlohmann::json::parse(R"({"resins": )" + resins + R"(, "genes": [{"name": "band_0_material"}]})"),
          "exp.json", shared_default_material_database());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(resins_error(R"(["FLX930", "RGD835", "RGD525"])").find("resins: 3 resins"), std::string::npos);
  EXPECT_NE(resins_error(R"(["FLX930", "NOPE1"])").find("resins[1]"), std::string::npos);
}

}  // namespace
}  // namespace finforge

namespace finforge {
namespace {

TEST(VoxelGenome, RigidFractionGenesSetTheFieldsControlPointsAndStayWithinZeroToOne) {
  const auto j850 = std::make_shared<const MaterialDatabase>(
      read_material_database("", FINFORGE_SOURCE_DIR "/materials/j850_printer.json"));
  const ExperimentDef e = read_experiment_file(FINFORGE_SOURCE_DIR "/examples/voxel_ga.json", j850);
  const FinDesign d = apply_genes(e, {0.2, 0.5, 0.8, 0.7});
  ASSERT_EQ(d.fin.voxel_field.points.size(), 3u);
  EXPECT_EQ(d.fin.voxel_field.points[1].chord_fraction, 0.5);
  EXPECT_EQ(d.fin.voxel_field.points[2].rigid_fraction, 0.8);
  EXPECT_EQ(d.fin.thickness_m, 0.7e-3);
  EXPECT_TRUE(FinProblem(e).evaluate({0.2, 0.5, 0.8, 0.7}).valid);
  nlohmann::json j = experiment_to_json(e);
  j["genes"][0]["max"] = 1.5;
  EXPECT_THROW(experiment_from_json(j, "e.json", j850), InputError);
}

}  // namespace
}  // namespace finforge
