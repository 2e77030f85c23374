#include "materials/material_database.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <tuple>

#include "core/files.h"
#include "core/json_reader.h"

namespace finforge {

extern const char* const kEmbeddedMaterialsJson;
extern const char* const kEmbeddedPrinterJson;

namespace {

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

Provenance parse_provenance(const std::string& text, const std::string& field) {
  if (text == "published") return Provenance::kPublished;
  if (text == "measured") return Provenance::kMeasured;
  if (text == "derived") return Provenance::kDerived;
  if (text == "estimated") return Provenance::kEstimated;
  throw InputError(field + ": '" + text +
                   "' is not a provenance (expected published, measured, derived or estimated)");
}

// {"min", "max", "provenance", "source"[, "formula" | "status"]}, file units x scale -> SI. A derived
// range may leave out min and max: the loader computes them from the formula (check_derived).
PropertyRange read_range(const nlohmann::json& object, const std::string& path, double scale) {
  JsonObjectReader r(object, path);
  PropertyRange range;
  const bool has_min = r.number("min", range.min, scale), has_max = r.number("max", range.max, scale);
  std::string provenance;
  if (!r.string("provenance", provenance))
    throw InputError(r.field("provenance") +
                     ": missing (expected published, measured, derived or estimated)");
  range.provenance = parse_provenance(provenance, r.field("provenance"));
  if (!r.string("source", range.source) || range.source.empty())
    throw InputError(r.field("source") + ": missing (expected who says so and how sure)");
  r.string("formula", range.formula);
  r.string("status", range.status);
  r.reject_unknown_keys();
  if (range.provenance == Provenance::kPublished && range.status != "verified" &&
      range.status != "second-hand" && range.status != "unverified")
    throw InputError(r.field("status") + ": '" + range.status +
                     "' is not known (expected verified, second-hand or unverified for a published value)");
  if (range.provenance != Provenance::kPublished && !range.status.empty())
    throw InputError(r.field("status") + ": given for a " + provenance_name(range.provenance) +
                     " value (expected it only on published ones)");
  if (range.provenance == Provenance::kDerived && range.formula.empty())
    throw InputError(r.field("formula") + ": missing (expected the formula a derived value comes from)");
  if (!range.formula.empty() && range.formula != "qi_shore_a")
    throw InputError(r.field("formula") + ": '" + range.formula + "' is not known (expected qi_shore_a)");
  if (range.provenance != Provenance::kDerived && !range.formula.empty())
    throw InputError(r.field("formula") + ": given for a " + provenance_name(range.provenance) + " value");
  if (range.provenance == Provenance::kDerived && !has_min && !has_max) return range;
  if (!has_min) throw InputError(r.field("min") + ": missing (expected a number)");
  if (!has_max) throw InputError(r.field("max") + ": missing (expected a number)");
  if (!(range.min > 0)) throw InputError(r.field("min") + ": " + str(range.min / scale) + " is not positive");
  if (!(range.max >= range.min))
    throw InputError(r.field("max") + ": " + str(range.max / scale) + " is below min (" +
                     str(range.min / scale) + ")");
  return range;
}

// {"value", "provenance", "source"} within [lo, hi].
PropertyValue read_value(const nlohmann::json& object, const std::string& path, double lo, double hi) {
  JsonObjectReader r(object, path);
  PropertyValue v;
  if (!r.number("value", v.value)) throw InputError(r.field("value") + ": missing (expected a number)");
  std::string provenance;
  if (!r.string("provenance", provenance))
    throw InputError(r.field("provenance") + ": missing (expected published, measured or estimated)");
  v.provenance = parse_provenance(provenance, r.field("provenance"));
  if (!r.string("source", v.source) || v.source.empty())
    throw InputError(r.field("source") + ": missing (expected who says so and how sure)");
  r.reject_unknown_keys();
  if (!(v.value >= lo && v.value <= hi))
    throw InputError(r.field("value") + ": " + str(v.value) + " is out of range (expected " + str(lo) +
                     " .. " + str(hi) + ")");
  return v;
}

std::array<double, 3> parse_colour(const std::string& text, const std::string& field) {
  const bool ok = text.size() == 7 && text[0] == '#' &&
                  std::all_of(text.begin() + 1, text.end(), [](char c) { return std::isxdigit(c) != 0; });
  if (!ok) throw InputError(field + ": '" + text + "' is not a colour (expected #RRGGBB)");
  std::array<double, 3> rgb{};
  for (int i = 0; i < 3; ++i) rgb[i] = std::stoi(text.substr(1 + 2 * i, 2), nullptr, 16) / 255.0;
  return rgb;
}

void read_bases(JsonObjectReader& named, Material& m) {
  if (const nlohmann::json* bases = named.child("bases")) {
    if (!bases->is_array()) throw InputError(named.field("bases") + ": is not an array");
    for (std::size_t i = 0; i < bases->size(); ++i) {
      JsonObjectReader b((*bases)[i], named.field("bases[" + std::to_string(i) + "]"));
      MaterialBase base;
      const nlohmann::json* codes = b.child("codes");
      if (codes == nullptr || !codes->is_array() || codes->empty() ||
          !std::all_of(codes->begin(), codes->end(), [](const auto& c) { return c.is_string(); }))
        throw InputError(b.field("codes") + ": missing (expected the resin codes that can fill this slot)");
      for (const auto& c : *codes) base.codes.push_back(c.get<std::string>());
      b.string("role", base.role);
      b.reject_unknown_keys();
      if (base.role != "primary" && base.role != "secondary")
        throw InputError(b.field("role") + ": '" + base.role +
                         "' is not known (expected primary or secondary)");
      m.bases.push_back(base);
    }
  }
  if (m.digital && m.bases.size() < 2)
    throw InputError(named.field("bases") + ": " + std::to_string(m.bases.size()) +
                     " bases (expected at least the two a digital material mixes)");
  if (!m.digital && !m.bases.empty()) throw InputError(named.field("bases") + ": given for a base material");
}

void read_shore(JsonObjectReader& named, Material& m) {
  const nlohmann::json* s = named.child("shore");
  if (s == nullptr) return;
  JsonObjectReader sr(*s, named.field("shore"));
  std::string scale;
  sr.string("scale", scale);
  if (scale != "A" && scale != "D")
    throw InputError(sr.field("scale") + ": '" + scale + "' is not a Shore scale (expected A or D)");
  m.shore_scale = scale[0];
  nlohmann::json rest = *s;
  rest.erase("scale");
  m.shore = read_range(rest, named.field("shore"), 1.0);
  if (m.shore->max > 100)
    throw InputError(sr.field("max") + ": " + str(m.shore->max) + " is above 100 points");
}

// A derived modulus is what its formula gives, so that nobody edits it into a "measurement".
void check_derived(const JsonObjectReader& named, Material& m) {
  if (!m.modulus_pa || m.modulus_pa->formula.empty()) return;
  const std::string field = named.field("youngs_modulus_mpa");
  if (!m.shore || m.shore_scale != 'A')
    throw InputError(field + ".formula: qi_shore_a needs a Shore A range (expected \"shore\" with scale A)");
  if (m.shore->min < 20 || m.shore->max > 99)
    throw InputError(field + ": Shore A " + str(m.shore->min) + ".." + str(m.shore->max) +
                     " is outside A20..A99, where qi_shore_a is used");
  const PropertyRange qi = qi_modulus_range(m.shore->min, m.shore->max);
  double lo = qi.min, hi = qi.max;
  // The sheet's own secant at break disagrees with Qi by 0.7-2.7x on some grades (docs/materials.md):
  // the range covers both; the nominal is its log-midpoint, as everywhere.
  const auto secant = secant_modulus_at_break(m);
  const bool widened = secant && (secant->min < lo || secant->max > hi);
  if (widened) lo = std::min(lo, secant->min), hi = std::max(hi, secant->max);
  const bool given = m.modulus_pa->min > 0 || m.modulus_pa->max > 0;
  if (given && (std::abs(m.modulus_pa->min - lo) > 0.01 * lo || std::abs(m.modulus_pa->max - hi) > 0.01 * hi))
    throw InputError(field + ": " + str(m.modulus_pa->min / 1e6) + ".." + str(m.modulus_pa->max / 1e6) +
                     " MPa does not follow from Shore A " + str(m.shore->min) + ".." + str(m.shore->max) +
                     " (expected " + str(lo / 1e6) + ".." + str(hi / 1e6) + " MPa by qi_shore_a" +
                     (widened ? " and the secant at break)" : ")"));
  m.modulus_pa->min = lo;
  m.modulus_pa->max = hi;
}

void read_properties(JsonObjectReader& named, Material& m) {
  if (const nlohmann::json* e = named.child("youngs_modulus_mpa"))
    m.modulus_pa = read_range(*e, named.field("youngs_modulus_mpa"), 1e6);
  read_shore(named, m);
  if (const nlohmann::json* d = named.child("density_g_cm3"))
    m.density_kg_m3 = read_range(*d, named.field("density_g_cm3"), 1000.0);
  if (const nlohmann::json* v = named.child("poisson_ratio"))
    m.poisson_ratio = read_value(*v, named.field("poisson_ratio"), 0.0, 0.5);
  if (const nlohmann::json* v = named.child("loss_factor"))
    m.loss_factor = read_value(*v, named.field("loss_factor"), 0.0, 2.0);
  for (auto [key, out, scale] : {std::tuple{"tensile_strength_mpa", &m.tensile_strength_pa, 1e6},
                                 {"elongation_percent", &m.elongation_at_break, 0.01},
                                 {"flexural_modulus_mpa", &m.flexural_modulus_pa, 1e6}})
    if (const nlohmann::json* v = named.child(key)) *out = read_range(*v, named.field(key), scale);
  check_derived(named, m);
  if (m.printable_alone && !m.modulus_pa)
    throw InputError(named.field("youngs_modulus_mpa") +
                     ": missing (expected a range for a printable material)");
}

Material read_material(const nlohmann::json& object, const std::string& path) {
  JsonObjectReader r(object, path);
  Material m;
  if (!r.string("code", m.code) || m.code.empty()) throw InputError(r.field("code") + ": missing");
  JsonObjectReader named(object, path + " (" + m.code + ")");  // the same object, errors naming the code
  named.string("code", m.code);
  if (!named.string("name", m.name) || m.name.empty()) throw InputError(named.field("name") + ": missing");
  named.string("family", m.family);
  if (const nlohmann::json* aliases = named.child("aliases")) {
    if (!aliases->is_array() ||
        !std::all_of(aliases->begin(), aliases->end(), [](auto& a) { return a.is_string(); }))
      throw InputError(named.field("aliases") + ": is not an array of codes");
    for (const auto& a : *aliases) m.aliases.push_back(a.get<std::string>());
  }
  named.string("generation", m.generation);
  if (m.generation != "tango" && m.generation != "agilus30" && m.generation != "any")
    throw InputError(named.field("generation") + ": '" + m.generation +
                     "' is not known (expected tango, agilus30 or any)");
  std::string kind;
  named.string("kind", kind);
  if (kind != "base" && kind != "digital")
    throw InputError(named.field("kind") + ": '" + kind + "' is not known (expected base or digital)");
  m.digital = kind == "digital";
  named.boolean("printable_alone", m.printable_alone);
  read_bases(named, m);
  read_properties(named, m);
  named.string("note", m.note);
  std::string colour;
  if (named.string("display_color", colour))
    m.display_rgb = parse_colour(colour, named.field("display_color"));
  named.reject_unknown_keys();
  return m;
}

PrinterProfile read_printer(const nlohmann::json& document, const std::string& source) {
  JsonObjectReader r(document, source);
  PrinterProfile p;
  std::string format;
  r.string("format", format);
  if (format != "finforge-printer-1")
    throw InputError(r.field("format") + ": '" + format + "' is not known (expected finforge-printer-1)");
  r.string("name", p.name);
  r.string("generation", p.generation);
  if (p.generation != "tango" && p.generation != "agilus30")
    throw InputError(r.field("generation") + ": '" + p.generation +
                     "' is not known (expected tango or agilus30: the rubber-like resins the printer loads)");
  auto value_of = [&](const std::string& key, std::initializer_list<std::pair<const char*, double*>> fields,
                      double scale) {
    const nlohmann::json* child = r.child(key);
    if (child == nullptr) throw InputError(r.field(key) + ": missing");
    JsonObjectReader c(*child, r.field(key));
    for (const auto& [name, out] : fields) {
      if (!c.number(name, *out, scale)) throw InputError(c.field(name) + ": missing (expected a number)");
    }
    std::string text;
    if (!c.string("provenance", text)) throw InputError(c.field("provenance") + ": missing");
    parse_provenance(text, c.field("provenance"));
    c.string("source", text);
    c.reject_unknown_keys();
  };
  value_of("tray_mm", {{"x", &p.tray_x_m}, {"y", &p.tray_y_m}, {"z", &p.tray_z_m}}, 1e-3);
  value_of("layer_thickness_um",
           {{"high_quality", &p.layer_high_quality_m}, {"digital_material", &p.layer_digital_material_m}},
           1e-6);
  value_of("min_feature_mm", {{"value", &p.min_feature_m}}, 1e-3);
  value_of("thickness_error_mm", {{"min", &p.thickness_error_min_m}, {"max", &p.thickness_error_max_m}},
           1e-3);
  value_of("max_thickness_to_height", {{"value", &p.max_thickness_to_height}}, 1.0);
  double loaded = 2;
  value_of("model_materials_loaded", {{"value", &loaded}}, 1.0);
  p.model_materials_loaded = static_cast<int>(loaded);
  if ((p.voxel_print = r.child("voxel_um") != nullptr)) {  // a J-series printer: GrabCAD Voxel Print
    value_of("voxel_um", {{"x", &p.voxel_x_m}, {"y", &p.voxel_y_m}, {"layer", &p.voxel_layer_m}}, 1e-6);
    if (!(p.voxel_x_m > 0 && p.voxel_y_m > 0 && p.voxel_layer_m > 0))
      throw InputError(source + ".voxel_um: not positive (expected the voxel's size in um)");
  }
  r.string("default_tab_material", p.default_tab_material);
  if (const nlohmann::json* list = r.child("loaded_resins")) {  // checked against the materials later
    if (!list->is_array() || !std::all_of(list->begin(), list->end(), [](auto& c) { return c.is_string(); }))
      throw InputError(r.field("loaded_resins") + ": is not an array of base-resin codes");
    for (const auto& c : *list) p.loaded_resins.push_back(c.get<std::string>());
  }
  r.reject_unknown_keys();
  for (const auto& [name, v] : {std::pair{"tray_mm", p.tray_x_m * p.tray_y_m * p.tray_z_m},
                                {"layer_thickness_um", p.layer_high_quality_m * p.layer_digital_material_m},
                                {"min_feature_mm.value", p.min_feature_m},
                                {"max_thickness_to_height.value", p.max_thickness_to_height}})
    if (!(v > 0)) throw InputError(source + "." + name + ": not positive (expected > 0)");
  if (!(p.thickness_error_min_m <= 0 && p.thickness_error_max_m >= 0))
    throw InputError(source + ".thickness_error_mm: min must be <= 0 <= max");
  if (loaded < 1 || loaded != std::floor(loaded))
    throw InputError(source + ".model_materials_loaded.value: " + str(loaded) +
                     " (expected a whole number >= 1)");
  return p;
}

}  // namespace

const char* provenance_name(Provenance provenance) {
  switch (provenance) {
    case Provenance::kPublished:
      return "published";
    case Provenance::kMeasured:
      return "measured";
    case Provenance::kDerived:
      return "derived";
    case Provenance::kEstimated:
      return "estimated";
  }
  return "?";
}

std::vector<std::vector<std::string>> Material::resin_slots() const {
  if (!digital) return {{code}};
  std::vector<std::vector<std::string>> slots;
  for (const auto& b : bases) slots.push_back(b.codes);
  return slots;
}

std::vector<std::string> resins_needed(const std::vector<const Material*>& materials) {
  std::vector<std::vector<std::string>> slots;
  for (const Material* m : materials)
    for (auto& slot : m->resin_slots()) slots.push_back(std::move(slot));
  // Every choice of one resin per slot, first alternatives first; a plate has a handful of slots.
  std::vector<std::size_t> choice(slots.size(), 0);
  std::set<std::string> best;
  bool have_best = false;
  for (long tries = 0; tries < 100000; ++tries) {
    std::set<std::string> used;
    for (std::size_t i = 0; i < slots.size(); ++i) used.insert(slots[i][choice[i]]);
    if (!have_best || used.size() < best.size()) best = used, have_best = true;
    std::size_t i = slots.size();
    while (i > 0 && ++choice[i - 1] == slots[i - 1].size()) choice[--i] = 0;
    if (i == 0) break;
  }
  return {best.begin(), best.end()};
}

double Material::nominal_modulus_pa() const {
  const PropertyRange* e = bending_modulus();
  return e ? std::sqrt(e->min * e->max) : 0.0;
}

double Material::nominal_density_kg_m3() const {
  return density_kg_m3 ? 0.5 * (density_kg_m3->min + density_kg_m3->max) : 1170.0;
}

MaterialDatabase::MaterialDatabase(std::vector<Material> materials, PrinterProfile printer)
    : materials_(std::move(materials)), printer_(std::move(printer)) {}

const Material* MaterialDatabase::find(const std::string& code) const {
  for (const auto& m : materials_)
    if (m.code == code) return &m;
  for (const auto& m : materials_)
    if (std::find(m.aliases.begin(), m.aliases.end(), code) != m.aliases.end()) return &m;
  return nullptr;
}

const Material& MaterialDatabase::at(const std::string& code, const std::string& field) const {
  if (const Material* m = find(code)) return *m;
  std::string known;
  for (const Material* m : printable()) known += (known.empty() ? "" : ", ") + m->code;
  // The printer is named: a J-series resin asked of the Connex profile is a missing --printer.
  throw InputError(field + ": '" + clip_for_message(code) +
                   "' is not in the materials database (expected one of " + known + ": what the " +
                   (printer_.name.empty() ? "printer" : printer_.name) +
                   " prints; another printer's resins need its profile, --printer FILE)");
}

std::vector<const Material*> MaterialDatabase::printable() const {
  std::vector<const Material*> out;
  for (const auto& m : materials_)
    if (m.printable_alone && m.modulus_pa && jettable(m)) out.push_back(&m);
  std::stable_sort(out.begin(), out.end(), [](const Material* a, const Material* b) {
    if (a->nominal_modulus_pa() != b->nominal_modulus_pa())
      return a->nominal_modulus_pa() < b->nominal_modulus_pa();
    return a->code < b->code;
  });
  return out;
}

MaterialDatabase material_database_from_json(const nlohmann::json& materials,
                                             const std::string& materials_source,
                                             const nlohmann::json& printer,
                                             const std::string& printer_source) {
  JsonObjectReader r(materials, materials_source);
  std::string format, description;
  r.string("format", format);
  if (format != "finforge-materials-2")
    throw InputError(r.field("format") + ": '" + format + "' is not known (expected finforge-materials-2)");
  r.string("description", description);
  const nlohmann::json* list = r.child("materials");
  if (list == nullptr || !list->is_array() || list->empty())
    throw InputError(r.field("materials") + ": missing or empty (expected an array of materials)");
  r.reject_unknown_keys();
  PrinterProfile profile = read_printer(printer, printer_source);
  // Every entry is read and checked; only those of the printer's resin generation are kept.
  std::vector<Material> out;
  std::set<std::string> codes;       // of every generation: what a base may name
  std::set<std::string> kept_codes;  // codes and aliases of the kept entries: unique
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::string field = r.field("materials[" + std::to_string(i) + "]");
    Material m = read_material((*list)[i], field);
    codes.insert(m.code);
    if (m.generation != "any" && m.generation != profile.generation) continue;
    std::vector<std::string> names{m.code};
    names.insert(names.end(), m.aliases.begin(), m.aliases.end());
    for (const std::string& c : names)
      if (!kept_codes.insert(c).second)
        throw InputError(field + ".code: '" + c + "' appears twice in generation " + profile.generation);
    out.push_back(std::move(m));
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t b = 0; b < out[i].bases.size(); ++b)
      for (const std::string& code : out[i].bases[b].codes) {
        const std::string field = r.field("materials (" + out[i].code + ").bases[" + std::to_string(b) + "]");
        if (codes.count(code) == 0) throw InputError(field + ": '" + code + "' is not in the database");
        if (code == out[i].code) throw InputError(field + ": '" + code + "' is the material itself");
      }
  const std::vector<std::string> loaded = profile.loaded_resins;
  MaterialDatabase db(std::move(out), std::move(profile));
  db.at(db.printer().default_tab_material, printer_source + ".default_tab_material");
  db.set_documents({{"materials", materials}, {"printer", printer}});
  // The printer file's state is a default: with a materials file that lacks its resins (a lab's own
  // catalogue) it is not applied, and --resins says the state in that catalogue's codes.
  const bool known = std::all_of(loaded.begin(), loaded.end(), [&](const auto& c) { return db.find(c); });
  if (!loaded.empty() && known) return db.with_loaded_resins(loaded, printer_source + ".loaded_resins", true);
  return db;
}

