// The printer's state (the resins loaded) and the speed-ranked match: what a loaded printer is offered,
// what it refuses, and which fin it is told to print.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "materials/material_match.h"
#include "sim/design_io.h"

namespace finforge {
namespace {

const MaterialDatabase& tango_vero() {
  static const MaterialDatabase db =
      default_material_database().with_loaded_resins({"FLX930", "RGD835"}, "resins");
  return db;
}

bool offered(const MaterialDatabase& db, const std::string& code) {
  const auto p = db.printable();
  return std::any_of(p.begin(), p.end(), [&](const Material* m) { return m->code == code; });
}

TEST(PrinterState, OnlyGradesTheLoadedResinsJetAreOffered) {
  const MaterialDatabase& db = tango_vero();
  ASSERT_FALSE(db.printable().empty());
  for (const Material* m : db.printable()) {
    EXPECT_LE(resins_needed({m}).size(), 2u) << m->code;
    for (const auto& slot : m->resin_slots())
      EXPECT_TRUE(std::find(slot.begin(), slot.end(), "FLX930") != slot.end() ||
                  std::find(slot.begin(), slot.end(), "RGD835") != slot.end())
          << m->code;
  }
  EXPECT_TRUE(offered(db, "FLX9895-DM"));
  EXPECT_FALSE(offered(db, "FLX9540-DM"));  // Tango + RGD525: the default run's choice before
  EXPECT_FALSE(offered(default_material_database(), "FLX9540-DM"));  // the profile loads the same pair
  const MaterialDatabase any = default_material_database().with_loaded_resins({"any"}, "resins");
  EXPECT_TRUE(offered(any, "FLX9540-DM"));  // no state: every grade
  EXPECT_GT(any.printable().size(), 100u);
  // A three-resin grade (Tango + RGD515 + RGD535) on two slots: never, even with two of its resins loaded.
  const MaterialDatabase two = default_material_database().with_loaded_resins({"FLX930", "RGD515"}, "resins");
  EXPECT_FALSE(offered(two, "FLX95540-DM"));
}

TEST(PrinterState, ASingleResinPrinterOffersThatResinAlone) {
  const MaterialDatabase one = default_material_database().with_loaded_resins({"RGD835"}, "resins");
  ASSERT_EQ(one.printable().size(), 1u);
  EXPECT_EQ(one.printable().front()->code, "RGD835");
}

TEST(PrinterState, ABadStateNamesTheFieldAndTheCode) {
  const MaterialDatabase& db = default_material_database();
  const auto refuses = [&](const std::vector<std::string>& resins, const std::string& names) {
    try {
      db.with_loaded_resins(resins, "--resins");
      ADD_FAILURE() << names;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
    }
  };
  refuses({"NOPE", "RGD835"}, "--resins[0]: 'NOPE' is not in the materials database");
  refuses({"FLX9895-DM", "RGD835"}, "--resins[0]: 'FLX9895-DM' is a digital material");
  refuses({"RGD835", "RGD835"}, "--resins[1]: 'RGD835' is loaded twice");
  refuses({"FLX930", "RGD835", "RGD525"}, "--resins: 3 resins (expected 1 .. 2");
  try {
    tango_vero().check_jettable(db.at("FLX9540-DM"), "fin.material");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("needs FLX930 or FLX980 + RGD525, and the printer has FLX930 + RGD835"),
        std::string::npos)
        << e.what();
  }
}

// A grade whose range holds the target at about the design's thickness swims faster than the softest
// grade printed more than twice as thick (its areal mass and its stiffness both move away).
TEST(PrinterState, SpeedRankingPrefersTheGradeThatHoldsTheTargetNearTheDesignsThickness) {
  const MaterialDatabase& db = tango_vero();
  const FinDesign design =
      read_design_file(FINFORGE_SOURCE_DIR "/examples/printed_fin.json", &db);  // 13 MPa, 1 mm
  MatchReport report = rank_materials(db, design.fin.material.youngs_modulus_pa);
  MatchOptions options;
  options.fastest = true;
  options.threads = 2;
  predict_matches(db, design, options, report);
  const MaterialMatch& top = report.matches.front();
  EXPECT_TRUE(top.material->code == "FLX9895-DM" || top.material->code == "FLX9885-DM") << top.material->code;
  EXPECT_LT(top.printed_thickness_m, 1.2e-3);
  const auto soft = std::find_if(report.matches.begin(), report.matches.end(),
                                 [](const MaterialMatch& m) { return m.material->code == "FLX930"; });
  ASSERT_NE(soft, report.matches.end());
  EXPECT_GT(soft->printed_thickness_m, 2.0 * top.printed_thickness_m);
  EXPECT_GT(top.predicted->nominal_cm_s, soft->predicted->nominal_cm_s * 1.05);
  // Every match prints at a grid thickness the printer makes.
  for (const MaterialMatch& m : report.matches) {
    EXPECT_GE(m.printed_thickness_m, db.printer().min_feature_m - 1e-12);
    EXPECT_NEAR(m.printed_thickness_m / 0.05e-3, std::round(m.printed_thickness_m / 0.05e-3), 1e-6);
  }
  // The stiffness ranking (the paper's rule) is kept as the default and still offers only jettable grades.
  MatchReport by_stiffness = rank_materials(db, design.fin.material.youngs_modulus_pa);
  predict_matches(db, design, MatchOptions{}, by_stiffness);
  EXPECT_EQ(by_stiffness.ranking, "stiffness reached at a printable thickness, then its spread");
  EXPECT_EQ(by_stiffness.matches.size(), report.matches.size());
}

}  // namespace
}  // namespace finforge
