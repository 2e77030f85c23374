#include "pipeline/pipeline_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/json_reader.h"
#include "core/svg_plot.h"
#include "export/mesh_files.h"
#include "pipeline/fin_figures.h"
#include "pipeline/number_text.h"
#include "pipeline/part_viewer.h"
#include "pipeline/pipeline_voxel.h"
#include "sim/design_io.h"
#include "sim/root_strain.h"
#include "sim/simulation.h"
#include "sim/trajectory.h"

namespace finforge {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in)
    throw std::runtime_error("report: " + p.string() + " is missing (an earlier stage did not write it)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string num(double v, int precision = 4) {
  return number_text(v, precision);
}

std::string svg_image(const std::string& svg, const std::string& alt) {
  return "<img alt=\"" + xml_escape(alt) + "\" src=\"data:image/svg+xml;base64," + base64(svg) + "\">";
}

std::string design_rows(const FinDesign& d) {
  std::ostringstream o;
  const VoxelField& field = d.fin.voxel_field;
  if (!d.fin.span_profile.empty() || d.fin.tip_thickness_m > 0 || d.fin.bands.size() > 1 || !field.empty()) {
    o << "<tr><td>chord, span (root &rarr; tip), thickness (root &rarr; tip)</td><td>"
      << num(d.fin.length_m * 100) << " cm, " << num(span_at(d.fin, 0.0) * 100) << " &rarr; "
      << num(span_at(d.fin, 1.0) * 100) << " cm, " << num(thickness_at(d.fin, 0.0) * 1e3) << " &rarr; "
      << num(thickness_at(d.fin, 1.0) * 1e3) << " mm</td></tr>"
      << "<tr><td>" << (field.empty() ? "bands" : "voxel field (rigid fraction at a chord fraction)")
      << "</td><td>";
    for (const auto& b : d.fin.bands)
      o << xml_escape(b.material.code) << " (" << num(b.material.youngs_modulus_pa / 1e6) << " MPa) to "
        << num(b.end_fraction, 3) << "; ";
    if (!field.empty()) o << xml_escape(field.soft.code + " + " + field.rigid.code) << ": ";
    for (const FieldPoint& q : field.points)
      o << num(q.rigid_fraction, 3) << " at " << num(q.chord_fraction, 3) << " ("
        << num(blend_material(field, q.rigid_fraction).youngs_modulus_pa / 1e6, 3) << " MPa); ";
    o << "</td></tr><tr><td>stiffness K = 1 / &int; ds / EI</td><td>" << num(fin_stiffness(d.fin))
      << " N m</td></tr><tr><td>gait</td><td>" << num(d.gait.frequency_hz) << " Hz, &plusmn;"
      << num(d.gait.amplitude_rad * 180 / 3.141592653589793) << "&deg;</td></tr>";
    return o.str();
  }
  o << "<tr><td>length x height x thickness</td><td>" << num(d.fin.length_m * 100) << " x "
    << num(d.fin.height_m * 100) << " cm x " << num(d.fin.thickness_m * 1e3) << " mm</td></tr>"
    << "<tr><td>Young's modulus</td><td>" << num(d.fin.material.youngs_modulus_pa / 1e6) << " MPa</td></tr>"
    << "<tr><td>stiffness K = E d h<sup>3</sup>/(12 l)</td><td>" << num(fin_stiffness(d.fin))
    << " N m</td></tr>"
    << "<tr><td>material</td><td>" << xml_escape(d.fin.material.code.empty() ? "(none)" : d.fin.material.code)
    << "</td></tr><tr><td>gait</td><td>" << num(d.gait.frequency_hz) << " Hz, &plusmn;"
    << num(d.gait.amplitude_rad * 180 / 3.141592653589793) << "&deg;</td></tr>";
  return o.str();
}

