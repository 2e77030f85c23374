#include "export/fin_export.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "export/mesh_files.h"
#include "sim/design_io.h"
#include "sim/fin_shape.h"

namespace finforge {
namespace {

std::string mm(double m, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << m * 1e3 << " mm";
  return s.str();
}

// A fin whose material, span or thickness varies along the chord: one body per band, lofted.
bool graded(const FinDesign& d) {
  return !is_uniform(d.fin);
}

// A printable material for `field`: in the database and printable on its own.
const Material& printable_material(const MaterialDatabase& db, const std::string& code,
                                   const std::string& field, const std::string& hint) {
  if (code.empty()) throw InputError(field + ": '' names no material (expected a database code" + hint + ")");
  const Material& m = db.at(code, field);
  if (!m.printable_alone)
    throw InputError(field + ": '" + m.code + "' does not print on its own (expected a fin material)");
  db.check_jettable(m, field);  // never a part the loaded printer cannot make
  return m;
}

// What the solids are built from: a uniform fin however written is the plain rectangle.
FinDesign solid_design(const FinDesign& d) {
  if (!is_shaped(d.fin) || graded(d)) return d;
  FinDesign plain = d;
  plain.fin = uniform_equivalent(d.fin);
  return plain;
}

double thinnest(const FinDef& fin) {
  return std::min(thickness_at(fin, 0.0), thickness_at(fin, 1.0));
}

double footprint_x(const FinDesign& d, const ExportOptions& o) {
  return d.fin.length_m + (o.tab.enabled ? o.tab.length_m : 0.0);
}

double body_height(const FinDesign& d, const ExportOptions& o) {
  const double thickest = std::max(thickness_at(d.fin, 0.0), thickness_at(d.fin, 1.0));
  return o.tab.enabled ? std::max(o.tab.thickness_m, thickest) : thickest;
}

std::string describe(const std::string& name, const std::string& material, const TriangleMesh& mesh) {
  const auto b = mesh_bounds(mesh);
  std::ostringstream s;
  s.precision(4);
  s << name << ": " << (material.empty() ? "no material" : material) << ", " << mesh_volume(mesh) * 1e9
    << " mm^3, " << (b[3] - b[0]) * 1e3 << " x " << (b[4] - b[1]) * 1e3 << " x " << (b[5] - b[2]) * 1e3
    << " mm, " << mesh.triangles.size() << " triangles";
  return s.str();
}

// Applies the --force rule: violations are errors, or warnings when forced.
void enforce(const std::vector<std::string>& problems, bool force, const std::string& fin,
             std::vector<std::string>& warnings) {
  for (const auto& p : problems) {
    if (!force) throw InputError(fin + p + " (use --force to export anyway)");
    warnings.push_back(fin + p + " (forced)");
  }
}

const Material& blade_material(const FinDesign& d, const MaterialDatabase& db, const std::string& fin) {
  return *blade_materials(db, d, fin).front();
}

std::string joined(const std::vector<std::string>& codes, const char* separator) {
  std::string out;
  for (const auto& c : codes) out += (out.empty() ? "" : separator) + c;
  return out;
}

// The materials fin i of a plate is printed in: its blade and (with a tab) the tab's.
std::vector<const Material*> fin_materials(const FinDesign& d, const Material& tab, bool with_tab,
                                           const MaterialDatabase& db) {
  std::vector<const Material*> out = blade_materials(db, d);
  if (with_tab) out.push_back(&tab);
  return out;
}

// The two-resins rule (a Connex350 jets 2 model materials at once): an error naming the resins the plate
// needs and a split into jobs that each fit.
void check_resins(const std::vector<FinDesign>& designs, const Material& tab, const ExportOptions& o,
                  const MaterialDatabase& db) {
  std::vector<const Material*> all;
  for (const auto& d : designs)
    for (const Material* m : fin_materials(d, tab, o.tab.enabled, db)) all.push_back(m);
  const std::vector<std::string> needed = resins_needed(all);
  const int loaded = db.printer().model_materials_loaded;
  if (static_cast<int>(needed.size()) <= loaded) return;
  for (std::size_t i = 0; i < designs.size(); ++i) {
    const auto alone = resins_needed(fin_materials(designs[i], tab, o.tab.enabled, db));
    if (static_cast<int>(alone.size()) > loaded)
      throw InputError((designs.size() > 1 ? "design " + std::to_string(i + 1) + ": " : std::string()) +
                       "--tab-material: " + tab.code + " with the blade's " + designs[i].fin.material.code +
                       " needs " + std::to_string(alone.size()) + " resins (" + joined(alone, ", ") +
                       "); a " + db.printer().name + " loads " + std::to_string(loaded) +
                       " (expected a tab in one of the blade's own resins)");
  }
  std::string split;
  const auto jobs = split_into_jobs(designs, o, db);
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    std::vector<const Material*> job_materials;
    std::string fins;
    for (const std::size_t i : jobs[j]) {
      fins += (fins.empty() ? "" : ", ") + std::to_string(i + 1);
      for (const Material* m : fin_materials(designs[i], tab, o.tab.enabled, db)) job_materials.push_back(m);
    }
    split += (split.empty() ? "" : "; ") + std::string("job ") + std::to_string(j + 1) + ": fin" +
             (jobs[j].size() > 1 ? "s " : " ") + fins + " (" + joined(resins_needed(job_materials), " + ") +
             ")";
  }
  throw InputError("plate: needs " + std::to_string(needed.size()) + " resins (" + joined(needed, ", ") +
                   "); a " + db.printer().name + " loads " + std::to_string(loaded) +
                   " at once (expected a plate per job: " + split + ")");
}

}  // namespace

