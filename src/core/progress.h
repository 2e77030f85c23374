// Progress of a long step for the people waiting on it: "LABEL: DONE/TOTAL UNIT, RATE UNIT/s, LEFT s left".
// Knows nothing of what is counted; the numbers of the step never depend on it.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>

namespace finforge {

class ProgressMeter {
 public:
  // `final` is true for a batch's last count: a terminal ends its rewritten line there.
  using Sink = std::function<void(const std::string& line, bool final)>;

  // Prints at most every `interval_s` seconds, and a batch's last count once anything has printed or the
  // batch took longer than that: a quick step prints nothing.
  ProgressMeter(std::string label, std::string unit, Sink sink, double interval_s = 2.0);

  // DONE of TOTAL finished, from any thread; called once per item, DONE counting 1 .. TOTAL. A count
  // below the last one starts a new batch (the rate and the time left restart with it).
  void operator()(std::size_t done, std::size_t total);

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_, unit_;
  Sink sink_;
  double interval_s_;
  std::mutex mutex_;
  Clock::time_point batch_start_, last_print_;
  std::size_t last_done_ = 0;
  bool printed_ = false;
};

// A sink for stderr: on a terminal one line rewritten in place, else plain lines.
ProgressMeter::Sink stderr_progress_sink();

}  // namespace finforge
