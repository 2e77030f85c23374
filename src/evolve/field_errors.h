// The one-line errors of experiment files, shared by the experiment's readers: "field: value is out
// of range (expected ...)", and numbers formatted as the file wrote them.
#pragma once

#include <sstream>
#include <string>

#include "core/error.h"

namespace finforge::field_errors {

[[noreturn]] inline void reject(const std::string& field, const std::string& value,
                                const std::string& expected) {
  throw InputError(field + ": " + value + " is out of range (expected " + expected + ")");
}

inline std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace finforge::field_errors
