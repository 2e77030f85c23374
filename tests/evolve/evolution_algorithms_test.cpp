// CMA-ES and NSGA-II through the evolution runner: the same bytes for any thread count and across a
// checkpoint/resume, the fronts and hypervolumes they write, and the experiment keys they take.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "core/json_reader.h"
#include "evolve/evolution_runner.h"
#include "evolve/evolution_test_support.h"
#include "evolve/experiment_algorithms.h"
#include "evolve/run_merge.h"
#include "support/test_files.h"

namespace finforge {
namespace {

using testing_support::evolution_options;
using testing_support::evolution_outputs;
using testing_support::read_text;
using testing_support::scratch_dir;

ExperimentDef base(AlgorithmSettings algorithm) {
  ExperimentDef e;
  e.algorithm = std::move(algorithm);
  e.runs = 2;
  e.seed = 4;
  e.genes = {{"youngs_modulus_gpa", 0.0, 5.0, 0.1}, {"length_cm", 4.0, 14.0, 0.5}};
  e.fixed_area_m2 = 20e-4;
  e.design.fin.thickness_m = 0.0003;
  e.design.simulation.duration_s = 3.0;
  return e;
}

ExperimentDef small_cmaes() {
  CmaesParams p;
  p.population = 6;
  p.generations = 8;
  return base(p);
}

// A tolerance the first generation already meets: a restart after generation 0 and after 1, then an
// early finish, all inside a few generations.
ExperimentDef restarting_cmaes() {
  ExperimentDef e = small_cmaes();
  std::get<CmaesParams>(e.algorithm).max_restarts = 2;
  std::get<CmaesParams>(e.algorithm).tolerance_x = 0.9;
  return e;
}

ExperimentDef small_nsga2() {
  ExperimentDef e = base(Nsga2Params{8, 4, 0.9, 20.0, 20.0, 0.5});
  e.objectives = {ObjectiveKind::kMeanSpeed, ObjectiveKind::kMeanServoPower};
  return e;
}

void expect_identical_for_threads_and_resume(const ExperimentDef& e, const std::string& name, bool pareto) {
  const auto one = scratch_dir(name + "_t1"), three = scratch_dir(name + "_t3"),
             cut = scratch_dir(name + "_cut");
  run_evolution(e, evolution_options(one, 1));
  run_evolution(e, evolution_options(three, 3));
  EXPECT_EQ(evolution_outputs(one, pareto), evolution_outputs(three, pareto));
  for (const int stop_at : {0, 2}) {  // restarting_cmaes evaluates generations 0-2, then finishes
    std::filesystem::remove_all(cut);
    EvolutionOptions first = evolution_options(cut, 2);
    first.stop_after = [stop_at](int gen) { return gen == stop_at; };
    EXPECT_FALSE(run_evolution(e, first).completed);
    EvolutionOptions again = evolution_options(cut, 1);
    again.resume = true;
    EXPECT_TRUE(run_evolution(e, again).completed);
    EXPECT_EQ(evolution_outputs(one, pareto), evolution_outputs(cut, pareto))
        << "stopped after generation " << stop_at;
  }
}

TEST(CmaesEvolution, IdenticalForOneAndThreeThreadsAndAcrossAResume) {
  expect_identical_for_threads_and_resume(small_cmaes(), "cmaes", false);
  expect_identical_for_threads_and_resume(restarting_cmaes(), "cmaes_restart", false);
}

TEST(CmaesEvolution, ReportsTheStrategyAndRestartsWithTwiceThePopulation) {
  const auto dir = scratch_dir("cmaes_results");
  const EvolutionResult r = run_evolution(restarting_cmaes(), evolution_options(dir, 2));
  EXPECT_EQ(r.evaluations, 2 * (6 + 12 + 24));  // then finished early
  const nlohmann::json results = read_json_file((dir / "results.json").string());
  const nlohmann::json& cmaes = results.at("runs")[0].at("cmaes");
  EXPECT_EQ(cmaes.at("restarts"), 2);
  EXPECT_EQ(cmaes.at("population"), 24);
  EXPECT_EQ(cmaes.at("finished_early"), true);
  EXPECT_EQ(cmaes.at("last_stop"), "tolerance_x");
  EXPECT_EQ(results.at("experiment").at("algorithm"), "cmaes");
}

// A CMA-ES that finishes at generation 3 of 1000 does not walk the other 997 (each rewrote the
// checkpoint): one more progress call, at the last generation, and the checkpoint those generations
// would have left, which a resume from before the finish also reaches.
TEST(CmaesEvolution, AnEarlyFinishSkipsTheGenerationsLeftWithTheirCheckpoint) {
  ExperimentDef e = restarting_cmaes();
  std::get<CmaesParams>(e.algorithm).generations = 1000;
  const auto whole = scratch_dir("cmaes_skip"), cut = scratch_dir("cmaes_skip_cut");
  std::vector<int> generations;
  EvolutionOptions options = evolution_options(whole, 2);
  options.on_generation = [&](const EvolutionProgress& p) { generations.push_back(p.generation); };
  EXPECT_EQ(run_evolution(e, options).evaluations, 2 * (6 + 12 + 24));
  EXPECT_EQ(generations, (std::vector<int>{0, 1, 2, 1000}));
  const nlohmann::json checkpoint = read_json_file((whole / "checkpoint.json").string());
  EXPECT_EQ(checkpoint.at("generation"), 1000);

  EvolutionOptions first = evolution_options(cut, 1);
  first.stop_after = [](int gen) { return gen == 1; };
  EXPECT_FALSE(run_evolution(e, first).completed);
  EvolutionOptions again = evolution_options(cut, 3);
  again.resume = true;
  EXPECT_TRUE(run_evolution(e, again).completed);
  EXPECT_EQ(evolution_outputs(whole) + read_text(whole / "checkpoint.json"),
            evolution_outputs(cut) + read_text(cut / "checkpoint.json"));
}

TEST(Nsga2Evolution, IdenticalForOneAndThreeThreadsAndAcrossAResume) {
  expect_identical_for_threads_and_resume(small_nsga2(), "nsga2", true);
}

TEST(Nsga2Evolution, WritesFrontsAndAnArchiveHypervolumeThatNeverFalls) {
  const auto dir = scratch_dir("nsga2_outputs");
  run_evolution(small_nsga2(), evolution_options(dir, 2));
  const std::string history = read_text(dir / "history.csv");
  EXPECT_EQ(
      history.substr(0, history.find('\n')),
      "run,generation,individual,youngs_modulus_gpa,length_cm,mean_speed_cm_s,mean_servo_power_w,valid");
  std::istringstream hv(read_text(dir / "hypervolume.csv"));
  std::string line;
  std::getline(hv, line);
  EXPECT_EQ(line, "generation,run,hypervolume,archive_hypervolume");
  double last[2] = {0, 0};
  int rows = 0;
  while (std::getline(hv, line)) {
    int gen = 0, run = 0;
    double population = 0, archive = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%d,%d,%lf,%lf", &gen, &run, &population, &archive), 4);
    EXPECT_GE(archive, last[run]);
    EXPECT_GE(archive, population);
    last[run] = archive;
    ++rows;
  }
  EXPECT_EQ(rows, 2 * 5);
  EXPECT_GT(last[0], 0.0);
  const nlohmann::json results = read_json_file((dir / "results.json").string());
  ASSERT_FALSE(results.at("front").empty());
  for (const auto& member : results.at("front")) {
    EXPECT_TRUE(member.at("objectives").contains("mean_speed_cm_s"));
    EXPECT_TRUE(member.at("objectives").contains("mean_servo_power_w"));
  }
  EXPECT_EQ(results.at("hypervolume_reference").at("mean_speed_cm_s"), 0.0);
  EXPECT_NE(read_text(dir / "front.svg").find("<svg"), std::string::npos);
}

ExperimentDef parse(const std::string& text) {
  return experiment_from_json(nlohmann::json::parse(text), "exp.json", shared_default_material_database(),
                              FINFORGE_SOURCE_DIR "/examples");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Experiment, ResolvesTheDefaultsOfCmaesAndNsga2) {
  const std::string genes =
      R"("genes": [{"name": "youngs_modulus_gpa", "min": 0, "max": 5}], "design_file": "paper_fin.json")";
  const ExperimentDef c = parse(R"({"algorithm": "cmaes", )" + genes + "}");
  EXPECT_EQ(std::get<CmaesParams>(c.algorithm).population, 4);  // 4 + floor(3 ln 1)
  EXPECT_DOUBLE_EQ(std::get<CmaesParams>(c.algorithm).initial_step, 0.3);
  const ExperimentDef n =
      parse(R"({"algorithm": "nsga2", "objectives": ["mean_speed", "peak_servo_torque"], )" + genes + "}");
  const Nsga2Params& np = std::get<Nsga2Params>(n.algorithm);
  EXPECT_EQ(np.population, 40);
  EXPECT_EQ(np.generations, 100);  // the file's default for every population
  EXPECT_DOUBLE_EQ(np.crossover_rate, 0.9);
  EXPECT_DOUBLE_EQ(np.mutation_rate, 1.0);
  EXPECT_EQ(
      experiment_from_json(experiment_to_json(n), "again", shared_default_material_database()).objectives,
      n.objectives);
}

TEST(Experiment, RejectsBadCmaesAndNsga2KeysNamingTheField) {
  const std::string genes = R"("genes": [{"name": "youngs_modulus_gpa", "min": 0, "max": 5}])";
  EXPECT_NE(error_of(R"({"algorithm": "cmaes", "initial_step_fraction": 1.5, )" + genes + "}")
                .find("initial_step_fraction: 1.5 is out of range"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"algorithm": "genetic", "restarts": 2, )" + genes + "}")
                .find("restarts: given for algorithm 'genetic' (expected only with cmaes)"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"algorithm": "nsga2", "objectives": ["mean_speed"], )" + genes + "}")
                .find("objectives: 1 objectives is out of range"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"algorithm": "nsga2", "objectives": ["mean_speed", "joy"], )" + genes + "}")
                .find("objectives[1]: 'joy' is not an objective"),
            std::string::npos);
  EXPECT_NE(
      error_of(R"({"algorithm": "nsga2", "objectives": ["mean_speed", "worst_case_speed"], )" + genes + "}")
          .find("'worst_case_speed' needs \"printable\": true"),
      std::string::npos);
  EXPECT_NE(error_of(R"({"algorithm": "cmaes", "bounds_rule": "clamp", )" + genes + "}")
                .find("bounds_rule: given for algorithm 'cmaes'"),
            std::string::npos);
}

