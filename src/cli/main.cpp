// finforge: design, evolve, match, export and trial robotic-fish caudal fins.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/cluster_link.h"
#include "cli/commands.h"

int main(int argc, char** argv) {
  // Under mpirun the worker ranks only simulate; rank 0 runs the command below.
  if (const int worker_status = finforge::cli::start_cluster(argc, argv); worker_status >= 0)
    return worker_status;
  const int status = finforge::cli::run_command(argc, argv);
  finforge::cli::stop_cluster();
  return status;
}

int finforge::cli::run_command(int argc, char** argv) {
  CLI::App app{"finforge " FINFORGE_VERSION
               ": evolve flexible caudal fins for robotic fish in ODE, match them to printable materials,\n"
               "export printable meshes and plan test-tank trials."};
  app.require_subcommand(1);
  app.set_version_flag("--version", FINFORGE_VERSION);
  int status = 0;
  finforge::cli::register_run(app, status);
  finforge::cli::register_simulate(app, status);
  finforge::cli::register_evolve(app, status);
  finforge::cli::register_merge(app, status);
  finforge::cli::register_model(app, status);
  finforge::cli::register_sweep(app, status);
  finforge::cli::register_materials(app, status);
  finforge::cli::register_export(app, status);
  finforge::cli::register_trials(app, status);
  finforge::cli::register_bench(app, status);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // One line, as every other bad input gets (CLI11's own exit() adds a second).
    std::cerr << "finforge: error: " << e.what() << " (see finforge --help)\n";
    return 2;
  }
  // A result that could not be written (a full disk, a closed pipe) is a failed command.
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "finforge: failed: standard output: write failed\n";
    return 1;
  }
  return status;
}
