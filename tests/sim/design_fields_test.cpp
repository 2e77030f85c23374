// The design file's field table: every row is read, written, range-checked and documented from the one
// table, the genes and the calibratable coefficients are its rows, and docs/commands.md's table of
// design numbers is the table's own (it cannot drift: this test prints the text to paste when it does).
#include "sim/design_fields.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "sim/calibration.h"
#include "sim/design_io.h"

namespace finforge {
namespace {

std::string text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// docs/commands.md's table, as the field table gives it.
std::string documented_table() {
  std::ostringstream o;
  o << "| field | unit | range | default | also |\n|---|---|---|---|---|\n";
  const FinDesign defaults;
  for (const DesignField& f : design_fields()) {
    const double d =
        f.integer != nullptr ? f.integer(const_cast<FinDesign&>(defaults)) : f.get(defaults) * file_per_si(f);
    std::string also;
    if ((f.flags & kFieldGene) != 0) also += "gene";
    if ((f.flags & kFieldCalibratable) != 0) also += std::string(also.empty() ? "" : ", ") + "calibratable";
    if ((f.flags & kFieldMaterial) != 0)
      also += std::string(also.empty() ? "" : ", ") + "from the material's code";
    o << "| `" << f.name() << "` | " << (f.unit[0] ? f.unit : "-") << " | "
      << (f.expected != nullptr ? std::string(f.expected) : text(f.min) + " .. " + text(f.max)) << " | "
      << text(d) << " | " << (also.empty() ? "-" : also) << " |\n";
  }
  return o.str();
}

TEST(DesignFields, TheDocsTableIsTheFieldTable) {
  std::ifstream in(FINFORGE_SOURCE_DIR "/docs/commands.md");
  std::stringstream docs;
  docs << in.rdbuf();
  const std::string expected = documented_table();
  EXPECT_NE(docs.str().find(expected), std::string::npos)
      << "docs/commands.md should hold, under \"The design file\", exactly:\n"
      << expected;
}

TEST(DesignFields, EveryRowIsWrittenAndReadBackAndEveryOutOfRangeValueIsRefusedNamingIt) {
  FinDesign design;
  // Every row at a value of its own, inside its range (so the round trip cannot pass by the defaults).
  for (const DesignField& f : design_fields()) {
    if (f.integer != nullptr) {
      f.integer(design) = static_cast<int>(f.min) + 1;
      continue;
    }
    const double lo = f.min, hi = f.max;
    // A decimal a file would hold, in SI as the reader makes it from that file value.
    const double file_value = std::round((lo + 0.37 * (hi - lo)) * 1e6) / 1e6;
    f.value(design) = file_value * f.si_per_file;
  }
  design.body.sway_added_mass_coefficient = design.body.surge_added_mass_coefficient + 0.5;
  design.simulation.duration_s = 5.0;  // within the step count's limit
  const nlohmann::json written = design_to_json(design);
  const FinDesign back = design_from_json(written, "d.json", nullptr);
  for (const DesignField& f : design_fields()) {
    ASSERT_TRUE(written.at(f.section).contains(f.key)) << f.name();
    if (f.integer != nullptr)
      EXPECT_EQ(f.integer(const_cast<FinDesign&>(back)), f.integer(design)) << f.name();
    else
      EXPECT_EQ(f.get(back), f.get(design)) << f.name();
  }
  for (const DesignField& f : design_fields()) {
    nlohmann::json bad = written;
    const double out = f.max + (f.max - f.min) + 1.0;
    bad[f.section][f.key] =
        f.integer != nullptr ? nlohmann::json(static_cast<int>(out)) : nlohmann::json(out);
    try {
      design_from_json(bad, "d.json", nullptr);
      ADD_FAILURE() << f.name() << " accepted out of range";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(f.name() + ": "), std::string::npos) << e.what();
    }
  }
}

TEST(DesignFields, TheGenesAndTheCalibratableCoefficientsAreRowsOfTheTable) {
  const std::vector<std::string>& keys = calibratable_coefficients();
  EXPECT_EQ(keys.size(), 6u);  // drag, yaw drag, thrust, modulus, damping, percolation
  for (const std::string& k : keys) {
    FinDesign d;
    set_coefficient(d, k, 0.5);
    EXPECT_EQ(coefficient(d, k, "k"), 0.5) << k;
    EXPECT_TRUE(coefficient_in_range(k, 0.5)) << k;
  }
  EXPECT_FALSE(coefficient_in_range("modulus_factor", 11.0));  // the row's own range
  EXPECT_THROW(coefficient(FinDesign{}, "mass_kg", "k"), InputError);
  for (const DesignField* f : design_fields_with(kFieldGene))
    EXPECT_TRUE(std::string(f->section) == "fin" || std::string(f->section) == "gait") << f->name();
}

TEST(DesignFields, TheDefaultDesignWritesWhatItWroteBeforeTheTable) {
  // The paper's rectangle: the keys of every section, and no optional one (calibration factors, shape).
  const nlohmann::json j = design_to_json(FinDesign{});
  EXPECT_FALSE(j["fin"].contains("modulus_factor"));
  EXPECT_FALSE(j["fin"].contains("damping_scale"));
  EXPECT_FALSE(j["fin"].contains("poisson_ratio"));
  EXPECT_FALSE(j["fin"].contains("tip_thickness_mm"));
  EXPECT_EQ(j["fin"].size(), 7u);  // length, height, thickness, modulus, density, segments, damping time
  EXPECT_EQ(j["gait"].size(), 6u);
  EXPECT_EQ(j["body"].size(), 11u);
  EXPECT_EQ(j["water"].size(), 2u);
  EXPECT_EQ(j["simulation"].size(), 4u);  // with hydro_forces
  EXPECT_EQ(j["fin"]["length_cm"].get<double>(), 8.0);
  EXPECT_NEAR(j["gait"]["amplitude_deg"].get<double>(), 15.0,
              1e-9);  // the default is 0.2618 rad, about 15 deg
}

}  // namespace
}  // namespace finforge
