// The one user-facing error type. Every layer throws it for bad input; the CLI prints what() and exits
// with status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace finforge {

// Names the field, the value and what was expected, on one line.
// A message over kMaxMessageChars keeps its start (the field) and its end (what was expected) and says
// how much was cut: a huge value quoted anywhere never makes a megabyte message.
class InputError : public std::runtime_error {
 public:
  static constexpr std::size_t kMaxMessageChars = 2000;
  explicit InputError(const std::string& message) : std::runtime_error(bounded(message)) {}
  explicit InputError(const char* message) : InputError(std::string(message)) {}

 private:
  static std::string bounded(const std::string& message) {
    if (message.size() <= kMaxMessageChars) return message;
    const std::size_t head = 1200, tail = 700;
    return message.substr(0, head) + " ... (" + std::to_string(message.size() - head - tail) +
           " characters cut) ... " + message.substr(message.size() - tail);
  }
};

}  // namespace finforge
