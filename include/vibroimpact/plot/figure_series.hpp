// SPDX-License-Identifier: MIT
#pragma once
// What the simulation figures draw, gathered row by row while the run produces its time
// series, in memory independent of the run's length (with SimulateOptions::on_timeseries_row).
//
// The figures need (simulation_figures.hpp): whole-run curves of w1, w2, m2, F, R, E (drawn
// min/max per pixel column), the raw rows of the zoom windows (the last
// PlotOptions::zoom_periods periods, the first PlotOptions::mass_zoom_s seconds), and the
// frame's phase portrait over the last PlotOptions::steady_fraction of the run. The collector
// keeps
//   - per time bucket (kBuckets over the planned run, several per pixel column), the rows
//     holding the minimum and the maximum of each of those six quantities: a line through
//     them covers, per column, the same pixels as the full series;
//   - every row of the zoom windows (a ring buffer of the last periods, the first seconds);
//   - the phase portrait thinned on a pixel grid (curve_thinning.hpp) and the once-per-period
//     states, from the planned steady window on.
// finish() merges the kept rows (sorted, without duplicates) into a TimeSeries that the
// figure code draws exactly as it would draw the full one.
#include <cstddef>
#include <optional>
#include <vector>

#include "vibroimpact/model/case.hpp"
#include "vibroimpact/plot/curve_thinning.hpp"
#include "vibroimpact/plot/render.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact::plot {

/// The frame's phase portrait over a window: the thinned trajectory (w1, dw1/dt; y NaN
/// breaks it) and the once-per-period states.
struct PhasePortraitData {
  double from_s = 0.0;  // start of the window drawn
  DecimatedSeries orbit;
  std::vector<double> strobe_w1_m, strobe_v1_mps;
};

/// Builds PhasePortraitData from rows with t >= from_s, fed in time order.
class PhasePortraitBuilder {
 public:
  PhasePortraitBuilder(const Case& c, double from_s);
  void add(double t_s, double w1_m, double v1_mps);
  bool empty() const { return thinner_.samples() == 0; }
  PhasePortraitData finish();

 private:
  const Case* case_;
  double from_s_;
  CurveThinner thinner_;
  bool have_previous_ = false;
  double previous_t_ = 0.0, previous_w1_ = 0.0, previous_v1_ = 0.0;
  PhasePortraitData data_;
};

/// The phase portrait of an in-memory series over [from_s, end].
PhasePortraitData phase_portrait_data(const Case& c, const TimeSeries& ts, double from_s);

/// A reduced series for the figures and the phase portrait.
struct FigureSeries {
  TimeSeries series;
  std::optional<PhasePortraitData> phase;
};

class FigureSeriesCollector {
 public:
  /// The run is planned over [t_begin_s, t_end_s] with rows every 1 / sample_rate_hz
  /// (0: every step); `c` gives the excitation period and phase.
  FigureSeriesCollector(const Case& c, double t_begin_s, double t_end_s, double sample_rate_hz,
                        const PlotOptions& options = {});
  void add(const TimeSeriesRow& row);
  std::size_t rows() const { return rows_; }
  /// Call once, after the last row.
  FigureSeries finish();

 private:
  static constexpr std::size_t kBuckets = 4096;
  static constexpr std::size_t kQuantities = 6;  // w1, w2, m2, F, R, E
  struct Bucket {
    bool used = false;
    double lo[kQuantities], hi[kQuantities];
    TimeSeriesRow lo_row[kQuantities], hi_row[kQuantities];
  };
  void add_to_bucket(const TimeSeriesRow& row);
  void add_to_ring(const TimeSeriesRow& row);

  const Case* case_;
  double t_begin_, t_end_, zoom_s_, first_s_, steady_fraction_;
  std::vector<Bucket> buckets_;
  std::vector<TimeSeriesRow> first_rows_;
  std::vector<TimeSeriesRow> ring_;  // the last zoom_s_ seconds, oldest at ring_start_
  std::size_t ring_start_ = 0, ring_size_ = 0;
  std::optional<TimeSeriesRow> first_row_, last_row_;
  PhasePortraitBuilder phase_;
  std::size_t rows_ = 0;
};

}  // namespace vibroimpact::plot
