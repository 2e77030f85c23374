#include "sim/design_io.h"

#include <sstream>

#include "core/files.h"
#include "core/json_reader.h"
#include "core/units.h"
#include "sim/calibration.h"
#include "sim/design_fields.h"

namespace finforge {
namespace {

// An array of objects under `key`, each read by `read`.
template <typename ReadFn>
void read_object_list(JsonObjectReader& r, const std::string& key, ReadFn read) {
  const nlohmann::json* list = r.child(key);
  if (list == nullptr) return;
  if (!list->is_array()) throw InputError(r.field(key) + ": is not an array (expected [ {...}, ... ])");
  for (std::size_t i = 0; i < list->size(); ++i) {
    JsonObjectReader item((*list)[i], r.field(key + "[" + std::to_string(i) + "]"));
    read(item);
    item.reject_unknown_keys();
  }
}

// A value given beside a material code must lie in that code's published range (a relative 1e-9 for the
// file's own rounding of a nominal value written at a bound).
void check_in_range(const std::string& field, double value, double lo, double hi, double to_file,
                    const std::string& unit, const std::string& code) {
  if (!(hi > 0.0) || (value >= lo * (1 - 1e-9) && value <= hi * (1 + 1e-9))) return;
  std::ostringstream msg;
  msg << field << ": " << value * to_file << " is outside " << code << "'s range (expected " << lo * to_file
      << " .. " << hi * to_file << " " << unit << ", or no value: the database's)";
  throw InputError(msg.str());
}

// The material of a fin or band: a code takes every property from the catalogue, and a value given beside
// it must lie in the code's range; with no code, the values given over `inherited` (the fin's, for a band).
// Without a catalogue a code is only a name, and then its modulus must be given.
FinMaterial read_material(JsonObjectReader& r, const FinMaterial& inherited,
                          const MaterialCatalogue* catalogue) {
  FinMaterial m = inherited;
  std::string code;
  if (r.string("material", code) && code.empty()) {
    m = FinMaterial{"", m.youngs_modulus_pa, m.density_kg_m3, m.poisson_ratio, m.loss_factor};  // no code
  } else if (!code.empty()) {
    if (catalogue != nullptr)
      m = catalogue->fin_material(code, r.field("material"));
    else if (r.child("youngs_modulus_gpa") == nullptr)
      throw InputError(r.field("material") + ": '" + clip_for_message(code) +
                       "' with no youngs_modulus_gpa and no materials database to look it up (expected a "
                       "modulus beside the code, or a reader given the database)");
    m.code = code;
  }
  const double lo = m.modulus_min_pa, hi = m.modulus_max_pa;
  if (r.number("youngs_modulus_gpa", m.youngs_modulus_pa, 1e9))
    check_in_range(r.field("youngs_modulus_gpa"), m.youngs_modulus_pa, lo, hi, 1e-9, "GPa", m.code);
  if (r.number("density_kg_m3", m.density_kg_m3))
    check_in_range(r.field("density_kg_m3"), m.density_kg_m3, m.density_min_kg_m3, m.density_max_kg_m3, 1.0,
                   "kg/m^3", m.code);
  r.number("poisson_ratio", m.poisson_ratio);
  r.number("loss_factor", m.loss_factor);
  return m;
}

// "voxel_field": {"resins": [soft, rigid], "points": [{"chord_fraction", "rigid_fraction" | "modulus_mpa"},
// ...]}; the resins' properties come from the database, so a field needs one.
void read_voxel_field(JsonObjectReader& r, FinDef& fin, const MaterialCatalogue* catalogue) {
  const nlohmann::json* field = r.child("voxel_field");
  if (field == nullptr) return;
  JsonObjectReader f(*field, r.field("voxel_field"));
  const nlohmann::json* resins = f.child("resins");
  if (resins == nullptr || !resins->is_array() || resins->size() != 2 || !(*resins)[0].is_string() ||
      !(*resins)[1].is_string())
    throw InputError(f.field("resins") + ": expected two base-resin codes, the soft one first");
  if (catalogue == nullptr)
    throw InputError(f.field("resins") + ": no materials database to look the resins up in");
  fin.voxel_field.soft = catalogue->fin_material((*resins)[0].get<std::string>(), f.field("resins[0]"));
  fin.voxel_field.rigid = catalogue->fin_material((*resins)[1].get<std::string>(), f.field("resins[1]"));
  read_object_list(f, "points", [&](JsonObjectReader& p) {
    FieldPoint point;
    p.number("chord_fraction", point.chord_fraction);
    double modulus_pa = 0.0;
    const bool by_fraction = p.number("rigid_fraction", point.rigid_fraction);
    const bool by_modulus = p.number("modulus_mpa", modulus_pa, 1e6);
    if (by_fraction == by_modulus)
      throw InputError(
          p.field(by_fraction ? "modulus_mpa" : "rigid_fraction") +
          (by_fraction ? ": given beside rigid_fraction" : ": missing") +
          " (expected one of rigid_fraction, 0 .. 1, or modulus_mpa, the blend's modulus there)");
    if (by_modulus)  // the blend model inverted; the file is written back as fractions
      point.rigid_fraction = rigid_fraction_for_modulus(fin.voxel_field, modulus_pa, p.field("modulus_mpa"));
    fin.voxel_field.points.push_back(point);
  });
  f.reject_unknown_keys();
  if (fin.voxel_field.points.empty())
    throw InputError(f.field("points") + ": missing (expected 2 .. 64 points from the root to the tip)");
}

// The planform's control points and the material bands; a band's unset properties are the fin's.
void read_shape_lists(JsonObjectReader& r, FinDef& fin, const MaterialCatalogue* catalogue) {
  read_object_list(r, "span_profile", [&](JsonObjectReader& p) {
    SpanPoint point{0.0, fin.height_m};
    p.number("chord_fraction", point.chord_fraction);
    p.number("span_cm", point.span_m, 1e-2);
    fin.span_profile.push_back(point);
  });
  read_voxel_field(r, fin, catalogue);
  read_object_list(r, "bands", [&](JsonObjectReader& b) {
    FinBand band{1.0, fin.material};
    b.number("end_fraction", band.end_fraction);
    band.material = read_material(b, fin.material, catalogue);
    fin.bands.push_back(band);
  });
}

// The section's rows of the field table, but the material's: read_material reads those against its code.
void read_fields(JsonObjectReader& r, const char* section, FinDesign& d) {
  for (const DesignField& f : design_fields()) {
    if (std::string(f.section) != section || (f.flags & kFieldMaterial) != 0) continue;
    if (f.integer != nullptr)
      r.integer(f.key, f.integer(d));
    else
      r.number(f.key, f.value(d), f.si_per_file);
  }
}

void read_fin(JsonObjectReader& r, FinDesign& d, const MaterialCatalogue* catalogue) {
  FinDef& fin = d.fin;
  read_fields(r, "fin", d);
  fin.material = read_material(r, fin.material, catalogue);
  // Given, a tip thickness must be one (0 would be a knife edge); absent, the fin is not tapered.
  if (r.number("tip_thickness_mm", fin.tip_thickness_m, 1e-3) && !(fin.tip_thickness_m > 0.0))
    throw InputError(r.field("tip_thickness_mm") + ": " + std::to_string(fin.tip_thickness_m * 1e3) +
                     " is out of range (expected 0.001 .. 50 mm: a tip the printer can make)");
  read_shape_lists(r, fin, catalogue);
  r.reject_unknown_keys();
}

void read_body(JsonObjectReader& r, FinDesign& d) {
  read_fields(r, "body", d);
  r.boolean("added_mass_coupling", d.body.added_mass_coupling);
  r.reject_unknown_keys();
}

void read_simulation(JsonObjectReader& r, FinDesign& d) {
  read_fields(r, "simulation", d);
  std::string hydro;
  if (r.string("hydro_forces", hydro))
    d.simulation.hydro_distribution = parse_hydro_distribution(hydro, r.field("hydro_forces"));
  std::string solver;
  if (r.string("constraint_solver", solver))
    d.simulation.constraint_solver = parse_constraint_solver(solver, r.field("constraint_solver"));
  r.reject_unknown_keys();
}

// A section of the file into the design: `read` reads what is not a plain number of the table.
template <typename ReadFn>
void read_section(JsonObjectReader& top, const char* key, const std::string& source, FinDesign& d,
                  ReadFn read) {
  if (const nlohmann::json* section = top.child(key)) {
    JsonObjectReader r(*section, source + ": " + key);
    read(r, d);
  }
}

// Only what a shaped or graded fin has, so the paper's rectangle keeps its file.
void write_shape(const FinDef& fin, nlohmann::json& j) {
  if (fin.tip_thickness_m > 0) j["tip_thickness_mm"] = in_file_units(fin.tip_thickness_m, 1000.0, 1e-3);
  if (!fin.span_profile.empty()) {
    j["span_profile"] = nlohmann::json::array();
    for (const auto& p : fin.span_profile)
      j["span_profile"].push_back(
          {{"chord_fraction", p.chord_fraction}, {"span_cm", in_file_units(p.span_m, 100.0, 1e-2)}});
  }
  if (!fin.voxel_field.empty()) {
    nlohmann::json points = nlohmann::json::array();
    for (const FieldPoint& p : fin.voxel_field.points)
      points.push_back({{"chord_fraction", p.chord_fraction}, {"rigid_fraction", p.rigid_fraction}});
    j["voxel_field"] = {{"resins", {fin.voxel_field.soft.code, fin.voxel_field.rigid.code}},
                        {"points", points}};
  }
  if (fin.bands.empty()) return;
  j["bands"] = nlohmann::json::array();
  for (const auto& b : fin.bands) {
    const FinMaterial& m = b.material;
    nlohmann::json band = {{"end_fraction", b.end_fraction},
                           {"youngs_modulus_gpa", in_file_units(m.youngs_modulus_pa, 1e-9, 1e9)},
                           {"density_kg_m3", m.density_kg_m3}};
    if (m.poisson_ratio > 0) band["poisson_ratio"] = m.poisson_ratio;
    if (m.loss_factor > 0) band["loss_factor"] = m.loss_factor;
    if (!m.code.empty()) band["material"] = m.code;
    j["bands"].push_back(band);
  }
}

}  // namespace

HydroDistribution parse_hydro_distribution(const std::string& text, const std::string& field) {
  if (text == "lumped") return HydroDistribution::kLumped;
  if (text == "distributed") return HydroDistribution::kDistributed;
  throw InputError(field + ": '" + text + "' is not known (expected lumped or distributed)");
}

ConstraintSolver parse_constraint_solver(const std::string& text, const std::string& field) {
  if (text == "auto") return ConstraintSolver::kAuto;
  if (text == "dense") return ConstraintSolver::kDense;
  if (text == "chain") return ConstraintSolver::kChain;
  throw InputError(field + ": '" + clip_for_message(text) + "' is not known (expected auto, dense or chain)");
}

FinDesign design_from_json(const nlohmann::json& document, const std::string& source,
                           const MaterialCatalogue* catalogue) {
  FinDesign design;
  JsonObjectReader top(document, source);
  top.string("description", design.description);
  read_section(top, "fin", source, design,
               [&](JsonObjectReader& r, FinDesign& d) { read_fin(r, d, catalogue); });
  for (const char* plain : {"gait", "water"})
    read_section(top, plain, source, design, [&](JsonObjectReader& r, FinDesign& d) {
      read_fields(r, plain, d);
      r.reject_unknown_keys();
    });
  read_section(top, "body", source, design, read_body);
  read_section(top, "simulation", source, design, read_simulation);
  if (const nlohmann::json* section = top.child("calibration")) {
    JsonObjectReader r(*section, source + ": calibration");
    design.calibration = read_calibration(r);
  }
  top.reject_unknown_keys();
  validate(design);
  return design;
}

FinDesign read_design_file(const std::string& path, const MaterialCatalogue* catalogue) {
  return design_from_json(read_json_file(path), path, catalogue);
}

namespace {

// Every row of the table in its section, in file units; a row flagged so only when it differs from absent.
void write_fields(const FinDesign& d, nlohmann::json& j) {
  for (const DesignField& f : design_fields()) {
    nlohmann::json& section = j[f.section];
    if (f.integer != nullptr) {
      section[f.key] = f.integer(const_cast<FinDesign&>(d));
      continue;
    }
    const double v = f.get(d);
    if (((f.flags & kFieldWrittenIfNotOne) != 0 && v == 1.0) ||
        ((f.flags & kFieldWrittenIfPositive) != 0 && !(v > 0)))
      continue;
    section[f.key] = in_file_units(v, 1.0 / f.si_per_file, f.si_per_file);
  }
}

}  // namespace

nlohmann::json design_to_json(const FinDesign& d) {
  nlohmann::json j;
  j["description"] = d.description;
  write_fields(d, j);
  if (!d.fin.material.code.empty()) j["fin"]["material"] = d.fin.material.code;
  write_shape(d.fin, j["fin"]);
  if (d.body.added_mass_coupling) j["body"]["added_mass_coupling"] = true;  // absent: the paper's model
  j["simulation"]["hydro_forces"] =
      d.simulation.hydro_distribution == HydroDistribution::kLumped ? "lumped" : "distributed";
  if (d.simulation.constraint_solver != ConstraintSolver::kAuto)  // absent: auto
    j["simulation"]["constraint_solver"] =
        d.simulation.constraint_solver == ConstraintSolver::kChain ? "chain" : "dense";
  if (d.calibration) j["calibration"] = calibration_to_json(*d.calibration);
  return j;
}

void write_design_file(const std::string& path, const FinDesign& design) {
  write_file_atomically(path, design_to_json(design).dump(2) + "\n");
}

}  // namespace finforge
