#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "core/files.h"
#include "core/json_reader.h"
#include "core/progress.h"
#include "core/units.h"
#include "materials/material_match.h"
#include "sim/design_io.h"

namespace finforge::cli {
namespace {

struct MaterialsArgs {
  DatabaseFlags database;
  bool json = false;
  std::string code;  // show
  // match
  std::optional<std::string> modulus;  // given, even empty, is a target to parse
  std::string design_file;
  int top = 5;
  MatchOptions match;
  std::string seed = "1";
  std::string rank = "stiffness";
  bool quiet = false;
  // apply
  std::string material, out;
  bool keep_stiffness = false;
};

MaterialDatabase load(const MaterialsArgs& a) {
  return *load_database(a.database);
}

std::string range_text(const PropertyRange& r, double scale, int precision = 4) {
  std::ostringstream s;
  s << std::setprecision(precision) << r.min / scale << " .. " << r.max / scale;
  return s.str();
}

int run_list(const MaterialsArgs& a) {
  const MaterialDatabase db = load(a);
  if (a.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& m : db.materials()) j.push_back(material_to_json(m));
    std::cout << nlohmann::json{{"printer", db.printer().name}, {"materials", j}}.dump(2) << '\n';
    return 0;
  }
  // Columns as wide as their longest entry and two spaces: a long name never runs into the next column.
  std::size_t code_w = 4, name_w = 4, family_w = 6;
  for (const auto& m : db.materials())
    code_w = std::max(code_w, m.code.size()), name_w = std::max(name_w, m.name.size()),
    family_w = std::max(family_w, m.family.size());
  const auto w = [](std::size_t width) { return std::setw(static_cast<int>(width + 2)); };
  std::cout << std::left << w(code_w) << "code" << w(name_w) << "name" << w(family_w) << "family"
            << std::setw(18) << "E (MPa)"
            << "provenance\n";
  for (const auto& m : db.materials()) {
    std::cout << w(code_w) << m.code << w(name_w) << m.name << w(family_w) << m.family;
    if (m.modulus_pa)
      std::cout << std::setw(18) << range_text(*m.modulus_pa, 1e6)
                << provenance_name(m.modulus_pa->provenance)
                << (m.modulus_pa->status.empty() ? "" : " (" + m.modulus_pa->status + ")")
                << (m.bends_with_flexural_modulus()
                        ? "; bends with its flexural " + range_text(*m.flexural_modulus_pa, 1e6)
                        : "");
    else
      std::cout << std::setw(18) << "-"
                << "component only";
    std::cout << '\n';
  }
  std::cout << "published: a data sheet; measured: a paper; derived: from Shore A (Qi, Joyce & Boyce 2003); "
               "estimated: see "
               "`materials show CODE`\n";
  return 0;
}

int run_show(const MaterialsArgs& a) {
  const MaterialDatabase db = load(a);
  const Material& m = db.at(a.code, "CODE");
  if (a.json) {
    std::cout << material_to_json(m).dump(2) << '\n';
    return 0;
  }
  std::cout << m.code << ": " << m.name << " (" << m.family << ", " << (m.digital ? "digital" : "base")
            << (m.printable_alone ? "" : ", not printable alone") << ")\n";
  for (const auto& b : m.bases) {
    std::string codes;
    for (const auto& c : b.codes) codes += (codes.empty() ? "" : " or ") + c;
    std::cout << "  mixes " << codes << " as " << b.role << '\n';
  }
  std::cout << "  resin generation: " << m.generation << '\n';
  auto line = [](const char* what, const std::optional<PropertyRange>& r, double scale,
                 const std::string& unit) {
    if (!r) return;
    std::cout << "  " << what << ": " << range_text(*r, scale) << ' ' << unit << "  ["
              << provenance_name(r->provenance) << (r->formula.empty() ? "" : ", " + r->formula)
              << (r->status.empty() ? "" : ", " + r->status) << "]\n      " << r->source << '\n';
  };
  line("Young's modulus", m.modulus_pa, 1e6, "MPa");
  if (m.modulus_pa && !m.modulus_pa->formula.empty() && m.shore) {  // what widened it, if anything
    const PropertyRange qi = qi_modulus_range(m.shore->min, m.shore->max);
    if (qi.min != m.modulus_pa->min || qi.max != m.modulus_pa->max)
      std::cout << "      Qi alone " << range_text(qi, 1e6) << " MPa, widened to the secant at break below\n";
  }
  line("Shore hardness", m.shore, 1.0, std::string("Shore ") + (m.shore_scale ? m.shore_scale : '?'));
  line("density", m.density_kg_m3, 1000.0, "g/cm^3");
  line("flexural modulus (the fin bends with it)", m.flexural_modulus_pa, 1e6, "MPa");
  line("tensile strength", m.tensile_strength_pa, 1e6, "MPa");
  line("elongation at break", m.elongation_at_break, 0.01, "%");
  if (m.modulus_pa && !m.modulus_pa->formula.empty())  // a rubber's; a rigid grade's yields first
    line("secant modulus at break (not simulated)", secant_modulus_at_break(m), 1e6, "MPa");
  for (const auto& [what, v] :
       {std::pair{"Poisson ratio", m.poisson_ratio}, {"loss factor (~1 Hz)", m.loss_factor}})
    if (v)
      std::cout << "  " << what << ": " << v->value << "  [" << provenance_name(v->provenance) << "]\n      "
                << v->source << '\n';
  if (!m.note.empty()) std::cout << "  note: " << m.note << '\n';
  return 0;
}

// The match's rows: code, name, the range the fin bends with, containment, and the predictions if any.
void print_match_table(const MatchReport& report, bool with_design) {
  std::size_t code_w = 4, name_w = 4;  // as wide as the longest entry shown, and two spaces
  for (const auto& m : report.matches)
    code_w = std::max(code_w, m.material->code.size()), name_w = std::max(name_w, m.material->name.size());
  const auto w = [](std::size_t width) { return std::setw(static_cast<int>(width + 2)); };
  std::cout << std::left << w(code_w) << "code" << w(name_w) << "name" << std::setw(18) << "E (MPa)"
            << std::setw(10) << "contains" << std::setw(9) << "log dist";
  if (with_design)
    std::cout << std::setw(14) << "thickness mm"
              << "speed cm/s (min nominal max)";
  std::cout << '\n';
  for (const auto& m : report.matches) {
    std::cout << w(code_w) << m.material->code << w(name_w) << m.material->name << std::setw(18)
              << range_text(*m.material->bending_modulus(), 1e6) +
                     (m.material->bends_with_flexural_modulus() ? " flex" : "")
              << std::setw(10) << (m.contains_target ? "yes" : "no") << std::setw(9) << std::setprecision(3)
              << m.log_distance;
    if (m.predicted) {
      std::ostringstream t, v;
      t << std::setprecision(3) << m.printed_thickness_m * 1e3 << (m.thickness_warning.empty() ? "" : " !");
      v << std::fixed << std::setprecision(2) << m.predicted->min_cm_s << ' ' << m.predicted->nominal_cm_s
        << ' ' << m.predicted->max_cm_s << (m.predicted->all_valid ? "" : " (a case diverged)");
      std::cout << std::setw(14) << t.str() << v.str();
    }
    std::cout << '\n';
    if (!m.thickness_warning.empty()) std::cout << "    ! " << m.thickness_warning << '\n';
    if (!m.same_as.empty()) {
      std::cout << "    = the same numbers as";
      for (const auto& code : m.same_as) std::cout << ' ' << code;
      std::cout << '\n';
    }
  }
  if (std::any_of(report.matches.begin(), report.matches.end(),
                  [](const MaterialMatch& m) { return m.material->bends_with_flexural_modulus(); }))
    std::cout << "flex: the data sheet's flexural modulus (D-790), the one a fin bends with\n";
}

int run_match(MaterialsArgs a) {
  const MaterialDatabase db = load(a);
  std::optional<FinDesign> design;
  if (!a.design_file.empty()) design = read_design_file(a.design_file, &db);
  double target = 0.0;
  if (a.modulus) {
    target = parse_quantity(*a.modulus, Dimension::kPressure, "--modulus");
    if (!(target > 0))
      throw InputError("--modulus: '" + *a.modulus + "' is not positive (expected a modulus > 0)");
  } else if (design) {
    target = design->fin.material.youngs_modulus_pa;
  } else {
    throw InputError("--modulus: missing (expected a modulus such as 1.9GPa, or --design FILE)");
  }
  if (a.top < 1) throw InputError("--top: " + std::to_string(a.top) + " is out of range (expected >= 1)");
  // 1000 draws for each of ~120 materials is already 120 000 simulations.
  if (a.match.samples < 0 || a.match.samples > 1000 || (a.match.samples > 0 && !a.match.robust))
    throw InputError("--samples: " + std::to_string(a.match.samples) +
                     " (expected 0 .. 1000, and only with --robust)");
  if (a.match.robust && !design)
    throw InputError("--robust: given without --design (expected a design to simulate)");
  if (a.rank != "stiffness" && a.rank != "speed")
    throw InputError("--rank: '" + clip_for_message(a.rank) + "' is not known (expected stiffness or speed)");
  if (a.rank == "speed" && !design)
    throw InputError("--rank: speed given without --design (expected a design to simulate)");
  a.match.seed = static_cast<std::uint64_t>(parse_integer(a.seed, "--seed"));
  MatchReport report = rank_materials(db, target);
  if (design) {
    FinDesign at_target = *design;
    at_target.fin.material.youngs_modulus_pa = target;
    MatchOptions options = a.match;
    options.fastest = a.rank == "speed";
    ProgressMeter meter("match", "simulations", stderr_progress_sink());  // stderr: stdout keeps the table
    const BatchProgress progress = std::ref(meter);
    if (!a.quiet) options.progress = &progress;
    predict_matches(db, at_target, options, report);
  }
  if (report.matches.size() > static_cast<std::size_t>(a.top)) report.matches.resize(a.top);
  if (a.json) {
    std::cout << match_report_to_json(report).dump(2) << '\n';
    return 0;
  }
  if (!report.warning.empty())
    std::cerr << "warning: " << report.warning << (design ? "" : " (give --design to see it)") << '\n';
  std::cout << "target modulus " << std::setprecision(4) << target / 1e6 << " MPa, ranked by "
            << report.ranking << '\n';
  print_match_table(report, design.has_value());
  return 0;
}

int run_apply(const MaterialsArgs& a) {
  check_output_path(a.out, "--out");
  const MaterialDatabase db = load(a);
  const FinDesign design = read_design_file(a.design_file, &db);
  const Material& material = db.at(a.material, "--material");
  const FinDesign bound = bind_material(db, design, material, a.keep_stiffness);
  write_design_file(a.out, bound);
  std::cout << "bound to " << material.code << " (" << material.name << "): E " << std::setprecision(4)
            << bound.fin.material.youngs_modulus_pa / 1e6 << " MPa nominal, thickness "
            << bound.fin.thickness_m * 1e3 << " mm, K " << fin_stiffness(bound.fin) << " N m (was "
            << fin_stiffness(design.fin) << ")\n"
            << "wrote " << a.out << '\n';
  return 0;
}

}  // namespace

