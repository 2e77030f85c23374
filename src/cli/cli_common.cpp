#include "cli/cli_common.h"

#include <charconv>
#include <iostream>

#include "core/files.h"
#include "core/units.h"
#include "sim/design_io.h"

namespace finforge::cli {

void add_design_flags(CLI::App& c, DesignFlags& f) {
  c.add_option("--modulus", f.modulus, "Young's modulus E, e.g. 1.9GPa [default 1.9GPa]");
  c.add_option("--length", f.length, "fin length (base to tip), e.g. 8cm [default 8cm]");
  c.add_option("--height", f.height, "fin height (span), e.g. 2.5cm [default 2.5cm]");
  c.add_option("--thickness", f.thickness, "fin thickness, e.g. 1mm [default 1mm]");
  c.add_option("--segments", f.segments, "rigid fin segments, 1..50 [default 3]");
  c.add_option("--frequency", f.frequency, "tail-beat frequency, e.g. 0.9Hz [default 0.9Hz]");
  c.add_option("--amplitude", f.amplitude, "servo amplitude (peak), e.g. 15deg [default 15deg]");
  c.add_option("--bias", f.bias, "servo bias angle, e.g. 0deg [default 0deg]");
  c.add_option("--duration", f.duration, "swimming time from rest, e.g. 10s [default 10s]");
  c.add_option("--dt", f.dt, "ODE time step, e.g. 2ms [default 4ms]");
  c.add_option("--hydro", f.hydro, "segment forces: lumped (the paper) or distributed [default lumped]");
  c.add_option("--constraint-solver", f.constraint_solver,
               "the joints' solve: dense (ODE's dense step, the reference), chain (the same equations in "
               "linear time) or auto (chain unless the fin is a uniform rectangle) [default auto]");
}

void add_database_flags(CLI::App& c, DatabaseFlags& f) {
  c.add_option("--database", f.materials_file, "materials JSON file [default: the embedded PolyJet set]");
  c.add_option("--printer", f.printer_file, "printer profile JSON file [default: the embedded Connex350]");
  c.add_option(
      "--resins", f.resins,
      "the base resins loaded in the printer, e.g. FLX930,RGD835, or any (cartridges changed between jobs) "
      "[default: the printer profile's, FLX930,RGD835]");
}

std::shared_ptr<const MaterialDatabase> load_database(const DatabaseFlags& f) {
  if (!f.given()) return shared_default_material_database();
  const bool files = !f.materials_file.empty() || !f.printer_file.empty();
  MaterialDatabase db =
      files ? read_material_database(f.materials_file, f.printer_file) : default_material_database();
  if (f.resins.empty()) return std::make_shared<const MaterialDatabase>(std::move(db));
  std::vector<std::string> codes;
  for (std::size_t start = 0;;) {
    const std::size_t comma = f.resins.find(',', start);
    codes.push_back(f.resins.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (codes.back().empty())
      throw InputError("--resins: '" + clip_for_message(f.resins) +
                       "' has an empty code (expected CODE,CODE or any)");
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return std::make_shared<const MaterialDatabase>(db.with_loaded_resins(codes, "--resins"));
}

namespace {

// Each design flag: what it sets, and the design-file field its value is checked as, so that an error
// caused by a flag names the flag (not a field of a file the user did not write).
struct DesignFlag {
  const std::optional<std::string> DesignFlags::*value;
  const char* flag;
  const char* field;
  void (*apply)(FinDesign&, const std::string&);
};

const DesignFlag kDesignFlags[] = {
    {&DesignFlags::modulus, "--modulus", "fin.youngs_modulus_gpa",
     [](FinDesign& d, const std::string& v) {
       d.fin.material.youngs_modulus_pa = parse_quantity(v, Dimension::kPressure, "--modulus");
     }},
    {&DesignFlags::length, "--length", "fin.length_cm",
     [](FinDesign& d, const std::string& v) {
       d.fin.length_m = parse_quantity(v, Dimension::kLength, "--length");
     }},
    {&DesignFlags::height, "--height", "fin.height_cm",
     [](FinDesign& d, const std::string& v) {
       d.fin.height_m = parse_quantity(v, Dimension::kLength, "--height");
     }},
    {&DesignFlags::thickness, "--thickness", "fin.thickness_mm",
     [](FinDesign& d, const std::string& v) {
       d.fin.thickness_m = parse_quantity(v, Dimension::kLength, "--thickness");
     }},
    {&DesignFlags::segments, "--segments", "fin.segments",
     [](FinDesign& d, const std::string& v) { d.fin.segments = parse_integer(v, "--segments"); }},
    {&DesignFlags::frequency, "--frequency", "gait.frequency_hz",
     [](FinDesign& d, const std::string& v) {
       d.gait.frequency_hz = parse_quantity(v, Dimension::kFrequency, "--frequency");
     }},
    {&DesignFlags::amplitude, "--amplitude", "gait.amplitude_deg",
     [](FinDesign& d, const std::string& v) {
       d.gait.amplitude_rad = parse_quantity(v, Dimension::kAngle, "--amplitude");
     }},
    {&DesignFlags::bias, "--bias", "gait.bias_deg",
     [](FinDesign& d, const std::string& v) {
       d.gait.bias_rad = parse_quantity(v, Dimension::kAngle, "--bias");
     }},
    {&DesignFlags::duration, "--duration", "simulation.duration_s",
     [](FinDesign& d, const std::string& v) {
       d.simulation.duration_s = parse_quantity(v, Dimension::kTime, "--duration");
     }},
    {&DesignFlags::dt, "--dt", "simulation.time_step_ms",
     [](FinDesign& d, const std::string& v) {
       d.simulation.time_step_s = parse_quantity(v, Dimension::kTime, "--dt");
     }},
    {&DesignFlags::hydro, "--hydro", "simulation.hydro_forces",
     [](FinDesign& d, const std::string& v) {
       d.simulation.hydro_distribution = parse_hydro_distribution(v, "--hydro");
     }},
    {&DesignFlags::constraint_solver, "--constraint-solver", "simulation.constraint_solver",
     [](FinDesign& d, const std::string& v) {
       d.simulation.constraint_solver = parse_constraint_solver(v, "--constraint-solver");
     }},
};

}  // namespace

FinDesign resolve_design(const std::string& file, const DesignFlags& f, const MaterialDatabase& db) {
  FinDesign d = file.empty() ? FinDesign{} : read_design_file(file, &db);  // the file's own errors name it
  std::string given;
  for (const DesignFlag& flag : kDesignFlags)
    if (const auto& value = f.*flag.value) {
      flag.apply(d, *value);
      given += std::string(given.empty() ? "" : ", ") + flag.flag;
    }
  try {
    validate(d);
  } catch (const InputError& e) {
    // Out of range because of a flag: name the flag, as the user typed it.
    const std::string what = e.what();
    for (const DesignFlag& flag : kDesignFlags)
      if (f.*flag.value && what.rfind(std::string(flag.field) + ":", 0) == 0)
        throw InputError(flag.flag + what.substr(std::string(flag.field).size()));
    if (what.rfind("simulation:", 0) == 0 && (f.duration || f.dt))
      throw InputError("--duration, --dt" + what.substr(10));
    throw InputError((file.empty() ? std::string("design") : file) + ": " + what +
                     (given.empty() ? "" : " (with " + given + ")"));
  }
  return d;
}

int parse_integer(const std::string& text, const std::string& field) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty())
    throw InputError(field + ": '" + text + "' is not an integer");
  return value;
}

int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << "finforge: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "finforge: failed: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace finforge::cli
