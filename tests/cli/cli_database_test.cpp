// --database reaches every command that picks or reads a material: a small catalogue changes what a
// printable evolve, a whole run and trials next choose (they once used the embedded one whatever was given).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "support/cli_support.h"

namespace finforge {
namespace {

using testing_support::read_text;
using testing_support::run_finforge;
using testing_support::scratch_dir;

const std::string kSmall = FINFORGE_SOURCE_DIR "/tests/data/small_database.json";
const std::set<std::string> kSmallCodes = {"RGD835", "FLX930", "FLX980", "FLX9895-DM"};

std::string material_of(const std::filesystem::path& design) {
  return nlohmann::json::parse(read_text(design))["fin"].value("material", "");
}

TEST(CliDatabase, APrintableEvolvePicksFromTheGivenDatabase) {
  const auto dir = scratch_dir("db_evolve");
  const std::string common =
      "evolve " FINFORGE_SOURCE_DIR
      "/examples/printable_ga.json --runs 1 --generations 2 --population 8 --quiet --out ";
  const auto embedded = run_finforge(common + (dir / "embedded").string());
  ASSERT_EQ(embedded.status, 0) << embedded.err;
  const auto small = run_finforge(common + (dir / "small").string() + " --database " + kSmall);
  ASSERT_EQ(small.status, 0) << small.err;
  const std::string e = material_of(dir / "embedded" / "best_design.json");
  const std::string s = material_of(dir / "small" / "best_design.json");
  EXPECT_EQ(kSmallCodes.count(e), 0u) << e;  // the embedded run found a grade the small catalogue lacks
  EXPECT_EQ(kSmallCodes.count(s), 1u) << s;
}

TEST(CliDatabase, TrialsNextChoosesAmongTheGivenDatabasesMaterials) {
  const auto dir = scratch_dir("db_next");
  const std::string common =
      "trials next " FINFORGE_SOURCE_DIR "/examples/trials/calibrated_lab.json --fins 2 --out ";
  const auto embedded = run_finforge(common + (dir / "embedded").string());
  ASSERT_EQ(embedded.status, 0) << embedded.err;
  const auto small = run_finforge(common + (dir / "small").string() + " --database " + kSmall);
  ASSERT_EQ(small.status, 0) << small.err;
  const auto codes = [](const std::filesystem::path& next) {
    std::set<std::string> out;
    const auto j = nlohmann::json::parse(read_text(next));
    for (const auto& c : j["candidates"]) out.insert(c["material"].get<std::string>());
    return out;
  };
  const auto e = codes(dir / "embedded" / "next.json"), s = codes(dir / "small" / "next.json");
  EXPECT_GT(e.size(), s.size());
  for (const auto& c : s) EXPECT_EQ(kSmallCodes.count(c), 1u) << c;
}

TEST(CliDatabase, ARunUsesOneDatabaseInEveryStage) {
  const auto dir = scratch_dir("db_run");
  nlohmann::json p = nlohmann::json::parse(read_text(FINFORGE_SOURCE_DIR "/examples/pipeline_default.json"));
  p["experiment"]["runs"] = 1;
  p["experiment"]["generations"] = 2;
  p["database"] = {{"materials_file", kSmall}};
  const auto file = (dir / "pipeline.json").string();
  std::ofstream(file) << p.dump(2);
  const auto r = run_finforge("run " + file + " --out " + (dir / "out").string() + " --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(kSmallCodes.count(material_of(dir / "out" / "match" / "printable_design.json")), 1u);
  EXPECT_EQ(kSmallCodes.count(material_of(dir / "out" / "export" / "reference_design.json")), 1u);
  const auto matches = nlohmann::json::parse(read_text(dir / "out" / "match" / "matches.json"));
  ASSERT_FALSE(matches["matches"].empty());
  for (const auto& m : matches["matches"])
    EXPECT_EQ(kSmallCodes.count(m["code"].get<std::string>()), 1u) << m["code"];
  // The flag and the key together are refused: one catalogue, said once.
  const auto both = run_finforge("run " + file + " --database " + kSmall + " --out " + (dir / "x").string());
  EXPECT_EQ(both.status, 2) << both.err;
  EXPECT_NE(both.err.find("--database"), std::string::npos) << both.err;
}

}  // namespace
}  // namespace finforge