void register_materials(CLI::App& app, int& status) {
  auto a = std::make_shared<MaterialsArgs>();
  CLI::App* c = app.add_subcommand("materials", "The PolyJet materials database: list, show, match, apply.");
  c->require_subcommand(1);
  add_database_flags(*c, a->database);

  CLI::App* list =
      c->add_subcommand("list", "Every material: code, name, family, modulus range, provenance.");
  list->add_flag("--json", a->json, "print JSON");
  list->callback([a, &status] { status = guarded([&] { return run_list(*a); }); });

  CLI::App* show = c->add_subcommand("show", "One material with every value's provenance and source.");
  show->add_option("CODE", a->code, "material code, e.g. RGD835")->required();
  show->add_flag("--json", a->json, "print JSON");
  show->callback([a, &status] { status = guarded([&] { return run_show(*a); }); });

  CLI::App* match = c->add_subcommand("match", "Rank printable materials against a modulus (and a design).");
  match->add_option("--modulus", a->modulus, "target Young's modulus, e.g. 1.9GPa [default: the design's]");
  match->add_option("--design", a->design_file, "design file: adds K-matched thickness and predicted speeds");
  match->add_option("--top", a->top, "how many to show [default: 5]");
  match->add_flag("--robust", a->match.robust,
                  "also vary thickness by the printer's error; rank by worst-case speed (needs --design)");
  match->add_option("--samples", a->match.samples, "robust: extra random draws per material [default: 0]");
  match->add_option("--seed", a->seed, "seed of those draws [default: 1]");
  match->add_option("--threads", a->match.threads, "worker threads [default: all cores]");
  match->add_option("--rank", a->rank,
                    "stiffness: the K-matched thickness, nearest stiffness first; speed: each material at "
                    "its fastest printable thickness, fastest first (needs --design) [default: stiffness]");
  match->add_flag("--json", a->json, "print JSON: target_modulus_mpa and matches");
  match->add_flag("--quiet", a->quiet, "no progress lines on stderr");
  match->callback([a, &status] { status = guarded([&] { return run_match(*a); }); });

  CLI::App* apply = c->add_subcommand("apply", "Bind a design to a material; write the printable design.");
  apply->add_option("design", a->design_file, "design file (JSON)")->required();
  apply->add_option("--material", a->material, "material code")->required();
  apply->add_flag("--keep-stiffness", a->keep_stiffness,
                  "change the thickness so that K = E d h^3/(12 l) stays");
  apply->add_option("--out", a->out, "printable design file to write")->required();
  apply->callback([a, &status] { status = guarded([&] { return run_apply(*a); }); });
}

}  // namespace finforge::cli
