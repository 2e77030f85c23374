// How the pipeline, its file's messages and its report print a number: `precision` significant digits.
#pragma once

#include <sstream>
#include <string>

namespace finforge {

inline std::string number_text(double v, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

}  // namespace finforge
