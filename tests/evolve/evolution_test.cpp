#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <set>

#include "core/error.h"
#include "core/files.h"
#include "evolve/evolution_figures.h"
#include "evolve/evolution_runner.h"
#include "evolve/evolution_test_support.h"
#include "sim/design_io.h"
#include "sim/simulation.h"
#include "support/test_files.h"

namespace finforge {
namespace {

using testing_support::evolution_options;
using testing_support::evolution_outputs;
using testing_support::read_text;
using testing_support::scratch_dir;

ExperimentDef small_ga() {
  ExperimentDef e;
  GeneticParams ga;
  ga.population = 10;
  ga.generations = 4;
  ga.crossover_rate = 0.5;
  e.algorithm = ga;
  e.runs = 2;
  e.seed = 9;
  e.genes = {{"youngs_modulus_gpa", 0.0, 5.0, 0.1}, {"length_cm", 4.0, 14.0, 0.5}};
  e.fixed_area_m2 = 20e-4;
  e.design.fin.thickness_m = 0.0003;
  e.design.simulation.duration_s = 3.0;
  return e;
}

TEST(Evolution, IdenticalForAnyThreadCount) {
  const auto a = scratch_dir("evo_t1"), b = scratch_dir("evo_t2");
  run_evolution(small_ga(), evolution_options(a, 1));
  run_evolution(small_ga(), evolution_options(b, 3));
  EXPECT_EQ(evolution_outputs(a), evolution_outputs(b));
}

TEST(Evolution, ResumedRunEndsExactlyAsAnUninterruptedOne) {
  const auto whole = scratch_dir("evo_whole"), cut = scratch_dir("evo_cut");
  run_evolution(small_ga(), evolution_options(whole, 2));
  for (const int stop_at : {0, 2}) {
    std::filesystem::remove_all(cut);
    EvolutionOptions first = evolution_options(cut, 2);
    first.stop_after = [stop_at](int gen) { return gen == stop_at; };
    EXPECT_FALSE(run_evolution(small_ga(), first).completed);
    EXPECT_FALSE(std::filesystem::exists(cut / "results.json"));
    // A half-written generation after the checkpoint, as a kill mid-generation leaves it.
    {
      std::ofstream torn(cut / "history.csv", std::ios::app);
      torn << "1,99,0,0.5,";
    }
    EvolutionOptions again = evolution_options(cut, 1);
    again.resume = true;
    EXPECT_TRUE(run_evolution(small_ga(), again).completed);
    EXPECT_EQ(evolution_outputs(cut), evolution_outputs(whole)) << "stopped after generation " << stop_at;
  }
}

TEST(Evolution, ResumeRefusesACheckpointOfAnotherExperiment) {
  const auto dir = scratch_dir("evo_other");
  EvolutionOptions first = evolution_options(dir, 1);
  first.stop_after = [](int) { return true; };
  run_evolution(small_ga(), first);
  ExperimentDef other = small_ga();
  other.seed = 10;
  EvolutionOptions again = evolution_options(dir, 1);
  again.resume = true;
  EXPECT_THROW(run_evolution(other, again), InputError);
}

TEST(Evolution, WritesEveryOutputConsistently) {
  const auto dir = scratch_dir("evo_outputs");
  const EvolutionResult r = run_evolution(small_ga(), evolution_options(dir, 2));
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(r.evaluations, planned_evaluations(small_ga()));
  EXPECT_EQ(r.evaluations, 2 * (10 + 4 * 9));
  const auto results = nlohmann::json::parse(read_text(dir / "results.json"));
  ASSERT_EQ(results["runs"].size(), 2u);
  EXPECT_EQ(results["runs"][1]["seed"].get<std::uint64_t>(), derive_run_seed(9, 1));
  const double best = results["best"]["fitness_cm_s"].get<double>();
  for (const auto& run : results["runs"]) EXPECT_LE(run["best_fitness_cm_s"].get<double>(), best);
  // best_design.json is the best genome applied, with height from the fixed area.
  const FinDesign d = read_design_file((dir / "best_design.json").string(), &default_material_database());
  const double length_cm = results["best"]["genes"]["length_cm"].get<double>();
  EXPECT_NEAR(d.fin.length_m * 100, length_cm, 1e-9);
  EXPECT_NEAR(d.fin.height_m * d.fin.length_m, 20e-4, 1e-12);
  EXPECT_NEAR(d.fin.material.youngs_modulus_pa * 1e-9,
              results["best"]["genes"]["youngs_modulus_gpa"].get<double>(), 1e-9);
  // history: header + one row per evaluation; the best fitness appears in it.
  const std::string history = read_text(dir / "history.csv");
  EXPECT_EQ(history.rfind("run,generation,individual,youngs_modulus_gpa,length_cm,fitness_cm_s,valid\n", 0),
            0u);
  EXPECT_EQ(std::count(history.begin(), history.end(), '\n'), 1 + r.evaluations);
  for (const char* f : {"convergence.svg", "landscape_youngs_modulus_gpa.svg", "landscape_length_cm.svg"})
    EXPECT_NE(read_text(dir / f).find("<svg"), std::string::npos) << f;
  // Re-simulating the best design reproduces its fitness (the file's unit conversions round the last bits).
  const SimulationResult again = simulate(make_model(d));
  EXPECT_NEAR(again.mean_speed_m_s * 100.0, best, 1e-6 * best);
}

TEST(Experiment, RejectsBadFilesNamingTheField) {
  const auto bad = [](const char* text) {
    return experiment_from_json(nlohmann::json::parse(text), "x.json", shared_default_material_database());
  };
  EXPECT_THROW(bad(R"({"genes": []})"), InputError);
  EXPECT_THROW(bad(R"({"genes": [{"name": "colour", "min": 0, "max": 1}]})"), InputError);
  EXPECT_THROW(bad(R"({"genes": [{"name": "length_cm", "min": 5, "max": 4}]})"), InputError);
  EXPECT_THROW(bad(R"({"population": 1, "genes": [{"name": "length_cm", "min": 4, "max": 14}]})"),
               InputError);
  EXPECT_THROW(bad(R"({"algorithm": "annealing", "genes": [{"name": "length_cm", "min": 4, "max": 14}]})"),
               InputError);
  EXPECT_THROW(bad(R"({"popluation": 10, "genes": [{"name": "length_cm", "min": 4, "max": 14}]})"),
               InputError);
  EXPECT_THROW(
      bad(R"({"fixed_area_cm2": 20, "genes": [{"name": "youngs_modulus_gpa", "min": 0, "max": 5}]})"),
      InputError);
  try {
    bad(R"({"genes": [{"name": "length_cm", "min": 4, "max": 14, "step": 1}]})");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("genes[0].step: unknown key"), std::string::npos) << e.what();
  }
}

TEST(Experiment, PaperExamplesEncodeThePapersProtocols) {
  const ExperimentDef hc = read_experiment_file(FINFORGE_SOURCE_DIR "/examples/paper_hillclimb.json",
                                                shared_default_material_database());
  ASSERT_TRUE(std::holds_alternative<HillClimberParams>(hc.algorithm));
  EXPECT_EQ(hc.runs, 100);
  EXPECT_EQ(std::get<HillClimberParams>(hc.algorithm).evaluations, 100);
  EXPECT_EQ(hc.genes[0].mutation_variance, 0.1);
  EXPECT_EQ(hc.genes[0].max, 5.0);
  EXPECT_DOUBLE_EQ(hc.design.fin.material.youngs_modulus_pa, 1.9e9);
  const ExperimentDef ga =
      read_experiment_file(FINFORGE_SOURCE_DIR "/examples/paper_ga.json", shared_default_material_database());
  EXPECT_EQ(ga.runs, 30);
  ASSERT_TRUE(std::holds_alternative<GeneticParams>(ga.algorithm));
  const GeneticParams& gp = std::get<GeneticParams>(ga.algorithm);
  EXPECT_EQ(gp.population, 125);
  EXPECT_EQ(gp.generations, 100);
  EXPECT_EQ(gp.tournament_size, 3);
  EXPECT_DOUBLE_EQ(gp.elite_fraction, 0.1);
  EXPECT_DOUBLE_EQ(gp.crossover_rate, 0.0);
  const ExperimentDef mo = read_experiment_file(FINFORGE_SOURCE_DIR "/examples/paper_morphology.json",
                                                shared_default_material_database());
  EXPECT_DOUBLE_EQ(mo.fixed_area_m2, 20e-4);
  EXPECT_EQ(mo.genes[1].name, "length_cm");
  EXPECT_EQ(mo.genes[1].min, 4.0);
  EXPECT_EQ(mo.genes[1].max, 14.0);
  EXPECT_GT(std::get<GeneticParams>(mo.algorithm).crossover_rate, 0.0);
  EXPECT_NO_THROW(
      read_experiment_file(FINFORGE_SOURCE_DIR "/examples/quick.json", shared_default_material_database()));
}

}  // namespace
}  // namespace finforge

