// An evolution experiment: which genes, which algorithm, how many runs, on which base design.
//
// Experiment file (JSON), every key but "genes" optional:
// {
//   "description": "...",
//   "algorithm": "hill_climber" | "genetic" | "cmaes" | "nsga2",
//   "runs": 30, "seed": 1,
//   "evaluations": 100,                      // hill climber: per run, the first included
//   "population": 125, "generations": 100,   // genetic, cmaes (lambda; default 4 + 3 ln n), nsga2 (40)
//   "tournament_size": 3, "elite_fraction": 0.1, "crossover_rate": 0.0, "mutation_rate": 1.0,
//   "bounds_rule": "reflect" | "clamp",      // hill climber and genetic
//   "initial_step_fraction": 0.3,            // cmaes: sigma0, a fraction of each gene's range
//   "restarts": 0,                           // cmaes: IPOP restarts, each doubling the population
//   "tolerance_x_fraction": 1e-11,           // cmaes: stop when the spread is below this fraction
//   "tolerance_fitness": 1e-12,              // cmaes: ... or the recent best fitness spans less
//   "crossover_eta": 20, "mutation_eta": 20, // nsga2: SBX and polynomial mutation indices;
//                                            // crossover_rate defaults to 0.9, mutation_rate to 1/genes
//   "objectives": ["mean_speed", "mean_servo_power"],  // nsga2: two or more, see objectives.h
//   "hypervolume_reference": {"mean_speed": 0, "mean_servo_power": 0.05},  // nsga2, objective units;
//                                            // default: 0 for speeds, generation 0's worst otherwise
//   "fitness": "mean_speed" | "steady_speed",
//   "genes": [{"name": "youngs_modulus_gpa", "min": 0, "max": 5, "mutation_variance": 0.1}, ...],
//   "fixed_area_cm2": 20,                    // with a length_cm gene: height = area / length
//   "printable": true,                       // the genome picks a material (gene "material") and a
//                                            // thickness the printer can make instead of a free modulus
//   "materials": ["FLX9870-DM", ...],         // printable only: the choice (default: every printable one)
//   "resins": ["FLX930", "RGD835"],          // shaped, graded fins: see graded_genome.h for their genes
//   A key another algorithm reads is refused (ExperimentDef::algorithm holds the chosen one's settings).
//   "refine": {"top": 3, "tolerance": 0.005, "max_segments": 48},  // converged figures (refinement.h)
//   "design": { a design object, see design_io.h } or "design_file": "paper_fin.json" (relative to
//             the experiment file)
// }
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "evolve/objectives.h"
#include "evolve/refinement.h"
#include "materials/material_database.h"
#include "optim/cmaes.h"
#include "optim/nsga2.h"
#include "optim/optimizer.h"
#include "sim/fin_design.h"

