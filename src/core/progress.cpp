#include "core/progress.h"

#include <unistd.h>

#include <cstdio>
#include <sstream>

namespace finforge {

ProgressMeter::ProgressMeter(std::string label, std::string unit, Sink sink, double interval_s)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      sink_(std::move(sink)),
      interval_s_(interval_s),
      batch_start_(Clock::now()),
      last_print_(batch_start_) {}

void ProgressMeter::operator()(std::size_t done, std::size_t total) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const Clock::time_point now = Clock::now();
  if (done <= last_done_) batch_start_ = last_print_;  // a new batch: it began when the last one ended
  last_done_ = done;
  const bool final = done >= total;
  const double elapsed = std::chrono::duration<double>(now - batch_start_).count();
  const bool due = std::chrono::duration<double>(now - last_print_).count() >= interval_s_;
  // A step quicker than the interval prints nothing: a progress line is for a wait.
  if (final ? !(printed_ || elapsed >= interval_s_) : !due) {
    if (final) last_print_ = now;
    return;
  }
  last_print_ = now;
  printed_ = true;
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(0);
  s << label_ << ": " << done << "/" << total << " " << unit_ << ", " << rate << " " << unit_ << "/s";
  if (!final && rate > 0) s << ", " << (total - done) / rate << " s left";
  if (final) s.precision(1), s << ", " << elapsed << " s";
  sink_(s.str(), final);
}

ProgressMeter::Sink stderr_progress_sink() {
  const bool terminal = isatty(fileno(stderr)) != 0;
  return [terminal](const std::string& line, bool final) {
    if (terminal)
      std::fprintf(stderr, "\r%s\033[K%s", line.c_str(), final ? "\n" : "");
    else
      std::fprintf(stderr, "%s\n", line.c_str());
  };
}

}  // namespace finforge
