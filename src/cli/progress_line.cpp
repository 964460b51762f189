// SPDX-License-Identifier: MIT
#include "progress_line.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

namespace vibroimpact::cli {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 1) return fmt::format("{:.3g} ms", s * 1e3);  // simulations are often this fast
  if (s < 10) return fmt::format("{:.1f} s", s);
  const long total = std::lround(s);
  if (total < 60) return fmt::format("{} s", total);
  if (total < 3600) return fmt::format("{} min {:02} s", total / 60, total % 60);
  return fmt::format("{} h {:02} min", total / 3600, (total % 3600) / 60);
}

ProgressLine::ProgressLine(std::string label, Options options)
    : label_(std::move(label)),
      options_(options),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(Clock::now()),
      last_print_(start_) {}

ProgressLine::~ProgressLine() { finish(); }

void ProgressLine::update(double fraction, const std::string& detail) {
  if (!options_.enabled) return;
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < options_.delay_s) return;
  const double since_last = std::chrono::duration<double>(now - last_print_).count();
  const double interval = terminal_ ? 1.0 / options_.max_updates_per_s : options_.log_interval_s;
  if (printed_ && since_last < interval) return;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const std::string eta = fraction > 1e-6 ? format_duration(elapsed * (1.0 - fraction) / fraction) : "?";
  std::string text =
      fmt::format("{}: {:5.1f} %  elapsed {}  ETA {}", label_, 100.0 * fraction, format_duration(elapsed), eta);
  if (!detail.empty()) text += "  " + detail;
  if (terminal_) {
    const std::size_t width = text.size();
    if (width < last_width_) text.append(last_width_ - width, ' ');
    std::fprintf(stderr, "\r%s", text.c_str());
    last_width_ = width;
  } else {
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  std::fflush(stderr);
  printed_ = true;
  last_print_ = now;
}

void ProgressLine::finish() {
  if (printed_ && terminal_) {
    std::fprintf(stderr, "\r%s\r", std::string(last_width_, ' ').c_str());
    std::fflush(stderr);
  }
  printed_ = false;
}

}  // namespace vibroimpact::cli