namespace finforge {

// Each algorithm's own settings, as its optimiser takes them (pagmo's model: an algorithm owns its
// parameters, the experiment holds one of them). The hill climber's and the GA's per-gene variances are
// the genes' mutation_variance, filled in by make_algorithm(). The order is the file names' order
// (experiment_algorithms.cpp).
using AlgorithmSettings = std::variant<HillClimberParams, GeneticParams, CmaesParams, Nsga2Params>;
// kSpeedLowerBound: the low end of the steady speed's 95 % interval under the base design's calibration
// (materials/speed_interval.h: its coefficients' uncertainty and model gap, the bound material's modulus
// range, the printer's thickness error), so the winner is one the tank is likely to confirm.
enum class FitnessKind { kMeanSpeed, kSteadySpeed, kSpeedLowerBound };

// A gene, in the units its name carries (GPa for youngs_modulus_gpa, cm for length_cm, ...). The gene
// "material" is an index into the printable choice, softest first, so a small step is a small change
// of stiffness; its bounds are set from the choice.
struct GeneDef {
  std::string name;
  double min = 0.0;
  double max = 1.0;
  double mutation_variance = 0.01;  // Gaussian step variance, gene units squared
  // Read from the file: a material gene's bounds are the number of choices, so given ones must agree.
  bool bounds_given = false;
};

// The gene names a fin genome may use.
const std::vector<std::string>& known_gene_names();

struct ExperimentDef {
  std::string description;
  AlgorithmSettings algorithm = GeneticParams{};
  int runs = 1;            // independent replicates, >= 1
  std::uint64_t seed = 1;  // the experiment's seed; each run's seed derives from it
  // The problem's objectives when it has several (a multi-objective algorithm: nsga2, two or more);
  // empty: the fitness is the one objective.
  std::vector<ObjectiveKind> objectives;
  std::vector<double> hypervolume_reference;  // per objective in its units; empty: the default
  FitnessKind fitness = FitnessKind::kMeanSpeed;
  std::vector<GeneDef> genes;
  double fixed_area_m2 = 0.0;  // > 0: height follows length
  // > 0: a fin narrower at the root is infeasible (an invalid evaluation): the root tab's hole row must
  // fit it. The pipeline sets it from export.holes.
  double min_root_span_m = 0.0;
  bool printable = false;
  std::vector<FinMaterial> materials;       // printable: softest first (the database's, with ranges)
  std::vector<std::string> resins;          // graded fins: the two base resins (graded_genome.h)
  std::vector<FinMaterial> band_materials;  // graded fins: the materials of that pair, softest first
  FinDesign design;
  RefinementDef refine;  // multi-fidelity: the best designs re-simulated until converged in N (off: 0)
  // The catalogue the material genes pick from, the base design's codes are read with, and whose printer
  // bounds the thickness genes and the speed intervals: handed to the reader, never fetched.
  std::shared_ptr<const MaterialDatabase> database;
};

// `database` must not be null: a printable or graded genome and any material code in the base design are
// resolved in it.
ExperimentDef experiment_from_json(const nlohmann::json& document, const std::string& source,
                                   std::shared_ptr<const MaterialDatabase> database,
                                   const std::string& base_dir = ".");
ExperimentDef read_experiment_file(const std::string& path, std::shared_ptr<const MaterialDatabase> database);
// The experiment's database; std::logic_error when a hand-built experiment has none.
const MaterialDatabase& experiment_database(const ExperimentDef& experiment);
nlohmann::json experiment_to_json(const ExperimentDef& experiment);  // design inlined
void validate(const ExperimentDef& experiment);

// The design that a genome stands for: the base design with each gene applied (then the fixed area).
FinDesign apply_genes(const ExperimentDef& experiment, const Genes& genes);

// The narrowest and the widest root span the experiment's genomes can give, m: what a tab's hole row is
// checked against before an evolution is run.
struct RootSpanRange {
  double narrowest_m = 0.0;
  double widest_m = 0.0;
};
RootSpanRange root_span_range(const ExperimentDef& experiment);

// Fitness = the chosen speed in cm/s; an invalid design or a diverged run is an invalid evaluation.
// NSGA-II experiments: the objectives too, each maximised (minimised ones negated), fitness the first.
class FinProblem : public Problem {
 public:
  explicit FinProblem(ExperimentDef experiment) : experiment_(std::move(experiment)) {}
  std::vector<GeneBounds> bounds() const override;
  Evaluation evaluate(const Genes& genes) const override;
  // The experiment's objectives when it has several (NSGA-II), else 1: the fitness.
  std::size_t objective_count() const override;
  const ExperimentDef& experiment() const { return experiment_; }

 private:
  ExperimentDef experiment_;
};

// The algorithm object for run `run` of the experiment, seeded from the experiment seed.
std::unique_ptr<Algorithm> make_algorithm(const ExperimentDef& experiment, int run);

// The objectives of one valid evaluation in their own units (undoing the optimiser's signs).
std::vector<double> objectives_in_units(const ExperimentDef& experiment, const Evaluation& evaluation);
// The same by output column ({"mean_speed_cm_s": ..., ...}); null when the evaluation is invalid.
nlohmann::json objectives_to_json(const ExperimentDef& experiment, const Evaluation& evaluation);

// Evaluations a whole experiment performs (elites are carried, not re-evaluated; CMA-ES: without
// restarts, which double the population, and without an early finish).
long planned_evaluations(const ExperimentDef& experiment);

}  // namespace finforge
