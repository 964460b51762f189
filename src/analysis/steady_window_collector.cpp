// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/steady_window_collector.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>
#include <cmath>

namespace vibroimpact {
namespace {

std::array<std::vector<double>*, 9> columns_of(TimeSeries& s) {
  return {&s.t_s, &s.w1_m, &s.w2_m, &s.v1_mps, &s.v2_mps, &s.m2_kg, &s.contact_force_n, &s.support_force_n,
          &s.dissipated_energy_j};
}

}  // namespace

SteadyWindowCollector::SteadyWindowCollector(const Case& c, double planned_end_s, double sample_rate_hz,
                                             const RunMeasureOptions& options) {
  const double f = c.excitation.frequency_hz;
  const double period = f > 0.0 ? 1.0 / f : 0.0;
  // steady_state_measures' window for a run that reaches planned_end_s, one period earlier.
  const double tail = std::min(options.steady_fraction * planned_end_s, planned_end_s - c.excitation.ramp_end_s());
  const double window_s = std::max(0.0, tail) + period;
  keep_from_s_ = std::max(0.0, planned_end_s - window_s);
  if (sample_rate_hz > 0.0) {
    const double rows = window_s * sample_rate_hz + 2.0;
    stride_ = static_cast<std::size_t>(std::max(1.0, std::ceil(rows / static_cast<double>(kMaxRows))));
    const auto expected = static_cast<std::size_t>(rows / static_cast<double>(stride_)) + 1;
    for (std::vector<double>* column : columns_of(ring_)) column->reserve(std::min(kMaxRows, expected));
  } else {
    min_spacing_s_ = window_s / static_cast<double>(kMaxRows);
  }
}

void SteadyWindowCollector::add(const TimeSeriesRow& row) {
  extremes_.max_w1_m = std::max(extremes_.max_w1_m, row.w1_m);
  extremes_.max_penetration_m = std::max(extremes_.max_penetration_m, row.w2_m - row.w1_m);
  extremes_.rows += 1;
  if (row.t_s < keep_from_s_) return;
  const std::size_t index = row_index_++;
  if (index % stride_ != 0) return;
  if (min_spacing_s_ > 0.0) {
    if (row.t_s < last_kept_s_ + min_spacing_s_) return;
    last_kept_s_ = row.t_s;
  }
  const double values[] = {row.t_s,   row.w1_m,           row.w2_m,           row.v1_mps,           row.v2_mps,
                           row.m2_kg, row.contact_force_n, row.support_force_n, row.dissipated_energy_j};
  const auto columns = columns_of(ring_);
  if (ring_.size() < kMaxRows) {
    for (std::size_t j = 0; j < columns.size(); ++j) columns[j]->push_back(values[j]);
  } else {
    for (std::size_t j = 0; j < columns.size(); ++j) (*columns[j])[ring_start_] = values[j];
    ring_start_ = (ring_start_ + 1) % kMaxRows;
  }
}

TimeSeries SteadyWindowCollector::finish() {
  // Oldest row first, in place: no second copy of the window.
  for (std::vector<double>* column : columns_of(ring_))
    std::rotate(column->begin(), column->begin() + static_cast<std::ptrdiff_t>(ring_start_), column->end());
  ring_start_ = 0;
  return std::move(ring_);
}

}  // namespace vibroimpact
