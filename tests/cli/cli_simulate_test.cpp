#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "support/cli_support.h"

namespace finforge {
namespace {

using testing_support::line_count;
using testing_support::read_text;
using testing_support::run_finforge;
using testing_support::scratch_dir;

TEST(CliSimulate, JsonHasEveryDocumentedKey) {
  const auto r = run_finforge("simulate --json --duration 3s");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"valid", "mean_speed_cm_s", "steady_speed_cm_s", "fin_stiffness_n_m", "lateral_drift_cm",
        "heading_change_deg", "peak_servo_torque_n_m", "mean_servo_power_w"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["valid"].get<bool>());
  EXPECT_GT(j["mean_speed_cm_s"].get<double>(), 0.0);
}

TEST(CliSimulate, FlagsOverrideTheDesignFile) {
  const auto base =
      run_finforge("simulate " FINFORGE_SOURCE_DIR "/examples/paper_fin.json --json --duration 3s");
  ASSERT_EQ(base.status, 0) << base.err;
  const auto stiff = run_finforge("simulate " FINFORGE_SOURCE_DIR
                                  "/examples/paper_fin.json --json --duration 3s --modulus 7.6GPa");
  ASSERT_EQ(stiff.status, 0) << stiff.err;
  const double k_base = nlohmann::json::parse(base.out)["fin_stiffness_n_m"].get<double>();
  const double k_stiff = nlohmann::json::parse(stiff.out)["fin_stiffness_n_m"].get<double>();
  EXPECT_NEAR(k_base, 1.336e-3, 1e-6);  // the paper fin: 1.9 GPa at the 0.3 mm convention
  EXPECT_NEAR(k_stiff / k_base, 4.0, 1e-9);
}

TEST(CliSimulate, WritesTheTrajectory) {
  const auto dir = scratch_dir("trajectory");
  const auto path = dir / "run.csv";
  const auto r = run_finforge("simulate --duration 1s --segments 4 --trajectory " + path.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = read_text(path);
  EXPECT_EQ(line_count(csv), 252);  // header, t = 0, every 4 ms step
  EXPECT_NE(csv.find("seg3_yaw_rad,joint3_angle_rad\n"), std::string::npos);
  EXPECT_NE(r.out.find("mean speed"), std::string::npos);
}

struct BadInput {
  const char* args;
  const char* names;  // what the one-line error must mention
};

void PrintTo(const BadInput& b, std::ostream* os) {
  *os << b.args;
}

class CliBadInput : public testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, OneLineErrorExitTwoNothingWritten) {
  const auto dir = scratch_dir("bad");
  const auto path = dir / "t.csv";
  const auto r = run_finforge(std::string("simulate ") + GetParam().args + " --trajectory " + path.string());
  EXPECT_ONE_LINE_ERROR(r, GetParam().names);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

INSTANTIATE_TEST_SUITE_P(
    EveryKind, CliBadInput,
    testing::Values(BadInput{"--modulus -1GPa", "--modulus: -1"}, BadInput{"--modulus 0GPa", "--modulus: 0"},
                    BadInput{"--modulus 8cm", "--modulus: '8cm' is not a pressure"},
                    BadInput{"--length -3cm", "--length: -3"}, BadInput{"--height 0mm", "--height: 0"},
                    BadInput{"--thickness 0mm", "--thickness: 0"}, BadInput{"--segments 0", "--segments: 0"},
                    BadInput{"--segments 51", "--segments: 51"},
                    BadInput{"--segments three", "--segments: 'three'"}, BadInput{"--dt 0ms", "--dt: 0"},
                    BadInput{"--dt 25ms", "--dt: 25"}, BadInput{"--duration 0s", "--duration: 0"},
                    BadInput{"--dt 3Hz", "--dt"}, BadInput{"--frequency 1s", "--frequency"},
                    BadInput{"--amplitude 15", "no unit"}, BadInput{"--hydro cfd", "--hydro: 'cfd'"},
                    BadInput{"--modulus ''", "--modulus: ''"},
                    BadInput{FINFORGE_SOURCE_DIR "/tests/data/malformed.json", "malformed JSON"},
                    BadInput{FINFORGE_SOURCE_DIR "/tests/data/unknown_key.json",
                             "fin.lenght_cm: unknown key"},
                    BadInput{"/nonexistent/design.json", "cannot be read"}));

TEST(CliHelp, ShowsEveryOptionWithItsDefaultAndUnit) {
  const auto r = run_finforge("simulate --help");
  EXPECT_EQ(r.status, 0);
  for (const char* text :
       {"--modulus", "1.9GPa", "--length", "8cm", "--thickness", "1mm", "--segments", "--frequency", "0.9Hz",
        "--amplitude", "15deg", "--bias", "--duration", "10s", "--dt", "4ms", "--json", "--trajectory"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
}

TEST(CliHelp, UnknownCommandIsAnError) {
  const auto r = run_finforge("swim");
  EXPECT_EQ(r.status, 2);
}

}  // namespace
}  // namespace finforge
