// finforge model / finforge sweep: speed against Young's modulus, from the anchored analytic model or
// through the ODE simulator in parallel.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "core/json_reader.h"
#include "core/progress.h"
#include "core/svg_plot.h"
#include "sim/sweep.h"

namespace finforge::cli {
namespace {

struct SweepArgs {
  std::string design_file, sweep, out;
  DesignFlags flags;
  DatabaseFlags database;
  int threads = 0;
  bool quiet = false;
};

int run_sweep(const SweepArgs& a, SweepModel model) {
  if (!a.out.empty()) check_output_path(a.out, "--out");
  const FinDesign base = resolve_design(a.design_file, a.flags, *load_database(a.database));
  // Progress on stderr (stdout may be the CSV).
  ProgressMeter meter(model == SweepModel::kSimulation ? "sweep" : "model", "moduli", stderr_progress_sink());
  const BatchProgress progress = std::ref(meter);
  const ModulusSweep sweep = sweep_modulus(base, parse_modulus_range(a.sweep, "--sweep-modulus"), model,
                                           a.threads, a.quiet ? nullptr : &progress);
  if (!a.out.empty()) {
    write_file_atomically(a.out, sweep_csv(sweep));
    write_file_atomically(std::filesystem::path(a.out).replace_extension(".svg").string(),
                          render_svg(sweep_figure(sweep)));
  } else {
    std::cout << sweep_csv(sweep);
  }
  std::cout << sweep_summary(sweep);
  return 0;
}

void add_common(CLI::App* c, SweepArgs& a) {
  c->add_option("design", a.design_file, "design file (JSON); omitted: the built-in paper fin");
  add_design_flags(*c, a.flags);
  add_database_flags(*c, a.database);
  c->add_option("--sweep-modulus", a.sweep, "FROM:TO:STEP, e.g. 0.05GPa:5GPa:0.05GPa")->required();
  c->add_option("--out", a.out, "CSV file (a figure is written beside it as .svg); omitted: CSV on stdout");
  c->add_option("--threads", a.threads, "worker threads [default: all cores]");
  c->add_flag("--quiet", a.quiet, "no progress lines on stderr");
}

}  // namespace

void register_model(CLI::App& app, int& status) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* c = app.add_subcommand(
      "model",
      "Anchored-body analytic model (body held, massless segments): speed against modulus (Fig. 4).");
  add_common(c, *a);
  c->callback([a, &status] { status = guarded([&] { return run_sweep(*a, SweepModel::kAnchored); }); });
}

void register_sweep(CLI::App& app, int& status) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* c =
      app.add_subcommand("sweep", "ODE simulation of every modulus in a range, in parallel (Fig. 5).");
  add_common(c, *a);
  c->callback([a, &status] { status = guarded([&] { return run_sweep(*a, SweepModel::kSimulation); }); });
}

}  // namespace finforge::cli
