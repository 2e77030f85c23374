#include "cli/cli_common.h"

#include <charconv>
#include <iostream>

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
}

void add_database_flags(CLI::App& c, DatabaseFlags& f) {
  c.add_option("--database", f.materials_file, "materials JSON file [default: the embedded PolyJet set]");
  c.add_option("--printer", f.printer_file, "printer profile JSON file [default: the embedded Connex350]");
}

std::shared_ptr<const MaterialDatabase> load_database(const DatabaseFlags& f) {
  if (!f.given()) return shared_default_material_database();
  return std::make_shared<const MaterialDatabase>(read_material_database(f.materials_file, f.printer_file));
}

FinDesign resolve_design(const std::string& file, const DesignFlags& f, const MaterialDatabase& db) {
  FinDesign d = file.empty() ? FinDesign{} : read_design_file(file, &db);
  if (!f.modulus.empty())
    d.fin.material.youngs_modulus_pa = parse_quantity(f.modulus, Dimension::kPressure, "--modulus");
  if (!f.length.empty()) d.fin.length_m = parse_quantity(f.length, Dimension::kLength, "--length");
  if (!f.height.empty()) d.fin.height_m = parse_quantity(f.height, Dimension::kLength, "--height");
  if (!f.thickness.empty())
    d.fin.thickness_m = parse_quantity(f.thickness, Dimension::kLength, "--thickness");
  if (!f.segments.empty()) d.fin.segments = parse_integer(f.segments, "--segments");
  if (!f.frequency.empty())
    d.gait.frequency_hz = parse_quantity(f.frequency, Dimension::kFrequency, "--frequency");
  if (!f.amplitude.empty())
    d.gait.amplitude_rad = parse_quantity(f.amplitude, Dimension::kAngle, "--amplitude");
  if (!f.bias.empty()) d.gait.bias_rad = parse_quantity(f.bias, Dimension::kAngle, "--bias");
  if (!f.duration.empty())
    d.simulation.duration_s = parse_quantity(f.duration, Dimension::kTime, "--duration");
  if (!f.dt.empty()) d.simulation.time_step_s = parse_quantity(f.dt, Dimension::kTime, "--dt");
  if (!f.hydro.empty()) d.simulation.hydro_distribution = parse_hydro_distribution(f.hydro, "--hydro");
  try {
    validate(d);
  } catch (const InputError& e) {
    throw InputError((file.empty() ? std::string("design") : file) + ": " + e.what());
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
