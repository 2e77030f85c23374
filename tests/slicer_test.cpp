// A real consumer of the files: PrusaSlicer's command line (Debian package prusa-slicer, installed by
// scripts/setup.sh). Without it these tests fail loudly; FINFORGE_SKIP_SLICER=1 turns that into a skip.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "fin_export.h"
#include "test_files.h"

namespace finforge {
namespace {

using testing_support::scratch_dir;

struct Output {
  int status = -1;
  std::string text;
};

Output run(const std::string& command) {
  Output o;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return o;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) o.text.append(buffer.data(), n);
  const int raw = ::pclose(pipe);
  o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return o;
}

bool slicer_present() {
  return run("command -v prusa-slicer").status == 0;
}

#define REQUIRE_SLICER()                                                                                   \
  do {                                                                                                     \
    if (!slicer_present()) {                                                                               \
      if (std::getenv("FINFORGE_SKIP_SLICER") != nullptr) GTEST_SKIP() << "PRUSA-SLICER NOT INSTALLED";    \
      FAIL() << "prusa-slicer is not installed: run scripts/setup.sh (or FINFORGE_SKIP_SLICER=1 to skip)"; \
    }                                                                                                      \
  } while (0)

void expect_sliceable(const std::filesystem::path& file) {
  const Output info = run("timeout 120 prusa-slicer --info " + file.string());
  EXPECT_EQ(info.status, 0) << info.text;
  EXPECT_NE(info.text.find("manifold = yes"), std::string::npos) << info.text;
  EXPECT_EQ(info.text.find("manifold = no"), std::string::npos) << info.text;
  const auto gcode = file.parent_path() / (file.stem().string() + ".gcode");
  const Output slice =
      run("timeout 300 prusa-slicer --export-gcode " + file.string() + " -o " + gcode.string());
  EXPECT_EQ(slice.status, 0) << slice.text;
  ASSERT_TRUE(std::filesystem::exists(gcode)) << slice.text;
  EXPECT_GT(std::filesystem::file_size(gcode), 10000u);
}

FinDesign printed_fin() {
  FinDesign d;
  d.fin.material_code = "FLX9885-DM";
  return d;
}

TEST(Slicer, AcceptsAndSlicesTheStl) {
  REQUIRE_SLICER();
  const auto dir = scratch_dir("slicer_stl");
  ExportOptions o;
  parse_holes("2x2mm@10mm", "--holes", o.tab);
  export_stl(printed_fin(), o, default_material_database(), (dir / "fin.stl").string(), false);
  expect_sliceable(dir / "fin.stl");
}

TEST(Slicer, AcceptsAndSlicesThe3mf) {
  REQUIRE_SLICER();
  const auto dir = scratch_dir("slicer_3mf");
  ExportOptions o;
  parse_holes("2x2mm@10mm", "--holes", o.tab);
  export_3mf({printed_fin()}, o, default_material_database(), (dir / "fin.3mf").string());
  expect_sliceable(dir / "fin.3mf");
}

}  // namespace
}  // namespace finforge
