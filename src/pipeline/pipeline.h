// The whole job in one call: evolve, match a printable material, export, plan trials, report.
//
// Pipeline file (JSON), every section optional but "experiment":
// {
//   "description": "...",
//   "experiment": { an experiment, see experiment.h } or "experiment_file": "paper_ga.json",
//   "match":  {"robust": true, "samples": 0, "seed": 1, "top": 8},
//   "export": {"holes": "2x2mm@10mm", "tab": true, "tab_length_mm": 10, "tab_thickness_mm": 3,
//              "tab_material": "RGD835"},
//   "trials": {"replicates": 5, "seed": 1, "distance_m": 1.0, "settle_s": 20, "assumed_sd_cm_s": 0.3,
//              "reference_modulus_gpa": 1.9, "reference_thickness_mm": 1.0, "reference_geometry": "design",
//              "tank_length_m": 3.0},
//   "database": {"materials_file": "my_materials.json", "printer_file": "my_printer.json"},
//   "threads": 0
// }
// Paths are relative to the pipeline file.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "evolve/experiment.h"
#include "export/fin_export.h"
#include "materials/material_match.h"
#include "optim/batch_evaluator.h"
#include "trials/trial_plan.h"

namespace finforge {

struct PipelineDef {
  std::string description;
  ExperimentDef experiment;
  MatchOptions match;  // robust by default
  int match_top = 8;   // matches kept in match/matches.json and the report
  ExportOptions export_options;
  std::string holes;  // as given, for the record
  TrialPlanDef trials;
  double reference_modulus_pa = 1.9e9;  // the paper's reference fin: its simulated optimum ...
  double reference_thickness_m = 1e-3;  // ... printed as its physical fins were
  // The reference fin's planform: the evolved design's (length, span profile; "design", the default, so
  // that only the stiffness differs between the two fins) or the paper's 8 x 2.5 cm ("paper").
  bool reference_at_paper_geometry = false;
  int threads = 0;        // 0 = all cores
  nlohmann::json source;  // the file as read, written to DIR/pipeline.json
  // The one catalogue every stage uses: the evolution's genes, the match, the export, the trials.
  std::shared_ptr<const MaterialDatabase> database;
};

// `database`: the one to use unless the file has a "database" key (the CLI's --database, or the embedded).
PipelineDef pipeline_from_json(const nlohmann::json& document, const std::string& source,
                               std::shared_ptr<const MaterialDatabase> database,
                               const std::string& base_dir = ".");
PipelineDef read_pipeline_file(const std::string& path, std::shared_ptr<const MaterialDatabase> database);
// The embedded default (examples/pipeline_default.json): a short evolution of the paper's fin.
PipelineDef default_pipeline(std::shared_ptr<const MaterialDatabase> database);

const std::vector<std::string>& pipeline_stages();  // evolve, match, export, trials, report

struct PipelineOptions {
  std::string out_dir = "finforge_run";
  bool resume = false;     // skip the stages DIR/pipeline_state.json marks done; carry on a cut evolution
  bool overwrite = false;  // start again in a folder that holds an earlier run (finforge's own files only)
  std::function<void(const std::string& line)> on_progress;  // one line per stage start and end
  // Progress within a long stage: the evolution's generations, the match's simulations.
  std::function<void(const std::string& line)> on_step_progress;
  std::function<ComputeBackend(const ExperimentDef&, const Problem&)> make_backend;  // see EvolutionOptions
};

struct PipelineResult {
  std::vector<std::string> stages_run;
  std::vector<std::string> stages_skipped;  // already done (resume)
  std::vector<std::string> warnings;
  std::string report_path;
};

// Runs every stage not yet done. A failing stage throws (its error, prefixed with the stage name) and
// leaves the earlier stages' outputs and the state file as they were, so that resume starts there.
PipelineResult run_pipeline(const PipelineDef& pipeline, const PipelineOptions& options);

}  // namespace finforge