std::array<double, 3> stiffness_colour(double modulus_pa) {
  const double t = std::clamp((std::log10(modulus_pa) - 5.0) / (std::log10(3e9) - 5.0), 0.0, 1.0);
  return {0.99 - 0.90 * t, 0.93 - 0.70 * t, 0.60 - 0.10 * t};
}

std::vector<std::string> printability_problems(const FinDesign& d, const ExportOptions& o,
                                               const PrinterProfile& p) {
  std::vector<std::string> out;
  if (thinnest(d.fin) < p.min_feature_m)
    out.push_back(
        std::string(thinnest(d.fin) < d.fin.thickness_m ? "fin.tip_thickness_mm: " : "fin.thickness_mm: ") +
        mm(thinnest(d.fin)) + " is thinner than the printer's minimum feature " + mm(p.min_feature_m));
  if (o.tab.enabled && o.tab.thickness_m < p.min_feature_m)
    out.push_back("--tab-thickness: " + mm(o.tab.thickness_m) +
                  " is thinner than the printer's minimum feature " + mm(p.min_feature_m));
  if (body_height(d, o) > p.tray_z_m)
    out.push_back("--tab-thickness: " + mm(body_height(d, o)) +
                  " is taller than the printer's build height " + mm(p.tray_z_m));
  const double usable_x = p.tray_x_m - 2 * o.tray_margin_m, usable_y = p.tray_y_m - 2 * o.tray_margin_m;
  const double long_side = std::max(footprint_x(d, o), max_span(d.fin));
  const double short_side = std::min(footprint_x(d, o), max_span(d.fin));
  if (long_side > std::max(usable_x, usable_y) || short_side > std::min(usable_x, usable_y))
    out.push_back("fin.length_cm: the fin's " + mm(footprint_x(d, o), 4) + " x " + mm(max_span(d.fin), 4) +
                  " footprint is larger than the tray's " + mm(usable_x, 4) + " x " + mm(usable_y, 4));
  return out;
}