namespace finforge {
namespace {

// A material gene's landscape has the materials on its axis, by code, and each evaluation at the
// material apply_genes picked (floor of the gene), not at the gene's float value.
TEST(EvolutionFigures, AMaterialGenesLandscapeIsLabelledByTheMaterialsCodes) {
  const ExperimentDef e = read_experiment_file(FINFORGE_SOURCE_DIR "/examples/printable_ga.json",
                                               shared_default_material_database());
  ASSERT_GT(e.materials.size(), 10u);
  const auto dir = scratch_dir("material_landscape");
  std::string history = "run,generation,individual,material,thickness_mm,fitness_cm_s,valid\n";
  for (const double gene : {0.2, 0.9, 3.5, 3.99, 7.0})
    history += "0,0,0," + std::to_string(gene) + ",1.0,5.0,1\n";
  write_file_atomically((dir / "history.csv").string(), history);
  write_evolution_figures(e, (dir / "history.csv").string(), dir.string());
  const std::string svg = read_text(dir / "landscape_material.svg");
  for (const FinMaterial& m : e.materials)
    EXPECT_NE(svg.find(">" + m.code + "</text>"), std::string::npos) << m.code;
  EXPECT_NE(svg.find("rotate(-45)"), std::string::npos);  // too many codes to sit side by side
  EXPECT_NE(svg.find("material, softest to stiffest"), std::string::npos);
  std::set<std::string> columns;  // the points' x: one per material picked (0, 3, 7)
  for (std::size_t at = svg.find("<circle cx=\""); at != std::string::npos;
       at = svg.find("<circle cx=\"", at + 1))
    columns.insert(svg.substr(at + 12, svg.find('"', at + 12) - at - 12));
  EXPECT_EQ(columns.size(), 3u);
}

}  // namespace
}  // namespace finforge