// The experiment holds the chosen algorithm's settings only: another algorithm's key would do nothing,
// so it is refused, naming the algorithms that read it.
TEST(Experiment, EachAlgorithmTakesOnlyItsOwnSettings) {
  const std::string genes = R"("genes": [{"name": "youngs_modulus_gpa", "min": 0, "max": 5}])";
  EXPECT_NE(error_of(R"({"algorithm": "genetic", "evaluations": 50, )" + genes + "}")
                .find("evaluations: given for algorithm 'genetic' (expected only with hill_climber)"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"algorithm": "hill_climber", "population": 10, )" + genes + "}")
                .find("population: given for algorithm 'hill_climber' (expected only with genetic, cmaes or "
                      "nsga2)"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"algorithm": "cmaes", "tournament_size": 2, )" + genes + "}")
                .find("tournament_size: given for algorithm 'cmaes' (expected only with genetic)"),
            std::string::npos);
  EXPECT_NE(
      error_of(R"({"algorithm": "genetic", "objectives": ["mean_speed", "mean_servo_power"], )" + genes + "}")
          .find("objectives: given for algorithm 'genetic' (expected only with nsga2)"),
      std::string::npos);
}

TEST(Experiment, BudgetFlagsReachOnlyTheAlgorithmsThatHaveThem) {
  ExperimentDef hill = base(HillClimberParams{});
  apply_budget(hill, {std::nullopt, std::nullopt, 7}, "--");
  EXPECT_EQ(std::get<HillClimberParams>(hill.algorithm).evaluations, 7);
  try {
    apply_budget(hill, {3, std::nullopt, std::nullopt}, "--");
    ADD_FAILURE() << "a hill climber took --generations";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--generations: given for algorithm 'hill_climber'"),
              std::string::npos)
        << e.what();
  }
  ExperimentDef cmaes = small_cmaes();
  apply_budget(cmaes, {3, 10, std::nullopt}, "");
  EXPECT_EQ(std::get<CmaesParams>(cmaes.algorithm).generations, 3);
  EXPECT_EQ(std::get<CmaesParams>(cmaes.algorithm).population, 10);
  EXPECT_THROW(apply_budget(cmaes, {std::nullopt, std::nullopt, 5}, ""), InputError);
}