std::vector<PlateSlot> lay_out_plate(const std::vector<FinDesign>& designs, const ExportOptions& o,
                                     const PrinterProfile& p) {
  std::vector<PlateSlot> slots;
  const double x_end = p.tray_x_m - o.tray_margin_m, y_end = p.tray_y_m - o.tray_margin_m;
  double column_x = o.tray_margin_m, column_width = 0.0, y = o.tray_margin_m;
  for (const FinDesign& d : designs) {
    const double w = footprint_x(d, o), h = max_span(d.fin);
    if (y + h > y_end + 1e-12 && y > o.tray_margin_m) {  // next column
      column_x += column_width + o.spacing_m;
      column_width = 0.0;
      y = o.tray_margin_m;
    }
    if (column_x + w > x_end + 1e-12 || y + h > y_end + 1e-12) {
      throw InputError("designs: " + std::to_string(designs.size()) + " fins do not fit the " +
                       mm(p.tray_x_m, 4) + " x " + mm(p.tray_y_m, 4) + " tray; " +
                       std::to_string(slots.size()) + " fit (expected at most that many in one plate)");
    }
    slots.push_back({column_x, y});
    column_width = std::max(column_width, w);
    y += h + o.spacing_m;
  }
  return slots;
}

namespace {

TriangleMesh appended(TriangleMesh a, const TriangleMesh& b) {
  const auto offset = static_cast<std::uint32_t>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return a;
}

// The name of fin i on a plate: its blind code or design name when given, else "fin1", "fin2", ...
std::string object_name(const ExportOptions& o, std::size_t i) {
  return i < o.object_names.size() ? o.object_names[i] : "fin" + std::to_string(i + 1);
}

// "out/fin.stl" -> "out/fin": the per-material files are named after it.
std::string stl_stem(const std::string& path) {
  return path.size() > 4 && path.substr(path.size() - 4) == ".stl" ? path.substr(0, path.size() - 4) : path;
}

// One body on the tray, the fin it belongs to, and the colour a slicer shows it in.
struct PlacedBody {
  std::string fin;
  bool tab = false;
  PrintBody body;
  std::array<double, 3> colour{};
};

// Every fin's materials and printability, and the plate's resins, before anything is written.
void check_plate(const std::vector<FinDesign>& designs, const ExportOptions& o, const MaterialDatabase& db,
                 ExportSummary& summary) {
  if (designs.empty()) throw InputError("designs: none given (expected at least one design file)");
  const Material& tab = tab_material(db, o);
  for (std::size_t i = 0; i < designs.size(); ++i) {
    const std::string fin = designs.size() > 1 ? "design " + std::to_string(i + 1) + ": " : "";
    blade_material(designs[i], db, fin);
    enforce(printability_problems(designs[i], o, db.printer()), o.force, fin, summary.warnings);
  }
  check_resins(designs, tab, o, db);
}

// The plate's bodies where they lie on the tray (fin i at slots[i]): a band each (one part per graded
// fin) or the blade, and the tab. The 3MF and the per-material STLs are both written from these.
std::vector<PlacedBody> plate_bodies(const std::vector<FinDesign>& designs,
                                     const std::vector<PlateSlot>& slots, const ExportOptions& o,
                                     const MaterialDatabase& db) {
  const Material& tab = tab_material(db, o);
  std::vector<PlacedBody> out;
  for (std::size_t i = 0; i < designs.size(); ++i) {
    const FinDesign sd = solid_design(designs[i]);
    const std::string name = object_name(o, i);
    const double dx = slots[i].x_m + (o.tab.enabled ? o.tab.length_m : 0.0), dy = slots[i].y_m;
    if (graded(sd)) {  // one part of several bodies: a band each, and the tab
      const GradedSolids g = build_graded_solids(sd.fin, o.tab);
      for (std::size_t b = 0; b < g.bands.size(); ++b) {
        const Material& m = db.at(g.bands[b].material_code);
        out.push_back(
            {name,
             false,
             {name + " band" + std::to_string(b + 1), translated(g.bands[b].mesh, dx, dy, 0.0), m.code, name},
             stiffness_colour(m.nominal_modulus_pa())});
      }
      if (g.whole.tab)
        out.push_back({name,
                       true,
                       {name + " tab", translated(*g.whole.tab, dx, dy, 0.0), tab.code, name},
                       tab.display_rgb});
      continue;
    }
    const Material& blade = blade_material(sd, db, "");
    const FinSolids solids = build_fin_solids(sd.fin, o.tab);
    out.push_back({name,
                   false,
                   {name + " blade", translated(solids.blade, dx, dy, 0.0), blade.code, ""},
                   blade.display_rgb});
    if (solids.tab)
      out.push_back(
          {name, true, {name + " tab", translated(*solids.tab, dx, dy, 0.0), tab.code, ""}, tab.display_rgb});
  }
  return out;
}

// One STL per fin and material, as Objet Studio and GrabCAD users assign materials per file:
// STEM_<CODE>.stl and STEM_tab_<CODE>.stl, with the fin's name after STEM on a plate. Bands of one
// material that do not touch share a file.
void write_material_stls(const std::vector<PlacedBody>& bodies, const std::string& stem, bool named_by_fin,
                         bool ascii, ExportSummary& summary) {
  std::vector<std::string> order;
  std::map<std::string, TriangleMesh> files;
  std::map<std::string, std::string> material_of;
  for (const PlacedBody& b : bodies) {
    const std::string file =
        stem + (named_by_fin ? "_" + b.fin : "") + (b.tab ? "_tab_" : "_") + b.body.material_name + ".stl";
    if (!files.count(file)) order.push_back(file), material_of[file] = b.body.material_name;
    files[file] = appended(files[file], b.body.mesh);
  }
  for (const std::string& file : order) {
    write_stl(file, files[file], ascii);
    summary.bodies.push_back(describe(file, material_of[file], files[file]));
  }
}

}  // namespace

