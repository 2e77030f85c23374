#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "core/json_reader.h"
#include "core/thread_pool.h"
#include "materials/speed_interval.h"
#include "sim/simulation.h"
#include "sim/simulation_report.h"
#include "sim/trajectory.h"

namespace finforge::cli {
namespace {

struct SimulateArgs {
  std::string design_file;
  DesignFlags flags;
  DatabaseFlags database;
  bool json = false;
  bool interval = false;  // the 95 % interval for an uncalibrated design too
  std::string trajectory_file;
};

void print_interval(const SpeedInterval& s) {
  std::cout << "steady speed, 95 % interval (calibration, modulus range, thickness error): "
            << std::setprecision(4) << s.low_cm_s << " .. " << s.high_cm_s << " cm/s\n";
  if (!s.per_source) return;
  // A banded or voxel fin: which material's range moves the speed most.
  std::cout << "  modulus sd by source:";
  for (std::size_t i = 0; i < s.modulus_sources_sd_cm_s.size(); ++i)
    std::cout << (i ? "," : "") << ' ' << s.modulus_sources_sd_cm_s[i].first << ' '
              << s.modulus_sources_sd_cm_s[i].second << " cm/s";
  std::cout << "; thickness error " << s.thickness_sd_cm_s << " cm/s\n";
}

int run_simulate(const SimulateArgs& args) {
  const std::shared_ptr<const MaterialDatabase> db = load_database(args.database);
  const FinDesign design = resolve_design(args.design_file, args.flags, *db);
  const FishModel model = make_model(design);
  std::unique_ptr<CsvTrajectoryWriter> writer;
  SimulationOptions options;
  if (!args.trajectory_file.empty()) {
    check_output_path(args.trajectory_file, "--trajectory");
    refuse_same_file(args.trajectory_file, {args.design_file}, "--trajectory");
    writer = std::make_unique<CsvTrajectoryWriter>(design.fin.segments);
    options.observer = writer.get();
    options.sample_interval_s = 0.0;  // every step
  }
  const SimulationResult r = simulate(model, options);
  if (writer) write_file_atomically(args.trajectory_file, writer->text());
  // A calibrated design's prediction comes with its interval (materials/speed_interval.h); any
  // other's on asking.
  std::optional<SpeedInterval> interval;
  if (design.calibration || args.interval) {
    ThreadPool pool(resolve_thread_count(0));
    interval = predict_speed_interval(*db, design, pool);
  }
  if (args.json) {
    nlohmann::json j = result_to_json(r);
    if (interval) j["steady_speed_95_cm_s"] = speed_interval_to_json(*interval);
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << result_summary(design, r);
    if (interval) print_interval(*interval);
  }
  return r.valid ? 0 : 3;
}

}  // namespace

void register_simulate(CLI::App& app, int& status) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* c = app.add_subcommand("simulate", "Swim one fin design in the ODE simulator; report its speed.");
  c->add_option("design", args->design_file, "design file (JSON); omitted: the built-in paper fin");
  add_design_flags(*c, args->flags);
  add_database_flags(*c, args->database);
  c->add_flag("--json", args->json, "print one JSON object instead of a summary");
  c->add_flag("--interval", args->interval,
              "also the steady speed's 95 % interval over the print's modulus ranges and thickness error "
              "(a calibrated design always has it)");
  c->add_option("--trajectory", args->trajectory_file, "write the motion to this CSV file");
  c->footer("Exit status: 0 valid run, 2 bad input, 3 the run diverged (reported, not a crash).");
  c->callback([args, &status] { status = guarded([&] { return run_simulate(*args); }); });
}

}  // namespace finforge::cli