// Each example's settings written and read again are the same settings (the checkpoint compares them).
TEST(Experiment, EveryAlgorithmsSettingsSurviveAWriteAndARead) {
  for (const char* name : {"paper_hillclimb", "paper_ga", "cmaes_paper", "nsga2_paper"}) {
    const ExperimentDef e = read_experiment_file(
        FINFORGE_SOURCE_DIR "/examples/" + std::string(name) + ".json", shared_default_material_database());
    const nlohmann::json written = experiment_to_json(e);
    const ExperimentDef again = experiment_from_json(written, "again", shared_default_material_database());
    EXPECT_EQ(again.algorithm.index(), e.algorithm.index()) << name;
    EXPECT_EQ(experiment_to_json(again), written) << name;
  }
}

}  // namespace
}  // namespace finforge

namespace finforge {
namespace {

TEST(Experiment, CmaesAndNsga2ExamplesParse) {
  for (const char* name : {"cmaes_paper", "cmaes_morphology", "cmaes_printable"})
    EXPECT_EQ(read_experiment_file(FINFORGE_SOURCE_DIR "/examples/" + std::string(name) + ".json",
                                   shared_default_material_database())
                  .algorithm.index(),
              AlgorithmSettings(CmaesParams{}).index())
        << name;
  for (const char* name : {"nsga2_paper", "nsga2_morphology", "nsga2_printable"}) {
    const ExperimentDef e = read_experiment_file(
        FINFORGE_SOURCE_DIR "/examples/" + std::string(name) + ".json", shared_default_material_database());
    EXPECT_TRUE(std::holds_alternative<Nsga2Params>(e.algorithm)) << name;
    EXPECT_GE(e.objectives.size(), 2u) << name;
  }
}

}  // namespace
}  // namespace finforge

