// finforge: design, evolve, match, export and trial robotic-fish caudal fins.
#include <CLI/CLI.hpp>

#include "cli/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"finforge " FINFORGE_VERSION
               ": evolve flexible caudal fins for robotic fish in ODE, match them to printable materials,\n"
               "export printable meshes and plan test-tank trials."};
  app.require_subcommand(1);
  app.set_version_flag("--version", FINFORGE_VERSION);
  int status = 0;
  finforge::cli::register_run(app, status);
  finforge::cli::register_simulate(app, status);
  finforge::cli::register_evolve(app, status);
  finforge::cli::register_model(app, status);
  finforge::cli::register_sweep(app, status);
  finforge::cli::register_materials(app, status);
  finforge::cli::register_export(app, status);
  finforge::cli::register_trials(app, status);
  finforge::cli::register_bench(app, status);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return status;
}
