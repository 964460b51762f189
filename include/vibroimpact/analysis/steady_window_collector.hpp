// SPDX-License-Identifier: MIT
#pragma once
// What the steady-state measures and the run's plausibility checks need from a time series
// that is streamed to disk (SimulateOptions::on_timeseries_row) instead of kept in memory,
// gathered row by row in memory bounded independent of the run's length:
//   - the rows of the planned steady window (the last RunMeasureOptions::steady_fraction of
//     the planned duration, after any frequency ramp, plus one period of margin), kept in a
//     ring of at most kMaxRows rows. When the window holds more rows than that, every
//     stride-th row is kept, stride = ceil(window rows / kMaxRows): the spectra's sampling
//     rate becomes sample_rate / stride (Nyquist frequency sample_rate / (2 stride)), with
//     no anti-alias filter, and peaks between the kept rows are missed. A run that ends
//     early keeps its last rows (the ring), so its window is still covered.
//   - the whole run's largest w1 and largest penetration w2 - w1 (RunExtremes).
// With stride 1 (every example case) finish() holds exactly the rows of the window that the
// full series holds, and steady_state_measures() on it gives the same numbers.
#include <cstddef>
#include <vector>

#include "vibroimpact/analysis/plausibility.hpp"
#include "vibroimpact/analysis/run_measures.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

class SteadyWindowCollector {
 public:
  static constexpr std::size_t kMaxRows = 32768;  // rows kept at most (72 bytes each: 2.25 MiB), 1

  /// The run is planned over [0, planned_end_s] with rows every 1 / sample_rate_hz (0: every
  /// step; then rows are kept at least window / kMaxRows seconds apart).
  SteadyWindowCollector(const Case& c, double planned_end_s, double sample_rate_hz,
                        const RunMeasureOptions& options = {});
  void add(const TimeSeriesRow& row);
  std::size_t stride() const { return stride_; }
  const RunExtremes& extremes() const { return extremes_; }
  /// The kept rows, in time order (call once, after the last row).
  TimeSeries finish();

 private:
  std::size_t stride_ = 1;
  double keep_from_s_ = 0.0;    // rows before this are not kept
  double min_spacing_s_ = 0.0;  // sample_rate 0: least time between kept rows, s
  double last_kept_s_ = -1e300;
  std::size_t row_index_ = 0;   // rows seen from keep_from_s_ on
  TimeSeries ring_;  // the kept rows, columns filled as a ring, oldest at ring_start_
  std::size_t ring_start_ = 0;
  RunExtremes extremes_;
};

}  // namespace vibroimpact