std::string matches_table(const nlohmann::json& matches) {
  std::ostringstream o;
  o << "<table><tr><th>material</th><th>E range (MPa)</th><th>provenance</th><th>contains target</th>"
       "<th>thickness mm (matched / printed)</th><th>predicted speed cm/s (min / nominal / max)</th></tr>\n";
  for (const auto& m : matches["matches"]) {
    const bool chosen = m["code"] == matches["chosen"];
    o << "<tr" << (chosen ? " class=\"chosen\"" : "") << "><td>" << xml_escape(m["code"].get<std::string>())
      << " " << xml_escape(m["name"].get<std::string>()) << (chosen ? " (chosen)" : "") << "</td><td>"
      << num(m["e_min_mpa"].get<double>()) << " &ndash; " << num(m["e_max_mpa"].get<double>()) << "</td><td>"
      << xml_escape(m["provenance"].get<std::string>()) << "</td><td>"
      << (m["contains_target"].get<bool>() ? "yes" : "no") << "</td><td>"
      << num(m.value("matched_thickness_mm", 0.0), 3) << " / " << num(m.value("printed_thickness_mm", 0.0), 3)
      << (m.contains("thickness_warning") ? " &#9888;" : "") << "</td><td>";
    if (m.contains("predicted_speed_cm_s")) {
      const auto& v = m["predicted_speed_cm_s"];
      o << num(v["min"].get<double>(), 3) << " / " << num(v["nominal"].get<double>(), 3) << " / "
        << num(v["max"].get<double>(), 3);
    }
    o << "</td></tr>\n";
  }
  o << "</table>\n";
  return o.str();
}

// A name finforge itself writes: letters, digits, '_', '-', '.' and folders, never a scheme ("javascript:")
// or anything a browser could read as one. Other files in the folder are not linked.
bool finforge_name(const std::string& relative) {
  return !relative.empty() && std::isalnum(static_cast<unsigned char>(relative[0])) &&
         std::all_of(relative.begin(), relative.end(), [](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '/';
         });
}

