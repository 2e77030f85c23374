#include "pipeline/pipeline_voxel.h"

#include <ostream>

#include "core/json_reader.h"
#include "core/svg_plot.h"
#include "pipeline/number_text.h"
#include "sim/design_io.h"
#include "sim/simulation.h"

namespace finforge {
namespace fs = std::filesystem;

namespace {

nlohmann::json field_rows(const VoxelField& field) {
  nlohmann::json rows = nlohmann::json::array();
  for (const FieldPoint& q : field.points)
    rows.push_back({{"chord_fraction", q.chord_fraction},
                    {"rigid_fraction", q.rigid_fraction},
                    {"modulus_mpa", blend_material(field, q.rigid_fraction).youngs_modulus_pa / 1e6}});
  return rows;
}

// The fastest fin the embedded Connex350 prints (as its file loads it) of the voxel fin's planform and
// gait: each grade at its fastest printable thickness, nominal moduli, mean speed from rest.
nlohmann::json connex_comparison(const PipelineDef& p, const FinDesign& best, const BatchProgress* progress) {
  const MaterialDatabase connex = on_the_embedded_connex(*p.database);
  FinDesign uniform = best;
  uniform.fin.voxel_field = VoxelField{};
  const VoxelField& f = best.fin.voxel_field;
  MatchReport report = rank_materials(connex, blend_material(f, rigid_fraction_at(f, 0.5)).youngs_modulus_pa);
  MatchOptions o;
  o.fastest = true;
  o.threads = p.threads;
  o.progress = progress;
  predict_matches(connex, uniform, o, report);
  const MaterialMatch& m = report.matches.front();
  return {{"printer", connex.printer().name},
          {"loaded", connex.loaded_text()},
          {"code", m.material->code},
          {"name", m.material->name},
          {"thickness_mm", m.printed_thickness_m * 1e3},
          {"speed_cm_s", m.predicted ? m.predicted->nominal_cm_s : 0.0}};
}

}  // namespace

void record_voxel_field(const PipelineDef& p, const FinDesign& best, const fs::path& dir,
                        const BatchProgress* progress) {
  const VoxelField& f = best.fin.voxel_field;
  check_voxel_printer(p.database->printer(), "database.printer_file");  // before minutes of comparison
  check_voxel_resins(best, *p.database);
  const SimulationResult run = simulate(make_model(best));
  nlohmann::json j = {{"voxel", true},
                      {"chosen", "voxel"},
                      {"resins", {f.soft.code, f.rigid.code}},
                      {"field", field_rows(f)},
                      {"thickness_mm", best.fin.thickness_m * 1e3},
                      {"speed_cm_s", run.valid ? run.mean_speed_m_s * 100.0 : 0.0},
                      {"connex", connex_comparison(p, best, progress)},
                      {"matches", nlohmann::json::array()}};
  FinDesign printable = best;
  printable.description = "Evolved voxel-graded fin, printed as evolved: " + f.soft.code + " and " +
                          f.rigid.code + " voxels at the rigid fraction the genome chose along the chord.";
  fs::create_directories(dir / "match");
  write_file_atomically((dir / "match" / "matches.json").string(), j.dump(2) + "\n");
  write_design_file((dir / "match" / "printable_design.json").string(), printable);
}

VoxelPart export_voxel_blade(const PipelineDef& p, const FinDesign& printable, const fs::path& dir) {
  TabDef tab = p.export_options.tab;
  tab.material_code = printable.fin.voxel_field.rigid.code;  // the stack prints its tab in the rigid resin
  const VoxelPart part = export_voxel_part(printable, *p.database, tab, (dir / "export" / "voxel").string(),
                                           "database.printer_file");
  fs::copy_file(dir / "export" / "voxel" / "levels.3mf", dir / "export" / "fin.3mf",
                fs::copy_options::overwrite_existing);
  const nlohmann::json j = {
      {"layers", part.stack.layers},         {"width_px", part.stack.width_px},
      {"height_px", part.stack.height_px},   {"max_fraction_error", part.stack.max_fraction_error},
      {"designed_cm_s", part.designed_cm_s}, {"printed_cm_s", part.printed_cm_s},
      {"levelled_cm_s", part.levelled_cm_s}, {"level_bands", part.level_bands},
      {"level_step", part.level_step}};
  write_file_atomically((dir / "export" / "voxel_readback.json").string(), j.dump(2) + "\n");
  return part;
}

// A voxel fin's EI(s): the blend's modulus at each chord position's rigid fraction.
std::string voxel_stiffness_profile_svg(const FinDef& fin) {
  PlotSeries line{
      "blend of " + fin.voxel_field.soft.code + " and " + fin.voxel_field.rigid.code, {}, {}, {}, "#1f77b4"};
  for (int k = 0; k <= 80; ++k) {
    const double s = k / 80.0, h = thickness_at(fin, s);
    const double e = plate_modulus(blend_material(fin.voxel_field, rigid_fraction_at(fin.voxel_field, s)));
    line.x.push_back(s * fin.length_m * 100.0);
    line.y.push_back(e * span_at(fin, s) * h * h * h / 12.0);
  }
  PlotSpec spec;
  spec.title = "Bending stiffness EI(s) along the chord, voxel-graded";
  spec.x_label = "chord position from the servo, cm";
  spec.y_label = "bending stiffness EI, N m^2";
  spec.log_y = true;  // a blend spans decades between its resins
  spec.series = {line};
  return render_svg(spec);
}

void write_voxel_section(std::ostream& o, const nlohmann::json& m, const nlohmann::json& readback,
                         const std::string& stiffness_html) {
  const auto num = [](double v, int digits = 4) { return number_text(v, digits); };
  const std::string soft = m["resins"][0].get<std::string>(), rigid = m["resins"][1].get<std::string>();
  o << "<h2>3. Materials: the evolved voxel field</h2>\n<p>The genome chose the share of "
    << xml_escape(rigid) << " voxels in " << xml_escape(soft)
    << " along the chord (linear between the control points), so there "
    << "is nothing to match: the fin prints as one GrabCAD Voxel Print job, "
    << num(m["thickness_mm"].get<double>(), 3) << " mm thick.</p>\n<table><tr><th>chord fraction</th>"
    << "<th>rigid fraction</th><th>blend modulus, MPa</th></tr>\n";
  for (const auto& q : m["field"])
    o << "<tr><td>" << num(q["chord_fraction"].get<double>(), 3) << "</td><td>"
      << num(q["rigid_fraction"].get<double>(), 3) << "</td><td>" << num(q["modulus_mpa"].get<double>(), 3)
      << "</td></tr>\n";
  o << "</table>\n" << stiffness_html << '\n';
  const nlohmann::json& c = m["connex"];
  const double voxel = m["speed_cm_s"].get<double>(), plain = c["speed_cm_s"].get<double>();
  o << "<p>Against a Connex: the voxel-graded fin is predicted to swim <b>" << num(voxel)
    << " cm/s</b>; the fastest fin of the same planform and gait on a " << xml_escape(c["printer"])
    << " loaded with " << xml_escape(c["loaded"]) << ", " << xml_escape(c["code"]) << " ("
    << xml_escape(c["name"]) << ") at " << num(c["thickness_mm"].get<double>(), 3) << " mm, <b>" << num(plain)
    << " cm/s</b>";
  if (plain > 0)
    o << " (the voxel fin " << (voxel >= plain ? "+" : "") << num(100 * (voxel / plain - 1), 3) << " %)";
  o << ". Both are mean speeds from rest on the evolution's chain at nominal moduli; the blend's own "
       "uncertainty, chiefly its percolation threshold, can be wider than such a gap: `finforge simulate "
       "match/printable_design.json --interval` gives its range (docs/voxel-fins.md).</p>\n";
  if (readback.is_null()) return;
  const double designed = readback["designed_cm_s"].get<double>();
  o << "<p>The stack (export/voxel/): " << readback["layers"] << " layers of " << readback["width_px"]
    << " x " << readback["height_px"] << " px. Read back, its rigid fraction is within "
    << num(100 * readback["max_fraction_error"].get<double>(), 2)
    << " % of the target in every chord bin, and the fin as printed swims "
    << num(readback["printed_cm_s"].get<double>()) << " cm/s against the design's " << num(designed)
    << "; as " << readback["level_bands"] << " discrete levels (export/fin.3mf) "
    << num(readback["levelled_cm_s"].get<double>()) << " cm/s.</p>\n";
}

FinDesign rigid_stand_in(const MaterialDatabase& db, const FinDesign& voxel_fin) {
  FinDesign d = voxel_fin;
  d.fin.voxel_field = VoxelField{};
  return bind_material(db, d, db.at(voxel_fin.fin.voxel_field.rigid.code, "fin.voxel_field.resins"), false);
}

}  // namespace finforge