const Material& tab_material(const MaterialDatabase& db, const ExportOptions& o) {
  if (!o.tab.material_code.empty()) {
    const Material& m = db.at(o.tab.material_code, "--tab-material");
    db.check_jettable(m, "--tab-material");  // an explicit tab is never silently swapped
    return m;
  }
  const Material& preferred = db.at(db.printer().default_tab_material, "default_tab_material");
  if (db.jettable(preferred)) return preferred;
  // The profile's tab resin is not loaded: the stiffest loaded resin that prints on its own.
  const Material* best = nullptr;
  for (const std::string& code : db.printer().loaded_resins) {
    const Material& m = db.at(code, "--resins");
    if (m.printable_alone && m.modulus_pa && (!best || m.nominal_modulus_pa() > best->nominal_modulus_pa()))
      best = &m;
  }
  if (best == nullptr)
    throw InputError("--tab-material: none of the loaded resins (" + db.loaded_text() +
                     ") prints on its own (expected a loaded rigid resin for the tab, or --no-tab)");
  return *best;
}

std::vector<const Material*> blade_materials(const MaterialDatabase& db, const FinDesign& d,
                                             const std::string& fin) {
  std::vector<const Material*> out;
  if (!d.fin.voxel_field.empty())  // no grade of the catalogue is a voxel blend
    throw InputError(fin +
                     "fin.voxel_field: a voxel-graded fin prints as a voxel stack (expected --format voxel, "
                     "or --format 3mf for its discrete levels, alone, on a J-series printer)");
  if (is_graded(d.fin)) {
    for (std::size_t i = 0; i < d.fin.bands.size(); ++i)
      out.push_back(&printable_material(db, d.fin.bands[i].material.code,
                                        fin + "fin.bands[" + std::to_string(i) + "].material",
                                        " for every band"));
    return out;
  }
  out.push_back(&printable_material(db, d.fin.material.code, fin + "fin.material",
                                    ": bind one with `finforge materials apply`"));
  return out;
}

