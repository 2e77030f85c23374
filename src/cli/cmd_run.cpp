#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/cli_common.h"
#include "cli/cluster_link.h"
#include "cli/commands.h"
#include "core/error.h"
#include "pipeline/pipeline.h"

namespace finforge::cli {
namespace {

struct RunArgs {
  std::string pipeline_file, out_dir = "finforge_run";
  bool resume = false, quiet = false, overwrite = false;
  DatabaseFlags database;
};

int run_run(const RunArgs& a) {
  const std::shared_ptr<const MaterialDatabase> db = load_database(a.database);
  PipelineDef pipeline =
      a.pipeline_file.empty() ? default_pipeline(db) : read_pipeline_file(a.pipeline_file, db);
  if (a.database.given() && pipeline.source.contains("database"))
    throw finforge::InputError(
        "--database: given together with the pipeline file's \"database\" key (expected one)");
  PipelineOptions options;
  options.out_dir = a.out_dir;
  options.resume = a.resume;
  options.overwrite = a.overwrite;
  if (a.resume && a.overwrite) throw finforge::InputError("--overwrite: given with --resume (expected one)");
  options.make_backend = cluster_backend();
  options.on_progress = [](const std::string& line) { std::cerr << line << std::endl; };
  if (!a.quiet) options.on_step_progress = [](const std::string& line) { std::cerr << line << '\n'; };
  const PipelineResult r = run_pipeline(pipeline, options);
  for (const auto& w : r.warnings) std::cerr << "warning: " << w << '\n';
  std::cout << "stages run: " << r.stages_run.size()
            << ", skipped (done earlier): " << r.stages_skipped.size() << '\n'
            << "printable design: " << a.out_dir << "/match/printable_design.json\n";
  if (std::filesystem::is_directory(std::filesystem::path(a.out_dir) / "export" / "voxel"))
    std::cout << "voxel stack: " << a.out_dir << "/export/voxel/{layer_*.png,manifest.json}; its levels "
              << a.out_dir << "/export/fin.3mf; the reference fin " << a.out_dir << "/export/reference.3mf\n";
  else
    std::cout << "meshes: " << a.out_dir << "/export/{fin.stl,fin.3mf,trial_set.3mf} and per-material STLs\n";
  std::cout << "trial sheet: " << a.out_dir << "/trials/sheet.html\n"
            << "report: " << r.report_path << '\n';
  return 0;
}

}  // namespace

void register_run(CLI::App& app, int& status) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* c = app.add_subcommand(
      "run", "The whole pipeline: evolve, match a printable material, export STL/3MF, plan trials, report.");
  c->add_option("pipeline", a->pipeline_file,
                "pipeline file (JSON), e.g. examples/pipeline_paper.json; omitted: the embedded default "
                "(examples/pipeline_default.json)");
  c->add_option("--out", a->out_dir, "output folder [default: finforge_run]");
  c->add_flag("--resume", a->resume, "start again at the first stage not done (after a failure or a kill)");
  c->add_flag("--quiet", a->quiet,
              "no progress lines within a stage (the evolution's generations, the match's simulations)");
  c->add_flag("--overwrite", a->overwrite, "start again in a folder that holds an earlier run");
  add_database_flags(*c, a->database);
  c->footer(
      "Exit status: 0 done, 2 bad input (the failing stage is named; earlier outputs are kept), 1 other.");
  c->callback([a, &status] { status = guarded([&] { return run_run(*a); }); });
}

}  // namespace finforge::cli