std::string file_links(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string()[0] != '.' &&
        finforge_name(fs::relative(e.path(), dir).generic_string()))
      files.push_back(fs::relative(e.path(), dir).generic_string());
  std::sort(files.begin(), files.end());
  std::ostringstream o;
  o << "<ul class=\"files\">";
  for (const auto& f : files) o << "<li><a href=\"" << xml_escape(f) << "\">" << xml_escape(f) << "</a></li>";
  o << "<li><a href=\"report.html\">report.html</a></li></ul>\n";
  return o.str();
}

}  // namespace

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out += table[(v >> k) & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

namespace {

// What the earlier stages wrote, read back: the report shows the files, not the in-memory state.
struct StageOutputs {
  nlohmann::json results, matches, plan, voxel_readback;
  FinDesign best, printable, reference;
};

StageOutputs read_stage_outputs(const fs::path& dir, const MaterialCatalogue& db) {
  StageOutputs s;
  s.results = parse_json_text(read_file(dir / "evolve" / "results.json"), "results.json");
  s.best = read_design_file((dir / "evolve" / "best_design.json").string(), &db);
  s.printable = read_design_file((dir / "match" / "printable_design.json").string(), &db);
  s.reference = read_design_file((dir / "export" / "reference_design.json").string(), &db);
  s.matches = parse_json_text(read_file(dir / "match" / "matches.json"), "matches.json");
  s.plan = parse_json_text(read_file(dir / "trials" / "plan.json"), "plan.json");
  if (fs::exists(dir / "export" / "voxel_readback.json"))
    s.voxel_readback =
        parse_json_text(read_file(dir / "export" / "voxel_readback.json"), "voxel_readback.json");
  return s;
}

struct ReportFigures {
  std::string fin_svg, beat_svg;
  std::vector<ColouredMesh> bodies;  // export/fin.3mf read back: the 3D view's and the picture's
  std::string stiffness_svg;         // graded fins: EI(s) along the chord
  SimulationResult run;              // the printable design's simulation the tail-beat frames come from
  double evolved_speed_cm_s = 0.0;   // the evolved design's mean speed, for what printing costs
  std::string root_strain_text;      // the clamp's predicted peak strain beside the root's elongation
};

// "Predicted peak bending strain at the clamp: 0.9 % (... elongation at break 55 .. 65 %)."
std::string root_strain_text(const MaterialDatabase& db, const FinDesign& printable) {
  const RootStrain r = peak_root_strain(printable);
  std::ostringstream o;
  o << "Predicted peak bending strain at the clamp: " << num(100 * r.strain, 3) << " % (the root joint's "
    << num(r.peak_joint_angle_rad * 180 / std::numbers::pi, 3) << "&deg; over one "
    << num(r.segment_length_m * 1e3, 3) << " mm segment, at the plate's surface)";
  const std::string code =
      printable.fin.bands.empty() ? printable.fin.material.code : printable.fin.bands.front().material.code;
  const Material* m = code.empty() ? nullptr : db.find(code);
  if (m && m->elongation_at_break)
    o << "; " << xml_escape(m->code) << " breaks at " << num(100 * m->elongation_at_break->min) << " .. "
      << num(100 * m->elongation_at_break->max) << " % elongation (the data sheet), "
      << (r.strain > 0.25 * m->elongation_at_break->min ? "so the root is at risk over many beats"
                                                        : "so the root has a margin of more than four");
  o << ".";
  return o.str();
}

// EI(s) = E'(s) d(s) h(s)^3 / 12 along the chord, one series per band.
std::string stiffness_profile_svg(const FinDef& fin) {
  static const std::vector<std::string> palette = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                                   "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
  std::vector<PlotSeries> series;
  if (!fin.voxel_field.empty()) return voxel_stiffness_profile_svg(fin);
  const std::vector<FinBand> bands = fin.bands.empty() ? std::vector<FinBand>{band_at(fin, 0.0)} : fin.bands;
  double start = 0.0;
  for (std::size_t b = 0; b < bands.size(); ++b) {
    PlotSeries line{bands[b].material.code.empty() ? "band " + std::to_string(b + 1) : bands[b].material.code,
                    {},
                    {},
                    {},
                    palette[b % palette.size()]};
    for (int k = 0; k <= 40; ++k) {
      const double s = start + (bands[b].end_fraction - start) * k / 40.0, h = thickness_at(fin, s);
      const double e = plate_modulus(bands[b].material);
      line.x.push_back(s * fin.length_m * 100.0);
      line.y.push_back(e * span_at(fin, s) * h * h * h / 12.0);
    }
    series.push_back(line);
    start = bands[b].end_fraction;
  }
  PlotSpec spec;
  spec.title = "Bending stiffness EI(s) along the chord, by band";
  spec.x_label = "chord position from the servo, cm";
  spec.y_label = "bending stiffness EI, N m^2";
  spec.log_y =
      true;  // a soft hinge band is orders of magnitude below a rigid one: a line at 0 on a linear axis
  spec.series = series;
  return render_svg(spec);
}

// The fin drawn from the exported 3MF and its motion over a tail-beat; both also written to DIR/report/.
ReportFigures make_figures(const fs::path& dir, const FinDesign& printable, const FinDesign& evolved) {
  ReportFigures f;
  // The fin as exported: the 3MF read back, each body in its material's display colour.
  const ReadThreeMf fin3mf = read_3mf((dir / "export" / "fin.3mf").string());
  std::vector<ColouredMesh> bodies;
  for (const auto& o : fin3mf.objects)
    bodies.push_back({o.mesh,
                      {o.display_rgba[0] / 255.0, o.display_rgba[1] / 255.0, o.display_rgba[2] / 255.0},
                      o.name + " (" + o.material_name + ")"});
  f.fin_svg = render_mesh_svg(bodies, "The exported fin (export/fin.3mf)");
  f.bodies = bodies;
  // The motion over one tail-beat, from the printable design's simulated trajectory.
  FrameRecorder recorder;
  SimulationOptions options;
  options.observer = &recorder;
  options.sample_interval_s = 0.01;
  f.run = simulate(make_model(printable), options);
  f.beat_svg = render_tail_beat_svg(recorder.frames(), printable, 10,
                                    "Fin motion over the last tail-beat (printable design)");
  const SimulationResult evolved_run = simulate(make_model(evolved));
  f.evolved_speed_cm_s = evolved_run.valid ? evolved_run.mean_speed_m_s * 100.0 : 0.0;
  fs::create_directories(dir / "report");
  if (!printable.fin.bands.empty() || !printable.fin.span_profile.empty() ||
      printable.fin.tip_thickness_m > 0 || !printable.fin.voxel_field.empty()) {
    f.stiffness_svg = stiffness_profile_svg(printable.fin);
    write_file_atomically((dir / "report" / "stiffness_profile.svg").string(), f.stiffness_svg);
  }
  write_file_atomically((dir / "report" / "fin.svg").string(), f.fin_svg);
  write_file_atomically((dir / "report" / "tail_beat.svg").string(), f.beat_svg);
  return f;
}

// Genes as a reader wants them: each to 4 significant digits, a material gene with its material's code.
std::string genes_text(const ExperimentDef& e, const nlohmann::json& genes) {
  std::string out;
  for (const GeneDef& g : e.genes) {
    if (!genes.contains(g.name)) continue;
    const double v = genes[g.name].get<double>();
    const bool band = g.name.rfind("band_", 0) == 0 && g.name.find("_material") != std::string::npos;
    const std::vector<FinMaterial>& choice = band ? e.band_materials : e.materials;
    out += (out.empty() ? "" : ", ") + g.name + " = " + num(v);
    if ((band || g.name == "material") && !choice.empty()) {
      const auto i = static_cast<std::size_t>(std::clamp(std::floor(v), 0.0, choice.size() - 1.0));
      out += " (" + choice[i].code + ")";
    }
  }
  return xml_escape(out);
}

void write_head_and_evolution(std::ostream& o, const PipelineDef& p, const StageOutputs& s,
                              const fs::path& dir) {
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>finforge run "
       "report</title>\n<style>"
       "body{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222}"
       "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;padding:3px "
       "8px;text-align:left}"
       "tr.chosen{background:#e6f2e6}img{max-width:100%;border:1px solid #ddd;margin:4px 0}"
       "pre{background:#f6f6f6;padding:8px;overflow-x:auto;font-size:12px}.warn{color:#8a4b00}"
       "ul.files{columns:2}.grid{display:grid;grid-template-columns:1fr 1fr;gap:6px}.grid img{margin:0}"
       ".part3d{margin:0.5em 0}.part3d.live .part3d-still{display:none}.part3d canvas{border:1px solid #ddd;"
       "cursor:grab}.part3d figcaption{font-size:90%;color:#444}.part3d:not(.live) .part3d-help{display:none}"
       ".part3d-key{white-space:nowrap;margin-right:0.8em}.part3d-key i{display:inline-block;width:0.9em;"
       "height:0.9em;border:1px solid #555;margin-right:0.3em;vertical-align:-0.1em}"
       // Printed: the static picture instead of the canvas, no headings left at a page's foot, tables
       // and figures whole.
       "@media print{body{max-width:none;margin:0}.part3d canvas,.part3d-help{display:none}"
       ".part3d .part3d-still{display:block!important}h1,h2,h3{break-after:avoid}"
       "table,img,figure,pre{break-inside:avoid}details{display:none}a{color:inherit}}"
       "</style></head><body>\n";
  o << "<h1>finforge run</h1>\n<p>" << xml_escape(p.description) << "</p>\n<p>finforge " << FINFORGE_VERSION
    << "; outputs in this folder (links at the end).</p>\n";
  o << "<h2>1. Evolution</h2>\n<p>" << xml_escape(p.experiment.description) << "</p>\n<p>Best: <b>"
    << num(s.results["best"]["fitness_cm_s"].get<double>()) << " cm/s</b> with "
    << genes_text(p.experiment, s.results["best"]["genes"]) << " (run " << s.results["best"]["run"] << " of "
    << s.results["runs"].size() << ").</p>\n";
  if (s.results.contains("refinement")) {  // multi-fidelity: say which chain the figures come from
    const nlohmann::json& r = s.results["refinement"];
    o << "<p>Converged figures: each run's " << r["top"]
      << " best designs were simulated again on finer chains "
      << "with distributed forces until two doublings in a row each moved them by at most "
      << num(100 * r["tolerance"].get<double>()) << " %; the best above is on "
      << s.results["best"]["segments"]
      << " segments (the evolution's own: " << p.experiment.design.fin.segments << "), and "
      << r["ranking_flips"] << " pairs of candidates ranked otherwise than on the coarse chain.</p>\n";
  }
  // Each replicate's best, so a reader sees whether the runs agree.
  o << "<table><tr><th>run</th><th>best, cm/s</th><th>genes</th></tr>";
  for (const auto& run : s.results["runs"])
    o << "<tr><td>" << run["run"] << "</td><td>" << num(run["best_fitness_cm_s"].get<double>()) << "</td><td>"
      << genes_text(p.experiment, run["best_genes"]) << "</td></tr>";
  o << "</table>\n";
  o << svg_image(read_file(dir / "evolve" / "convergence.svg"), "convergence") << '\n';
  if (fs::exists(dir / "evolve" / "front.svg"))
    o << svg_image(read_file(dir / "evolve" / "front.svg"), "Pareto front") << '\n';
  std::vector<fs::path> landscapes;  // sorted: directory order differs between file systems
  for (const auto& e : fs::directory_iterator(dir / "evolve"))
    if (e.path().filename().string().rfind("landscape_", 0) == 0) landscapes.push_back(e.path());
  std::sort(landscapes.begin(), landscapes.end());
  o << "<div class=\"grid\">";  // two a row: a dozen genes' landscapes in one column read as a log
  for (const auto& path : landscapes)
    o << svg_image(read_file(path), "fitness landscape of " + path.stem().string().substr(10)) << '\n';
  o << "</div>\n";
  o << "<details><summary>the experiment as run</summary><pre>"
    << xml_escape(experiment_to_json(p.experiment).dump(2)) << "</pre></details>\n";
}

void write_designs(std::ostream& o, const StageOutputs& s, const ReportFigures& f) {
  o << "<h2>2. Best design and its printable form</h2>\n<table><tr><th></th><th>evolved</th></tr>"
    << design_rows(s.best)
    << "</table>\n<table><tr><th></th><th>printable (match/printable_design.json)</th></tr>"
    << design_rows(s.printable) << "</table>\n<p>" << xml_escape(s.printable.description) << "</p>\n";
  // What printing costs, both by the same simulator (mean speed from rest, as the evolution scored it).
  const double evolved = f.evolved_speed_cm_s, printed = f.run.valid ? f.run.mean_speed_m_s * 100.0 : 0.0;
  if (!(evolved > 0)) return;
  const double change = 100.0 * (printed / evolved - 1.0);
  o << "<p>What printing costs: the evolved fin is predicted to swim <b>" << num(evolved)
    << " cm/s</b>, the printable one <b>" << num(printed) << " cm/s</b> (" << (change >= 0 ? "+" : "")
    << num(change, 3) << " %).";
  if (change < -1.0)
    o << " The catalogue has no grade between Shore A95 and Shore D76 (roughly 40 to 900 MPa): a stiffness "
         "between them is printed as a thicker, heavier plate of a softer grade or a thinner one of a "
         "stiffer grade, and each moves the fin away from the evolved one.";
  if (s.matches.contains("at_design_thickness")) {
    const nlohmann::json& own = s.matches["at_design_thickness"];
    o << " Kept at the design's own thickness, " << num(own["thickness_mm"].get<double>(), 3) << " mm, ";
    if (own.contains("code")) {
      const double v = own["speed_cm_s"].get<double>();
      o << "the fastest grade is " << xml_escape(own["code"].get<std::string>()) << " ("
        << xml_escape(own["name"].get<std::string>()) << "): " << num(v) << " cm/s ("
        << (v >= evolved ? "+" : "") << num(100.0 * (v / evolved - 1.0), 3) << " %).";
    } else {
      o << "the fin does not print: it is " << xml_escape(own["why_not"].get<std::string>()) << ".";
    }
  }
  o << "</p>\n";
}

void write_graded_bands(std::ostream& o, const StageOutputs& s, const ReportFigures& f) {
  o << "<h2>3. Materials: the evolved bands</h2>\n<p>Each band is a database material of one resin pair, "
       "chosen by the genome, so there is nothing to match; the fin prints as one job.</p>\n"
       "<table><tr><th>band (chord fraction)</th><th>material</th><th>E range (MPa)</th></tr>\n";
  for (const auto& b : s.matches["bands"])
    o << "<tr><td>" << num(b["start_fraction"].get<double>(), 3) << " &ndash; "
      << num(b["end_fraction"].get<double>(), 3) << "</td><td>" << xml_escape(b["code"].get<std::string>())
      << " (" << xml_escape(b["name"].get<std::string>()) << ")</td><td>"
      << num(b["modulus_min_mpa"].get<double>()) << " &ndash; " << num(b["modulus_max_mpa"].get<double>())
      << "</td></tr>\n";
  o << "</table>\n" << svg_image(f.stiffness_svg, "stiffness profile EI(s)") << '\n';
}

void write_matches(std::ostream& o, const StageOutputs& s, const ReportFigures& f) {
  if (s.matches.value("voxel", false)) {
    write_voxel_section(o, s.matches, s.voxel_readback,
                        svg_image(f.stiffness_svg, "stiffness profile EI(s)"));
    return;
  }
  if (s.matches.value("graded", false)) {
    write_graded_bands(o, s, f);
    return;
  }
  o << "<h2>3. Material matches</h2>\n<p>Target " << num(s.matches["target_modulus_mpa"].get<double>())
    << " MPa; ranked by " << xml_escape(s.matches.value("ranking", std::string("log distance")))
    << ". Each speed range spans the material's modulus range (and, robust, the printer's thickness error). "
       "Provenance: published values are data-sheet ranges not checked against a current sheet; derived ones "
       "are "
       "Shore A proxies.</p>\n"
    << matches_table(s.matches);
  if (s.matches.contains("warning"))
    o << "<p class=\"warn\">" << xml_escape(s.matches["warning"].get<std::string>()) << "</p>\n";
}

void write_fin_and_motion(std::ostream& o, const StageOutputs& s, const ReportFigures& f) {
  PartView view;
  view.bodies = f.bodies;
  view.fallback_html = svg_image(f.fin_svg, "the exported fin");
  // The code the sheet and the tray give this fin (the plan's first fin is the printable one).
  const nlohmann::json& fins = s.plan.value("fins", nlohmann::json::array());
  if (!fins.empty() && fins[0].contains("code")) view.tab_label = fins[0]["code"].get<std::string>();
  view.caption = "export/fin.3mf, each body in its material's colour" +
                 (view.tab_label.empty() ? std::string(".")
                                         : "; the tab carries its trial code, " + view.tab_label + ".");
  o << "<h2>4. The printable fin</h2>\n"
    << part_viewer_html(view) << "\n<p>"
    << "The fin prints as one continuous plate (its simulation segments leave no seam); the root tab clamps "
       "into the "
       "servo horn. "
    << f.root_strain_text << "</p>\n";
  o << "<h2>5. Motion over one tail-beat</h2>\n"
    << svg_image(f.beat_svg, "tail-beat frames") << "\n<p>Simulated "
    << num(s.printable.simulation.duration_s) << " s: mean speed " << num(f.run.mean_speed_m_s * 100, 3)
    << " cm/s, steady " << num(f.run.steady_speed_m_s * 100, 3) << " cm/s.</p>\n";
}

void write_plan(std::ostream& o, const StageOutputs& s) {
  o << "<h2>6. Trial plan</h2>\n<p>" << s.plan["replicates"] << " randomised blocks over "
    << s.plan["fins"].size() << " fins, timed over " << num(s.plan["distance_m"].get<double>()) << " m after "
    << num(s.plan["settle_s"].get<double>())
    << " s of settling. Print <a href=\"trials/sheet.html\">trials/sheet.html</a>; enter results in "
       "trials/plan.csv.</p>\n<table><tr><th>fin</th><th>material</th><th>predicted steady speed cm/s</th>"
       "<th>range</th><th>expected time s</th></tr>\n";
  for (const auto& f : s.plan["fins"])
    o << "<tr><td>" << xml_escape(f["fin"].get<std::string>()) << "</td><td>"
      << xml_escape(f["material"].get<std::string>()) << "</td><td>"
      << num(f["predicted_speed_cm_s"].get<double>(), 3) << "</td><td>"
      << num(f["predicted_min_cm_s"].get<double>(), 3) << " &ndash; "
      << num(f["predicted_max_cm_s"].get<double>(), 3) << "</td><td>"
      << num(f["expected_time_s"].get<double>(), 3) << "</td></tr>\n";
  o << "</table>\n<p>" << xml_escape(s.reference.description) << "</p>\n";  // it names itself
}

void write_warnings_and_files(std::ostream& o, const nlohmann::json& state, const fs::path& dir) {
  o << "<h2>7. Warnings</h2>\n<ul>";
  int warnings = 0;
  if (state.contains("warnings"))
    for (const auto& [stage, list] : state["warnings"].items())
      for (const auto& w : list) {
        // A stage's warning that already names the stage is not prefixed twice ("export: export: ...").
        const std::string text = w.get<std::string>();
        o << "<li class=\"warn\">" << (text.rfind(stage + ": ", 0) == 0 ? "" : xml_escape(stage) + ": ")
          << xml_escape(text) << "</li>";
        ++warnings;
      }
  if (warnings == 0) o << "<li>none</li>";
  o << "</ul>\n<h2>8. Files</h2>\n" << file_links(dir);
  // Marks how many images decoded, for the headless-browser test and for anyone checking the page.
  o << "<script>window.addEventListener('load',function(){var i=Array.prototype.slice.call(document.images);"
       "var ok=i.filter(function(x){return x.complete&&x.naturalWidth>0;}).length;"
       "document.body.setAttribute('data-images-decoded',ok+'/'+i.length);});</script>\n</body></html>\n";
}

}  // namespace

std::string write_pipeline_report(const PipelineDef& p, const std::string& dir_text,
                                  const nlohmann::json& state, int /*threads*/) {
  const fs::path dir(dir_text);
  const StageOutputs outputs = read_stage_outputs(dir, *p.database);
  ReportFigures figures = make_figures(dir, outputs.printable, outputs.best);
  figures.root_strain_text = root_strain_text(*p.database, outputs.printable);
  std::ostringstream o;
  write_head_and_evolution(o, p, outputs, dir);
  write_designs(o, outputs, figures);
  write_matches(o, outputs, figures);
  write_fin_and_motion(o, outputs, figures);
  write_plan(o, outputs);
  write_warnings_and_files(o, state, dir);
  const std::string path = (dir / "report.html").string();
  write_file_atomically(path, o.str());
  return path;
}

}  // namespace finforge