MaterialDatabase read_material_database(const std::string& materials_path, const std::string& printer_path) {
  const nlohmann::json materials =
      materials_path.empty() ? parse_json_text(kEmbeddedMaterialsJson, "polyjet_materials.json (embedded)")
                             : read_json_file(materials_path);
  const nlohmann::json printer =
      printer_path.empty() ? parse_json_text(kEmbeddedPrinterJson, "connex350_printer.json (embedded)")
                           : read_json_file(printer_path);
  return material_database_from_json(materials, materials_path.empty() ? "materials" : materials_path,
                                     printer, printer_path.empty() ? "printer" : printer_path);
}

const MaterialDatabase& default_material_database() {
  static const MaterialDatabase db = read_material_database();
  return db;
}

std::shared_ptr<const MaterialDatabase> shared_default_material_database() {
  // Not owned: the embedded database lives as long as the program.
  return std::shared_ptr<const MaterialDatabase>(std::shared_ptr<const MaterialDatabase>{},
                                                 &default_material_database());
}

MaterialDatabase material_database_from_documents(const nlohmann::json& documents,
                                                  const std::string& source) {
  if (!documents.is_object() || !documents.contains("materials") || !documents.contains("printer"))
    throw InputError(source +
                     ": is not a materials database (expected {\"materials\": ..., \"printer\": ...})");
  return material_database_from_json(documents.at("materials"), source + ": materials",
                                     documents.at("printer"), source + ": printer");
}

