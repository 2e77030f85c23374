// Reading files and making scratch folders in tests.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace finforge::testing_support {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh empty folder for one test.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto p =
      std::filesystem::temp_directory_path() / ("finforge_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace finforge::testing_support
