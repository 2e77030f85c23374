#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_support.h"

namespace finforge {
namespace {

using testing_support::read_text;
using testing_support::run_finforge;
using testing_support::scratch_dir;

TEST(CliMaterials, ListShowsEveryMaterialWithItsProvenance) {
  const auto r = run_finforge("materials list");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* s :
       {"RGD835", "VeroWhitePlus", "FLX930", "derived", "published (second-hand)", "estimated"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  const auto j = nlohmann::json::parse(run_finforge("materials list --json").out);
  EXPECT_GE(j["materials"].size(), 20u);
}

TEST(CliMaterials, MatchJsonHasTheDocumentedKeys) {
  const auto r = run_finforge("materials match --modulus 1.9GPa --top 3 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["target_modulus_mpa"].get<double>(), 1900.0);
  ASSERT_EQ(j["matches"].size(), 3u);
  for (const char* key : {"code", "name", "e_min_mpa", "e_max_mpa", "contains_target", "log_distance"})
    EXPECT_TRUE(j["matches"][0].contains(key)) << key;
  EXPECT_TRUE(j["matches"][0]["contains_target"].get<bool>());
}

TEST(CliMaterials, MatchWithADesignPredictsSpeedsAndThickness) {
  const auto r = run_finforge("materials match --modulus 13MPa --design " FINFORGE_SOURCE_DIR
                              "/examples/printed_fin.json --top 2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto m = nlohmann::json::parse(r.out)["matches"][0];
  // Stiffness first: the best material reaches the design's K at a printable thickness.
  EXPECT_TRUE(m["reaches_target_stiffness"].get<bool>());
  EXPECT_GE(m["printed_thickness_mm"].get<double>(), 0.6);
  EXPECT_FALSE(nlohmann::json::parse(r.out).contains("warning"));
  const auto& v = m["predicted_speed_cm_s"];
  EXPECT_LE(v["min"].get<double>(), v["nominal"].get<double>());
  EXPECT_LE(v["nominal"].get<double>(), v["max"].get<double>());
}

TEST(CliMaterials, FarTargetStillAnswersWithAWarning) {
  // The stiffest the loaded FLX930 + RGD835 jet is VeroWhitePlus; over every grade, RGD525.
  const auto r = run_finforge("materials match --modulus 50GPa --top 1");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("RGD835"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("warning: no material's range contains"), std::string::npos) << r.err;
  const auto any = run_finforge("materials --resins any match --modulus 50GPa --top 1");
  EXPECT_EQ(any.status, 0);
  EXPECT_NE(any.out.find("RGD525"), std::string::npos) << any.out;
}

TEST(CliMaterials, ApplyWritesADesignThatSimulates) {
  const auto dir = scratch_dir("apply");
  const auto out = (dir / "printable.json").string();
  const auto r = run_finforge(
      "materials apply " FINFORGE_SOURCE_DIR "/examples/printed_fin.json --material FLX9885-DM --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto d = nlohmann::json::parse(read_text(out));
  EXPECT_EQ(d["fin"]["material"], "FLX9885-DM");
  EXPECT_EQ(run_finforge("simulate " + out + " --duration 2s").status, 0);
}

struct BadMaterialsInput {
  std::string args;
  std::string names;
};

void PrintTo(const BadMaterialsInput& b, std::ostream* os) {
  *os << b.args;
}

class CliMaterialsBadInput : public testing::TestWithParam<BadMaterialsInput> {};

TEST_P(CliMaterialsBadInput, OneLineErrorExitTwoNothingWritten) {
  const auto dir = scratch_dir("materials_bad");
  {
    std::ofstream bad(dir / "bad_db.json");
    bad << R"({"format": "finforge-materials-2", "materials": [{"code": "X", "name": "x", "kind": "base",
      "youngs_modulus_mpa": {"min": 5, "max": 1, "provenance": "published", "status": "verified", "source": "s"}}]})";
  }
  std::string args = GetParam().args;
  const std::string token = "DIR";
  if (const auto at = args.find(token); at != std::string::npos) args.replace(at, token.size(), dir.string());
  const auto r = run_finforge(args);
  EXPECT_ONE_LINE_ERROR(r, GetParam().names);
  EXPECT_FALSE(std::filesystem::exists(dir / "out.json"));
}

INSTANTIATE_TEST_SUITE_P(
    EveryKind, CliMaterialsBadInput,
    testing::Values(
        BadMaterialsInput{"materials show NOPE", "CODE: 'NOPE' is not in the materials database"},
        BadMaterialsInput{"materials match --modulus 8cm", "--modulus: '8cm' is not a pressure"},
        BadMaterialsInput{"materials match --modulus -2GPa", "--modulus: '-2GPa' is not positive"},
        BadMaterialsInput{"materials --database DIR/bad_db.json list", "(X).youngs_modulus_mpa.max: 1"},
        BadMaterialsInput{"materials match --modulus 1GPa --robust", "--robust"},
        BadMaterialsInput{"materials apply " FINFORGE_SOURCE_DIR
                          "/examples/printed_fin.json --material NOPE --out DIR/out.json",
                          "--material: 'NOPE'"},
        BadMaterialsInput{"materials apply " FINFORGE_SOURCE_DIR
                          "/examples/printed_fin.json --material RGD835 --keep-stiffness --out DIR/out.json",
                          "below the printer's minimum feature"}));

// The printer's state: --resins offers, chooses and exports only what the loaded resins jet.
TEST(CliMaterials, ResinsOfferOnlyJettableGradesAndRefuseBadStates) {
  const auto r = run_finforge("materials --resins FLX930,RGD835 match --modulus 13MPa --top 200 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto matches = nlohmann::json::parse(r.out)["matches"];
  ASSERT_GE(matches.size(), 10u);
  for (const auto& m : matches) {
    const std::string code = m["code"];
    // Tango + VeroWhitePlus grades, TangoPlus and VeroWhitePlus: never RGD525, RGD515/535 or VeroClear
    // blends.
    EXPECT_TRUE(code.rfind("FLX98", 0) == 0 || code.rfind("RGD84", 0) == 0 || code.rfind("RGD85", 0) == 0 ||
                code == "FLX930" || code == "RGD835")
        << code;
  }
  const auto one = run_finforge("materials --resins RGD835 match --modulus 2GPa --top 200 --json");
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(nlohmann::json::parse(one.out)["matches"].size(), 1u);  // a single-material printer
  EXPECT_ONE_LINE_ERROR(run_finforge("materials --resins NOPE,RGD835 match --modulus 1GPa"),
                        "--resins[0]: 'NOPE' is not in the materials database");
  EXPECT_ONE_LINE_ERROR(run_finforge("materials --resins FLX930,RGD835,RGD525 match --modulus 1GPa"),
                        "--resins: 3 resins (expected 1 .. 2");
  EXPECT_ONE_LINE_ERROR(run_finforge("materials --resins FLX930,FLX9895-DM match --modulus 1GPa"),
                        "is a digital material");
  EXPECT_ONE_LINE_ERROR(run_finforge("materials --resins FLX930, match --modulus 1GPa"), "has an empty code");
}

TEST(CliMaterials, ExportRefusesWhatTheLoadedResinsCannotJet) {
  const auto dir = scratch_dir("cli_resins_export");
  const auto design = (dir / "fin.json").string();
  std::ofstream(design) << R"({"fin": {"material": "FLX9540-DM", "thickness_mm": 1.5}})";
  const auto out = (dir / "fin.3mf").string();
  const auto blade = run_finforge("export " + design + " --resins FLX930,RGD835 --out " + out);
  EXPECT_ONE_LINE_ERROR(blade,
                        "'FLX9540-DM' needs FLX930 or FLX980 + RGD525, and the printer has FLX930 + RGD835");
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto other_pair = run_finforge("export " + design + " --resins FLX930,RGD525 --out " + out);
  EXPECT_EQ(other_pair.status, 0) << other_pair.err;
  EXPECT_ONE_LINE_ERROR(
      run_finforge("export " + design + " --resins FLX930,RGD525 --tab-material RGD835 --out " +
                   (dir / "tab.3mf").string()),
      "--tab-material: 'RGD835' needs RGD835");
  // No tab resin named and the profile's RGD835 not loaded: the stiffest loaded resin, RGD525.
  EXPECT_NE(other_pair.out.find("tab"), std::string::npos) << other_pair.out;
  EXPECT_NE(other_pair.out.find("RGD525"), std::string::npos) << other_pair.out;
  EXPECT_EQ(other_pair.out.find("RGD835"), std::string::npos) << other_pair.out;
}

}  // namespace
}  // namespace finforge