nlohmann::json material_to_json(const Material& m) {
  auto range = [](const PropertyRange& r, double scale) {
    nlohmann::json j{{"min", r.min / scale},
                     {"max", r.max / scale},
                     {"provenance", provenance_name(r.provenance)},
                     {"source", r.source}};
    if (!r.formula.empty()) j["formula"] = r.formula;
    if (!r.status.empty()) j["status"] = r.status;
    return j;
  };
  auto value = [](const PropertyValue& v) {
    return nlohmann::json{
        {"value", v.value}, {"provenance", provenance_name(v.provenance)}, {"source", v.source}};
  };
  nlohmann::json j{{"code", m.code},
                   {"name", m.name},
                   {"family", m.family},
                   {"kind", m.digital ? "digital" : "base"},
                   {"generation", m.generation}};
  if (!m.aliases.empty()) j["aliases"] = m.aliases;
  j["printable_alone"] = m.printable_alone;
  if (m.digital) {
    j["bases"] = nlohmann::json::array();
    for (const auto& b : m.bases) j["bases"].push_back({{"codes", b.codes}, {"role", b.role}});
  }
  if (m.poisson_ratio) j["poisson_ratio"] = value(*m.poisson_ratio);
  if (m.loss_factor) j["loss_factor"] = value(*m.loss_factor);
  if (!m.note.empty()) j["note"] = m.note;
  if (m.modulus_pa) {
    j["youngs_modulus_mpa"] = range(*m.modulus_pa, 1e6);
    j["nominal_modulus_mpa"] = m.nominal_modulus_pa() / 1e6;
    j["bending_modulus"] = m.bends_with_flexural_modulus() ? "flexural" : "youngs";
  }
  if (m.shore) {
    j["shore"] = range(*m.shore, 1.0);
    j["shore"]["scale"] = std::string(1, m.shore_scale);
  }
  if (m.density_kg_m3) j["density_g_cm3"] = range(*m.density_kg_m3, 1000.0);
  if (m.tensile_strength_pa) j["tensile_strength_mpa"] = range(*m.tensile_strength_pa, 1e6);
  if (m.elongation_at_break) j["elongation_percent"] = range(*m.elongation_at_break, 0.01);
  if (m.flexural_modulus_pa) j["flexural_modulus_mpa"] = range(*m.flexural_modulus_pa, 1e6);
  return j;
}

}  // namespace finforge