namespace finforge {
namespace {

ExperimentDef five_run_ga() {
  ExperimentDef e;
  GeneticParams ga;
  ga.population = 8;
  ga.generations = 3;
  e.algorithm = ga;
  e.runs = 5;
  e.seed = 3;
  e.genes = {{"youngs_modulus_gpa", 0.0, 5.0, 0.1}};
  e.design.fin.thickness_m = 0.0003;
  e.design.simulation.duration_s = 2.0;
  return e;
}

// Each task refines its own runs; the merge puts the candidates back in run order.
TEST(JobArray, RefinedTasksMergedWriteTheBytesOfOneWholeRun) {
  const auto dir = scratch_dir("job_array_refined");
  ExperimentDef e = five_run_ga();
  e.refine = {2, 0.01, 12};
  EvolutionOptions whole;
  whole.out_dir = (dir / "whole").string();
  run_evolution(e, whole);
  std::vector<std::string> tasks;
  for (const int task : {1, 0}) {
    EvolutionOptions o;
    o.out_dir = (dir / ("task" + std::to_string(task))).string();
    o.array_task = task;
    o.array_tasks = 2;
    run_evolution(e, o);
    tasks.push_back(o.out_dir);
  }
  merge_array_runs(tasks, (dir / "merged").string(), shared_default_material_database());
  EXPECT_EQ(
      read_json_file((dir / "merged" / "results.json").string()).at("refinement").at("candidates").size(),
      10u);
  for (const char* file : {"results.json", "history.csv", "best_design.json"})
    EXPECT_EQ(read_text(dir / "merged" / file), read_text(dir / "whole" / file)) << file;
}

TEST(JobArray, TasksMergedWriteTheBytesOfOneWholeRun) {
  const auto dir = scratch_dir("job_array");
  EvolutionOptions whole;
  whole.out_dir = (dir / "whole").string();
  run_evolution(five_run_ga(), whole);
  std::vector<std::string> tasks;
  for (const int task : {2, 0, 1}) {  // any order
    EvolutionOptions o;
    o.out_dir = (dir / ("task" + std::to_string(task))).string();
    o.array_task = task;
    o.array_tasks = 3;
    run_evolution(five_run_ga(), o);
    tasks.push_back(o.out_dir);
  }
  const nlohmann::json partial = read_json_file((dir / "task1" / "results.json").string());
  EXPECT_EQ(partial.at("array_task").at("runs"), (std::vector<int>{1, 4}));
  merge_array_runs(tasks, (dir / "merged").string(), shared_default_material_database());
  for (const char* file : {"results.json", "history.csv", "best_design.json", "convergence.svg"})
    EXPECT_EQ(read_text(dir / "merged" / file), read_text(dir / "whole" / file)) << file;
  // A missing task and a repeated one are refused, naming the run.
  try {
    merge_array_runs({tasks[0], tasks[1]}, (dir / "short").string(), shared_default_material_database());
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run 1 of 5 is in none of the folders"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(merge_array_runs({tasks[0], tasks[0], tasks[1], tasks[2]}, (dir / "twice").string(),
                                shared_default_material_database()),
               InputError);
  EvolutionOptions bad;
  bad.out_dir = (dir / "bad").string();
  bad.array_task = 3;
  bad.array_tasks = 3;
  EXPECT_THROW(run_evolution(five_run_ga(), bad), InputError);
}

}  // namespace
}  // namespace finforge
