// Shared pieces of the command line: design flags with units, output helpers, the error contract.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "materials/material_database.h"
#include "sim/fin_design.h"

namespace finforge::cli {

// Flags that override a design file's values. Not given: nullopt (given empty, it is an error).
struct DesignFlags {
  std::optional<std::string> modulus, length, height, thickness, segments, frequency, amplitude, bias,
      duration, dt, hydro, constraint_solver;
};

void add_design_flags(CLI::App& command, DesignFlags& flags);

// --database and --printer: the one materials catalogue a command uses, for every design, genome, match,
// export and trial it touches. Empty: the embedded Connex350 set.
// --resins: the printer's state, the base resins loaded (CODE,CODE); every command that chooses or checks
// a material offers, chooses and exports only what they jet.
struct DatabaseFlags {
  std::string materials_file, printer_file, resins;
  bool given() const { return !materials_file.empty() || !printer_file.empty() || !resins.empty(); }
};
void add_database_flags(CLI::App& command, DatabaseFlags& flags);
std::shared_ptr<const MaterialDatabase> load_database(const DatabaseFlags& flags);

// The built-in default design, or the file (its codes read in `db`), with the flags applied on top;
// validated.
FinDesign resolve_design(const std::string& design_file, const DesignFlags& flags,
                         const MaterialDatabase& db);

// Parses a whole decimal integer, or throws InputError naming `field`.
int parse_integer(const std::string& text, const std::string& field);

// Runs a command body: InputError -> one line on stderr, exit 2; any other error -> exit 1.
int guarded(const std::function<int()>& body);

}  // namespace finforge::cli
