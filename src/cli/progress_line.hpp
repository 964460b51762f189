// SPDX-License-Identifier: MIT
#pragma once
// A progress line with ETA on stderr for long commands (simulate, sweep, ...).
// Silent for the first `delay_s` (short runs print nothing), then updated at most
// `max_updates_per_s` times a second: in place ("\r") on a terminal, as plain lines at most
// every 5 s otherwise (logs stay readable). finish() clears the line.
#include <chrono>
#include <string>

namespace vibroimpact::cli {

class ProgressLine {
 public:
  struct Options {
    bool enabled = true;             // false: never print (--quiet)
    double delay_s = 1.0;            // print nothing before this much wall time has passed
    double max_updates_per_s = 4.0;  // terminal refresh rate
    double log_interval_s = 5.0;     // interval between lines when stderr is not a terminal
  };

  ProgressLine(std::string label, Options options);
  explicit ProgressLine(std::string label) : ProgressLine(std::move(label), Options{}) {}
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// `fraction` of the work done, in [0, 1]; `detail` is appended (e.g. "t = 3.2 s").
  void update(double fraction, const std::string& detail = {});
  /// Clears the line (terminal) if anything was printed. Idempotent.
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  Options options_;
  bool terminal_ = false;
  bool printed_ = false;
  std::size_t last_width_ = 0;
  Clock::time_point start_;
  Clock::time_point last_print_;
};

/// "1 h 02 min", "3 min 05 s", "12 s", "0.4 s"
std::string format_duration(double seconds);

}  // namespace vibroimpact::cli