ExportSummary export_stl(const FinDesign& given, const ExportOptions& o, const MaterialDatabase& db,
                         const std::string& path, bool ascii) {
  ExportSummary summary;
  const FinDesign design = solid_design(given);
  const bool has_material = !design.fin.material.code.empty() || graded(design);
  if (has_material) blade_material(design, db, "");
  enforce(printability_problems(design, o, db.printer()), o.force, "", summary.warnings);
  const double dx = o.tab.enabled ? o.tab.length_m : 0.0;
  const TriangleMesh whole =
      translated(graded(design) ? united_solid(build_graded_solids(design.fin, o.tab).whole)
                                : united_solid(build_fin_solids(design.fin, o.tab)),
                 dx, 0.0, 0.0);
  write_stl(path, whole, ascii);
  summary.bodies.push_back(describe("fin", graded(design) ? "all bands" : design.fin.material.code, whole));
  if (!has_material) {
    summary.warnings.push_back(
        "an STL carries no material: assign one to the whole part in the printer's "
        "software, or bind one with `finforge materials apply`");
    return summary;
  }
  // The per-material files share the united solid's frame: the fin's slot at the origin (no tray layout,
  // so a --force'd oversized fin is written as its united file is).
  write_material_stls(plate_bodies({design}, {PlateSlot{}}, o, db), stl_stem(path), false, ascii, summary);
  summary.warnings.push_back(
      "an STL carries no material: " + path +
      " is the whole fin; the per-material files beside it carry each material by name");
  return summary;
}

ExportSummary export_plate_stl(const std::vector<FinDesign>& designs, const ExportOptions& o,
                               const MaterialDatabase& db, const std::string& path, bool ascii) {
  ExportSummary summary;
  check_plate(designs, o, db, summary);
  write_material_stls(plate_bodies(designs, lay_out_plate(designs, o, db.printer()), o, db), stl_stem(path),
                      true, ascii, summary);
  summary.warnings.push_back("an STL carries no material: each file's name gives its fin and material");
  return summary;
}

std::vector<std::vector<std::size_t>> split_into_jobs(const std::vector<FinDesign>& designs,
                                                      const ExportOptions& o, const MaterialDatabase& db) {
  const Material& tab = tab_material(db, o);
  const auto loaded = static_cast<std::size_t>(db.printer().model_materials_loaded);
  // First fit, in design order: each fin joins the first job it fits in without exceeding the resins loaded.
  std::vector<std::vector<std::size_t>> jobs;
  std::vector<std::vector<const Material*>> job_materials;
  for (std::size_t i = 0; i < designs.size(); ++i) {
    const auto mine = fin_materials(designs[i], tab, o.tab.enabled, db);
    std::size_t j = 0;
    for (; j < jobs.size(); ++j) {
      auto together = job_materials[j];
      together.insert(together.end(), mine.begin(), mine.end());
      if (resins_needed(together).size() <= loaded) break;
    }
    if (j == jobs.size()) {
      jobs.emplace_back();
      job_materials.emplace_back();
    }
    jobs[j].push_back(i);
    job_materials[j].insert(job_materials[j].end(), mine.begin(), mine.end());
  }
  return jobs;
}

ExportSummary export_3mf(const std::vector<FinDesign>& designs, const ExportOptions& o,
                         const MaterialDatabase& db, const std::string& path) {
  ExportSummary summary;
  check_plate(designs, o, db, summary);
  PrintJob job;
  std::set<std::string> used;
  for (PlacedBody& b : plate_bodies(designs, lay_out_plate(designs, o, db.printer()), o, db)) {
    if (used.insert(b.body.material_name).second) job.materials.push_back({b.body.material_name, b.colour});
    job.bodies.push_back(std::move(b.body));
  }
  nlohmann::json design_docs = nlohmann::json::array();
  for (std::size_t i = 0; i < designs.size(); ++i) {
    nlohmann::json doc = design_to_json(designs[i]);
    doc["object_prefix"] = object_name(o, i);
    design_docs.push_back(doc);
  }
  for (const PrintBody& b : job.bodies) summary.bodies.push_back(describe(b.name, b.material_name, b.mesh));
  job.metadata["Title"] =
      designs.size() == 1 ? "finforge fin" : "finforge plate of " + std::to_string(designs.size()) + " fins";
  job.metadata["Application"] = std::string("finforge ") + FINFORGE_VERSION;
  job.metadata["Description"] = design_docs.dump();
  write_3mf(path, job);
  return summary;
}

}  // namespace finforge
