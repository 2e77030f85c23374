#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>

#include "core/error.h"
#include "core/json_reader.h"
#include "evolve/evolution_runner.h"
#include "materials/material_match.h"
#include "support/test_files.h"

namespace finforge {
namespace {

using nlohmann::json;
using testing_support::read_text;
using testing_support::scratch_dir;

json source_materials() {
  return parse_json_text(read_text(FINFORGE_SOURCE_DIR "/materials/polyjet_materials.json"), "materials");
}
json source_printer() {
  return parse_json_text(read_text(FINFORGE_SOURCE_DIR "/materials/connex350_printer.json"), "printer");
}

json& entry(json& db, const std::string& code) {
  for (json& m : db["materials"])
    if (m["code"] == code) return m;
  throw std::logic_error("no " + code);
}

// The loader's message for a database edited by `edit`, or "" if it loads.
std::string load_error(const std::function<void(json&, json&)>& edit) {
  json materials = source_materials(), printer = source_printer();
  edit(materials, printer);
  try {
    material_database_from_json(materials, "db", printer, "printer");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MaterialDatabase, SourceFilesAndEmbeddedCopyAgree) {
  const MaterialDatabase from_files =
      material_database_from_json(source_materials(), "db", source_printer(), "p");
  const MaterialDatabase& embedded = default_material_database();
  ASSERT_EQ(from_files.materials().size(), embedded.materials().size());
  for (std::size_t i = 0; i < embedded.materials().size(); ++i)
    EXPECT_EQ(material_to_json(from_files.materials()[i]), material_to_json(embedded.materials()[i]));
  EXPECT_NEAR(embedded.printer().min_feature_m, 0.6e-3, 1e-12);
}

TEST(MaterialDatabase, HoldsTheConnexFamiliesWithBasesGenerationAndProvenance) {
  const MaterialDatabase& db = default_material_database();
  EXPECT_GT(db.materials().size(), 100u);
  EXPECT_EQ(db.printer().generation, "tango");
  for (const char* code :
       {"RGD835", "RGD430", "RGD525", "FLX930", "FLX980", "RGD8530-DM", "FLX9895-DM", "RGD5160-DM",
        "RGD8710-DM", "RGD8110-DM", "RGD5210-DM", "RGD4310-DM", "RGD4825-DM", "FLX9050-DM", "FLX2160-DM",
        "FLX9570-DM", "FLX4685-DM", "FLX9310-DM", "FLX9610-DM"})
    EXPECT_NE(db.find(code), nullptr) << code;
  EXPECT_EQ(db.find("FLX9770-DM"), db.find("FLX9870-DM"));  // the data sheet's second code, an alias
  for (const auto& m : db.materials()) {
    EXPECT_TRUE(m.generation == "tango" || m.generation == "any") << m.code;
    if (m.digital) {
      EXPECT_GE(m.bases.size(), 2u) << m.code;
    }
    // No modulus is published for a rubber-like grade: derived from its published Shore A, never published.
    if (m.family.find("rubber-like") != std::string::npos) {
      ASSERT_TRUE(m.modulus_pa) << m.code;
      EXPECT_EQ(m.modulus_pa->provenance, Provenance::kDerived) << m.code;
      EXPECT_EQ(m.modulus_pa->formula, "qi_shore_a") << m.code;
    }
    if (m.printable_alone) {
      EXPECT_TRUE(m.loss_factor && m.poisson_ratio) << m.code;
    }
  }
  const Material& rgd8510 = db.at("RGD8510-DM");
  ASSERT_EQ(rgd8510.bases.size(), 2u);
  EXPECT_EQ(rgd8510.bases[0].codes, (std::vector<std::string>{"RGD835"}));
  EXPECT_EQ(rgd8510.bases[1].codes, (std::vector<std::string>{"FLX980", "FLX930"}));
}

TEST(MaterialDatabase, AgilusGenerationGivesTheSameCodeItsOwnValues) {
  json printer = source_printer();
  printer["generation"] = "agilus30";
  printer.erase("loaded_resins");  // the profile's FLX930 is a Tango resin: an Agilus printer says its own
  const MaterialDatabase agilus = material_database_from_json(source_materials(), "db", printer, "p");
  const Material& tango_grade = default_material_database().at("FLX9860-DM");
  const Material& agilus_grade = agilus.at("FLX9860-DM");
  EXPECT_EQ(agilus_grade.generation, "agilus30");
  EXPECT_EQ(agilus_grade.shore->min, 55);  // A55-60 with Agilus30, A57-63 with Tango
  EXPECT_EQ(tango_grade.shore->min, 57);
  EXPECT_EQ(agilus.find("FLX930"), nullptr);  // no Tango loaded
}

// The sheet's secant at break (tensile strength / elongation) is a second estimate of a rubber-like
// grade's modulus: the derived range covers it and Qi's, and the nominal is that range's log-midpoint.
TEST(MaterialDatabase, DerivedRangesCoverTheSheetsSecantAtBreak) {
  const MaterialDatabase& db = default_material_database();
  // FLX9610-DM: A75-85 gives Qi 5.2-12.8 MPa; 9-13 MPa at 45-55 % elongation gives 16.4-28.9 MPa.
  const Material& far = db.at("FLX9610-DM");
  const double qi_lo = qi_modulus_from_shore_a(75) / kQiModelErrorFactor;
  const double qi_hi = qi_modulus_from_shore_a(85) * kQiModelErrorFactor;
  const auto secant = secant_modulus_at_break(far);
  ASSERT_TRUE(secant.has_value());
  EXPECT_GT(secant->max, 2.0 * qi_hi);
  EXPECT_DOUBLE_EQ(far.modulus_pa->min, std::min(qi_lo, secant->min));
  EXPECT_DOUBLE_EQ(far.modulus_pa->max, secant->max);
  EXPECT_DOUBLE_EQ(far.nominal_modulus_pa(), std::sqrt(std::min(qi_lo, secant->min) * secant->max));
  // FLX9885-DM's secant (7.7 .. 12.7 MPa) lies inside Qi's 6.5 .. 12.8: Qi's range as it was.
  const Material& inside = db.at("FLX9885-DM");
  EXPECT_EQ(inside.modulus_pa->min, qi_modulus_from_shore_a(80) / kQiModelErrorFactor);
  EXPECT_EQ(inside.modulus_pa->max, qi_modulus_from_shore_a(85) * kQiModelErrorFactor);
  for (const auto& m : db.materials()) {
    const auto s = secant_modulus_at_break(m);
    if (!m.modulus_pa || m.modulus_pa->formula.empty() || !s) continue;
    EXPECT_LE(m.modulus_pa->min, s->min) << m.code;
    EXPECT_GE(m.modulus_pa->max, s->max) << m.code;
  }
  // Agilus30 grades publish no strength: Qi's range alone, its log-midpoint the nominal.
  json printer = source_printer();
  printer["generation"] = "agilus30";
  printer.erase("loaded_resins");
  const Material agilus =
      material_database_from_json(source_materials(), "db", printer, "p").at("FLX9860-DM");
  EXPECT_FALSE(secant_modulus_at_break(agilus).has_value());
  EXPECT_DOUBLE_EQ(agilus.modulus_pa->min, qi_modulus_from_shore_a(55) / kQiModelErrorFactor);
}

// Every published number in the database equals the data sheet's (tests/data/datasheet_values.csv).
TEST(MaterialDatabase, PublishedValuesEqualTheDataSheet) {
  const MaterialDatabase& db = default_material_database();
  std::istringstream rows(read_text(FINFORGE_SOURCE_DIR "/tests/data/datasheet_values.csv"));
  std::string line;
  std::getline(rows, line);  // header
  int checked = 0;
  while (std::getline(rows, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream cells(line);
    std::string code, property, lo, hi;
    std::getline(cells, code, ',');
    std::getline(cells, property, ',');
    std::getline(cells, lo, ',');
    std::getline(cells, hi, ',');
    const Material& m = db.at(code);
    const std::map<std::string, std::pair<const std::optional<PropertyRange>*, double>> columns = {
        {"modulus_mpa", {&m.modulus_pa, 1e6}},
        {"shore", {&m.shore, 1.0}},
        {"tensile_strength_mpa", {&m.tensile_strength_pa, 1e6}},
        {"elongation_percent", {&m.elongation_at_break, 0.01}},
        {"flexural_modulus_mpa", {&m.flexural_modulus_pa, 1e6}}};
    ASSERT_EQ(columns.count(property), 1u) << line;
    const auto& [column, scale] = columns.at(property);
    const PropertyRange* r = column->has_value() ? &**column : nullptr;
    ASSERT_NE(r, nullptr) << line;
    EXPECT_DOUBLE_EQ(r->min / scale, std::stod(lo)) << line;
    EXPECT_DOUBLE_EQ(r->max / scale, std::stod(hi)) << line;
    EXPECT_EQ(provenance_name(r->provenance), std::string("published")) << line;
    EXPECT_NE(r->source.find("MSS_PJ_DigitalMaterialsDataSheet_0617a"), std::string::npos) << line;
    ++checked;
  }
  EXPECT_GE(checked, 40);
}

TEST(ShoreToModulus, QiMappingMeetsTheMeasuredTangoAndStaysFiniteAtA95) {
  // Measured TangoBlackPlus (A26-28): an initial modulus of about 0.53 MPa (Gu, MIT thesis 2018).
  EXPECT_NEAR(qi_modulus_from_shore_a(26) / 1e6, 0.542, 0.002);
  const Material& tbp = default_material_database().at("FLX980");
  EXPECT_LT(tbp.modulus_pa->min, 0.53e6);
  EXPECT_GT(tbp.modulus_pa->max, 0.53e6);
  // Gent's relation, used before, gives about twice that at A27 and diverges near A100.
  EXPECT_NEAR(gent_modulus_from_shore_a(27) / 1e6, 1.0, 0.02);
  EXPECT_LT(qi_modulus_from_shore_a(95), 0.5 * gent_modulus_from_shore_a(95));
  for (double s = 20; s < 99; s += 1)
    EXPECT_LT(qi_modulus_from_shore_a(s), qi_modulus_from_shore_a(s + 1)) << s;
  // The forward relation S = 100 erf(3.186e-4 sqrt(E)) round-trips.
  EXPECT_NEAR(100 * std::erf(3.186e-4 * std::sqrt(qi_modulus_from_shore_a(85))), 85.0, 1e-9);
}

TEST(MaterialDatabase, LoaderNamesTheEntryAndFieldOfEachBadValue) {
  EXPECT_EQ(load_error([](json&, json&) {}), "");
  EXPECT_NE(load_error([](json& d, json&) {
              entry(d, "RGD430")["youngs_modulus_mpa"]["min"] = 1500;
            }).find("(RGD430).youngs_modulus_mpa.max: 1200 is below min (1500)"),
            std::string::npos);
  EXPECT_NE(load_error([](json& d, json&) {
              entry(d, "RGD430")["youngs_modulus_mpa"]["min"] = -5;
            }).find("(RGD430).youngs_modulus_mpa.min: -5 is not positive"),
            std::string::npos);
  EXPECT_NE(load_error([](json& d, json&) {
              entry(d, "RGD875")["code"] = "RGD835";
            }).find("'RGD835' appears twice"),
            std::string::npos);
  EXPECT_NE(load_error([](json& d, json&) {
              entry(d, "RGD525")["youngs_modulus_mpa"]["provenance"] = "rumour";
            }).find("(RGD525).youngs_modulus_mpa.provenance: 'rumour' is not a provenance"),
            std::string::npos);
  EXPECT_NE(load_error([](json& d, json&) {
              entry(d, "FLX9870-DM")["bases"][0]["codes"][0] = "FLX000";
            }).find("(FLX9870-DM).bases[0]: 'FLX000' is not in the database"),
            std::string::npos);
  // A derived value edited away from its formula is caught: it cannot pass as a measurement.
  EXPECT_NE(load_error([](json& d, json&) {
              entry(d, "FLX9870-DM")["youngs_modulus_mpa"]["min"] = 2.0;
              entry(d, "FLX9870-DM")["youngs_modulus_mpa"]["max"] = 9.0;
            }).find("does not follow from Shore A 68..72"),
            std::string::npos);
  // No entry without provenance: every number says where it comes from.
  EXPECT_NE(load_error([](json& d, json&) {
              entry(d, "RGD8510-DM")["youngs_modulus_mpa"].erase("provenance");
            }).find("(RGD8510-DM).youngs_modulus_mpa.provenance: missing"),
            std::string::npos);
  EXPECT_NE(load_error([](json& d, json&) {
              entry(d, "RGD8510-DM")["loss_factor"].erase("source");
            }).find("(RGD8510-DM).loss_factor.source: missing"),
            std::string::npos);
  EXPECT_NE(load_error([](json& d, json&) {
              entry(d, "RGD835").erase("youngs_modulus_mpa");
            }).find("(RGD835).youngs_modulus_mpa: missing"),
            std::string::npos);
  EXPECT_NE(load_error([](json& d, json&) {
              entry(d, "RGD835")["youngs_modulus_mpa"]["status"] = "vibes";
            }).find("status: 'vibes' is not known"),
            std::string::npos);
  EXPECT_NE(load_error([](json& d, json&) { entry(d, "RGD835")["hue"] = 3; }).find("(RGD835).hue"),
            std::string::npos);
  EXPECT_NE(load_error([](json&, json& p) { p["min_feature_mm"]["value"] = 0; }).find("min_feature_mm.value"),
            std::string::npos);
  EXPECT_NE(load_error([](json&, json& p) { p["generation"] = "agilus40"; }).find("generation: 'agilus40'"),
            std::string::npos);
}

TEST(MaterialMatch, TargetInsideARangeRanksTheNearestNominalFirst) {
  // Every grade (no printer state): several ranges contain 1.1 GPa; DurusWhite's (1000-1200 MPa) has the
  // nearest nominal modulus.
  const MaterialDatabase any = default_material_database().with_loaded_resins({"any"}, "resins");
  const MatchReport r = rank_materials(any, 1.1e9);  // its matches point into `any`
  EXPECT_EQ(r.matches.front().material->code, "RGD430");
  EXPECT_TRUE(r.matches.front().contains_target);
  EXPECT_EQ(r.matches.front().log_distance, 0.0);
  EXPECT_TRUE(r.warning.empty());
  for (std::size_t i = 1; i < r.matches.size(); ++i)
    EXPECT_LE(r.matches[i - 1].log_distance, r.matches[i].log_distance);
}

TEST(MaterialMatch, AFinBendsWithTheSheetsFlexuralModulusWhereItIsPublished) {
  const MaterialDatabase& db = default_material_database();
  // VeroWhitePlus + Tango: tensile 1700-2300 MPa, flexural (a bending test) 1500-2500 MPa.
  const Material& blend = db.at("RGD8505-DM");
  ASSERT_TRUE(blend.flexural_modulus_pa && blend.modulus_pa);
  EXPECT_EQ(blend.bending_modulus(), &*blend.flexural_modulus_pa);
  const FinMaterial fin = fin_material(blend);
  EXPECT_DOUBLE_EQ(fin.modulus_min_pa, 1500e6);
  EXPECT_DOUBLE_EQ(fin.modulus_max_pa, 2500e6);
  EXPECT_DOUBLE_EQ(fin.youngs_modulus_pa, std::sqrt(1500e6 * 2500e6));
  EXPECT_DOUBLE_EQ(blend.modulus_pa->min, 1700e6);  // Young's is kept, for what it is
  // 1.6 GPa lies in the flexural range, not in the tensile one: the match says the grade contains it.
  const MatchReport r = rank_materials(db, 1.6e9);
  const auto row = std::find_if(r.matches.begin(), r.matches.end(),
                                [](const MaterialMatch& m) { return m.material->code == "RGD8505-DM"; });
  ASSERT_NE(row, r.matches.end());
  EXPECT_TRUE(row->contains_target);
  // A grade with no flexural value (a rubber-like blend, a base resin) bends with Young's modulus.
  for (const char* code : {"FLX9895-DM", "RGD835"}) {
    const Material& m = db.at(code);
    EXPECT_EQ(m.bending_modulus(), &*m.modulus_pa) << code;
    EXPECT_DOUBLE_EQ(fin_material(m).youngs_modulus_pa, std::sqrt(m.modulus_pa->min * m.modulus_pa->max));
  }
  // Two grades of one tensile range but different flexural ranges are not the same material.
  const MaterialDatabase any = db.with_loaded_resins({"any"}, "resins");
  const MatchReport near = rank_materials(any, 2.5e9);
  for (const MaterialMatch& m : near.matches)
    for (const std::string& other : m.same_as) {
      const Material& o = any.at(other);
      EXPECT_EQ(o.flexural_modulus_pa.has_value(), m.material->flexural_modulus_pa.has_value()) << other;
      if (o.flexural_modulus_pa) {
        EXPECT_EQ(o.flexural_modulus_pa->min, m.material->flexural_modulus_pa->min) << other;
      }
    }
}

TEST(MaterialMatch, OneMegapascalLandsOnTheSoftestRubberLikeBlend) {
  const MatchReport r = rank_materials(default_material_database(), 1e6);
  EXPECT_NE(r.matches.front().material->family.find("rubber-like"), std::string::npos);
  EXPECT_TRUE(r.matches.front().contains_target);
}

TEST(MaterialMatch, StiffnessFirstFindsAPrintableThicknessForTheSoftPaperOptimum) {
  // 0.42 GPa at the paper's 0.3 mm: no range contains it, but Tango at ~2.4 mm has the same K.
  const MaterialDatabase& db = default_material_database();
  FinDesign paper;
  paper.fin.thickness_m = 0.3e-3;
  paper.fin.material.youngs_modulus_pa = 0.42e9;
  paper.simulation.duration_s = 2.0;
  MatchReport r = rank_materials(db, paper.fin.material.youngs_modulus_pa);
  EXPECT_FALSE(r.warning.empty());
  predict_matches(db, paper, MatchOptions{}, r);
  EXPECT_TRUE(r.warning.empty()) << r.warning;
  const MaterialMatch& best = r.matches.front();
  EXPECT_TRUE(best.reaches_target_stiffness);
  EXPECT_GE(best.printed_thickness_m, db.printer().min_feature_m);
  FinDef printed = with_material(paper, *best.material).fin;
  printed.thickness_m = best.printed_thickness_m;
  EXPECT_NEAR(fin_stiffness(printed) / fin_stiffness(paper.fin), 1.0, 1e-9);
  for (std::size_t i = 1; i < r.matches.size(); ++i)
    if (r.matches[i].reaches_target_stiffness) {
      EXPECT_TRUE(r.matches[i - 1].reaches_target_stiffness);
    }
}

TEST(MaterialMatch, PlateModulusUsesEachMaterialsPoissonRatio) {
  FinDesign d;
  const Material& tango = default_material_database().at("FLX930");
  const FinDesign bound = with_material(d, tango);
  EXPECT_DOUBLE_EQ(bound.fin.material.poisson_ratio, 0.49);
  FinDef plain = bound.fin;
  plain.material.poisson_ratio = 0.0;
  EXPECT_NEAR(fin_stiffness(bound.fin) / fin_stiffness(plain), 1.0 / (1.0 - 0.49 * 0.49), 1e-12);
  // The loss factor sets the joints' damping at the beat frequency: tau = eta / (2 pi f).
  EXPECT_NEAR(retardation_time_s(bound), 0.45 / (2 * std::numbers::pi * 0.9), 1e-12);
  EXPECT_DOUBLE_EQ(retardation_time_s(d), d.fin.damping_time_s);
}

TEST(MaterialMatch, AMinimumFeatureAboveTheBladeLimitIsAnError) {
  PrinterProfile printer;
  std::string warning;
  EXPECT_THROW(printable_thickness(printer, 1e-3, 5e-3, warning), InputError);  // 0.5 mm limit < 0.6 mm
  EXPECT_NEAR(printable_thickness(printer, 1e-3, 25e-3, warning), 1e-3, 1e-15);
}

TEST(MaterialMatch, PapersEvolvedModulusLandsOnTheStiffestMaterialAtAThickerStiffnessMatchedPlate) {
  const MaterialDatabase& db = default_material_database();
  MatchReport r = rank_materials(db, 7.55e9);
  EXPECT_FALSE(r.warning.empty());
  const Material& first = *r.matches.front().material;
  for (const Material* m : db.printable()) EXPECT_LE(m->modulus_pa->max, first.modulus_pa->max);
  FinDesign design;  // the paper's evolved fin, printed 1 mm thick
  design.fin.material.youngs_modulus_pa = 7.55e9;
  design.fin.length_m = 0.14;
  design.fin.height_m = 20e-4 / 0.14;
  design.simulation.duration_s = 2.0;
  r.matches.resize(2);
  predict_matches(db, design, MatchOptions{}, r);
  const MaterialMatch& best = r.matches.front();
  ASSERT_TRUE(best.matched_thickness_m);
  EXPECT_GT(*best.matched_thickness_m, design.fin.thickness_m);
  FinDef printed = with_material(design, *best.material).fin;
  printed.thickness_m = *best.matched_thickness_m;
  EXPECT_NEAR(fin_stiffness(printed) / fin_stiffness(design.fin), 1.0, 1e-3);
  ASSERT_TRUE(best.predicted);
  EXPECT_LE(best.predicted->min_cm_s, best.predicted->nominal_cm_s);
  EXPECT_LE(best.predicted->nominal_cm_s, best.predicted->max_cm_s);
  EXPECT_GT(best.predicted->nominal_cm_s, 0.1);
}

TEST(MaterialMatch, RobustRankingIsWorstCaseOrderedAndStableForASeedAndAnyThreadCount) {
  const MaterialDatabase& db = default_material_database();
  FinDesign design;
  design.fin.material.youngs_modulus_pa = 13e6;  // near the printed 1 mm fin's optimum
  design.simulation.duration_s = 3.0;
  auto robust = [&](int threads, std::uint64_t seed) {
    MatchReport r = rank_materials(db, design.fin.material.youngs_modulus_pa);
    r.matches.resize(6);
    MatchOptions o;
    o.robust = true;
    o.samples = 2;
    o.seed = seed;
    o.threads = threads;
    predict_matches(db, design, o, r);
    return match_report_to_json(r);
  };
  const json one = robust(1, 7), two = robust(2, 7);
  EXPECT_EQ(one, two);
  const auto& m = one["matches"];
  for (std::size_t i = 1; i < m.size(); ++i)
    EXPECT_GE(m[i - 1]["predicted_speed_cm_s"]["min"].get<double>(),
              m[i]["predicted_speed_cm_s"]["min"].get<double>());
  EXPECT_EQ(m[0]["predicted_speed_cm_s"]["cases"], 3 + 6 + 2);
}

TEST(MaterialMatch, BindingKeepsStiffnessOrRefusesAnUnprintableThickness) {
  const MaterialDatabase& db = default_material_database();
  FinDesign design;
  design.fin.material.youngs_modulus_pa = 8e6;
  const FinDesign bound = bind_material(db, design, db.at("FLX9885-DM"), true);
  EXPECT_EQ(bound.fin.material.code, "FLX9885-DM");
  EXPECT_NEAR(fin_stiffness(bound.fin) / fin_stiffness(design.fin), 1.0, 1e-9);
  EXPECT_NEAR(bound.fin.material.youngs_modulus_pa, db.at("FLX9885-DM").nominal_modulus_pa(), 1.0);
  // Vero at the same K would be 0.14 mm thick, below the 0.6 mm minimum feature.
  EXPECT_THROW(bind_material(db, design, db.at("RGD835"), true), InputError);
  EXPECT_NO_THROW(bind_material(db, design, db.at("RGD835"), false));
}

TEST(PrintableEvolution, EveryDesignItProducesIsMadeOfADatabaseMaterial) {
  const json doc = {{"algorithm", "genetic"},
                    {"runs", 1},
                    {"population", 8},
                    {"generations", 3},
                    {"printable", true},
                    {"genes",
                     {{{"name", "material"}, {"mutation_variance", 4.0}},
                      {{"name", "thickness_mm"}, {"min", 0.6}, {"max", 2.5}, {"mutation_variance", 0.1}}}},
                    {"design", {{"simulation", {{"duration_s", 2.0}}}}}};
  const ExperimentDef e = experiment_from_json(doc, "printable", shared_default_material_database());
  const MaterialDatabase& db = default_material_database();
  ASSERT_EQ(e.materials.size(), db.printable().size());
  EXPECT_EQ(e.genes[0].max, static_cast<double>(e.materials.size()));
  const auto dir = scratch_dir("printable_evo");
  EvolutionOptions o;
  o.out_dir = dir.string();
  o.threads = 2;
  const EvolutionResult r = run_evolution(e, o);
  std::istringstream history(read_text(dir / "history.csv"));
  std::string line;
  std::getline(history, line);
  int rows = 0;
  while (std::getline(history, line)) {
    std::istringstream cells(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(cells, cell, ',')) v.push_back(std::stod(cell));
    const FinDesign d = apply_genes(e, {v[3], v[4]});
    const Material& m = db.at(d.fin.material.code);
    EXPECT_DOUBLE_EQ(d.fin.material.youngs_modulus_pa, m.nominal_modulus_pa());
    EXPECT_GE(d.fin.thickness_m, db.printer().min_feature_m - 1e-12);
    ++rows;
  }
  EXPECT_EQ(rows, planned_evaluations(e));  // elites are carried, not logged again
  const json best = parse_json_text(read_text(dir / "best_design.json"), "best");
  EXPECT_NE(db.find(best["fin"]["material"].get<std::string>()), nullptr);
  EXPECT_GT(r.best.best.evaluation.fitness, 0.0);
}

TEST(PrintableEvolution, RejectsAFreeModulusOrAnUnprintableThickness) {
  json doc = {{"printable", true},
              {"genes", {{{"name", "material"}}, {{"name", "youngs_modulus_gpa"}, {"min", 0}, {"max", 5}}}}};
  EXPECT_THROW(experiment_from_json(doc, "x", shared_default_material_database()), InputError);
  doc["genes"] = {{{"name", "material"}}, {{"name", "thickness_mm"}, {"min", 0.2}, {"max", 2}}};
  try {
    experiment_from_json(doc, "x", shared_default_material_database());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("genes[1].min: 0.2"), std::string::npos) << e.what();
  }
  doc["genes"] = {{{"name", "material"}}};
  doc["materials"] = {"NOPE"};
  EXPECT_THROW(experiment_from_json(doc, "x", shared_default_material_database()), InputError);
  const json free = {{"genes", {{{"name", "material"}}}}};
  EXPECT_THROW(experiment_from_json(free, "x", shared_default_material_database()), InputError);
}

}  // namespace
}  // namespace finforge
