// SPDX-License-Identifier: MIT
// Output produced while the run streams its time series (memory independent of its length):
// the streamed timeseries.csv against the in-memory writer, the figures' reduced series
// against the full one, and the thinning of long phase portraits.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "support/test_helpers.hpp"
#include "vibroimpact/output/result_writers.hpp"
#include "vibroimpact/output/timeseries_csv_writer.hpp"
#include "vibroimpact/plot/curve_thinning.hpp"
#include "vibroimpact/plot/decimation.hpp"
#include "vibroimpact/plot/figure_series.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Case short_paper_case(double duration_s) {
  Case c;
  c.duration_s = duration_s;
  return c;
}

// The same run written both ways must give the same bytes (the reference-output check relies
// on it): the streamed writer formats with the in-memory writer's row function.
TEST(StreamedTimeSeries, CsvBytesEqualTheInMemoryWriter) {
  testing::TempDir dir;
  const Case c = short_paper_case(0.5);
  SimulateOptions in_memory;
  const SimulationResult full = simulate(c, in_memory);
  write_timeseries_csv(dir.path() / "memory.csv", full.series);

  SimulateOptions streamed;
  std::size_t rows = 0;
  {
    TimeSeriesCsvWriter writer(dir.path() / "streamed.csv");
    streamed.on_timeseries_row = [&](const TimeSeriesRow& r) { writer.add(r); };
    const SimulationResult r = simulate(c, streamed);
    EXPECT_EQ(r.series.size(), 0u);  // nothing kept in memory
    EXPECT_EQ(r.timeseries_rows, full.series.size());
    writer.commit();
    rows = writer.rows();
  }
  EXPECT_EQ(rows, full.series.size());
  EXPECT_EQ(read_all(dir.path() / "streamed.csv"), read_all(dir.path() / "memory.csv"));
}

TEST(StreamedTimeSeries, UncommittedWriterLeavesNoFile) {
  testing::TempDir dir;
  {
    TimeSeriesCsvWriter writer(dir.path() / "t.csv");
    writer.add(TimeSeriesRow{});
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

// Per pixel column, the reduced series must reach the same minimum and maximum as the full
// one (that is what a line drawn through either covers), for every whole-run quantity, while
// keeping every row of the zoom window raw.
TEST(FigureSeriesCollector, ReducedSeriesHasTheFullSeriesExtremaPerColumn) {
  const Case c = short_paper_case(40.0);  // 80 000 rows against 4096 buckets
  const SimulationResult full = simulate(c);
  plot::FigureSeriesCollector collector(c, 0.0, c.duration_s, SimulateOptions{}.output.sample_rate_hz);
  const TimeSeries& ts = full.series;
  for (std::size_t i = 0; i < ts.size(); ++i)
    collector.add({ts.t_s[i], ts.w1_m[i], ts.w2_m[i], ts.v1_mps[i], ts.v2_mps[i], ts.m2_kg[i], ts.contact_force_n[i],
                   ts.support_force_n[i], ts.dissipated_energy_j[i]});
  const plot::FigureSeries reduced = collector.finish();
  ASSERT_LT(reduced.series.size(), ts.size());
  constexpr int columns = 512;  // coarser than the collector's 4096 buckets: they nest
  for (auto column : {&TimeSeries::w1_m, &TimeSeries::contact_force_n, &TimeSeries::support_force_n}) {
    const auto a = plot::decimate_min_max(ts.t_s, ts.*column, 0.0, c.duration_s, columns);
    const auto b = plot::decimate_min_max(reduced.series.t_s, reduced.series.*column, 0.0, c.duration_s, columns);
    auto extremes = [](const plot::DecimatedSeries& d) {
      std::map<double, std::pair<double, double>> per_x;
      for (std::size_t i = 0; i < d.x.size(); ++i) {
        auto [it, fresh] = per_x.try_emplace(d.x[i], d.y[i], d.y[i]);
        it->second.first = std::min(it->second.first, d.y[i]);
        it->second.second = std::max(it->second.second, d.y[i]);
      }
      return per_x;
    };
    const auto ea = extremes(a), eb = extremes(b);
    // Interior columns (the first and last keep their edge samples) agree exactly.
    int compared = 0;
    for (const auto& [x, range] : ea) {
      if (x <= c.duration_s / columns || x >= c.duration_s * (1.0 - 1.0 / columns)) continue;
      ASSERT_TRUE(eb.count(x)) << "column at " << x;
      EXPECT_EQ(eb.at(x), range) << "column at " << x;
      ++compared;
    }
    EXPECT_GT(compared, columns - 10);
  }
  // The zoom window (last 5 periods) is kept raw: every full row in it is present.
  const double zoom_from = c.duration_s - 5.0 / c.excitation.frequency_hz;
  std::size_t in_full = 0, in_reduced = 0;
  for (double t : ts.t_s) in_full += t >= zoom_from;
  for (double t : reduced.series.t_s) in_reduced += t >= zoom_from;
  EXPECT_EQ(in_reduced, in_full);
}

// A circle traced 10 000 times is drawn with about one turn's worth of points (every later
// segment lies on cells already inked), and the kept points still lie on the circle.
TEST(CurveThinner, RepeatedOrbitCostsAboutOneTurn) {
  plot::CurveThinner thinner;
  constexpr int per_turn = 125, turns = 10000;
  for (int i = 0; i < per_turn * turns; ++i) {
    const double a = 2.0 * std::numbers::pi * (i + 0.5 * (i / per_turn % 2)) / per_turn;
    thinner.add(std::cos(a), std::sin(a));
  }
  const plot::DecimatedSeries kept = thinner.finish();
  std::size_t points = 0;
  for (std::size_t i = 0; i < kept.x.size(); ++i) {
    if (std::isnan(kept.y[i])) continue;
    ++points;
    EXPECT_NEAR(std::hypot(kept.x[i], kept.y[i]), 1.0, 1e-12);
  }
  EXPECT_GE(points, static_cast<std::size_t>(per_turn));
  EXPECT_LE(points, static_cast<std::size_t>(4 * per_turn));
}

// A curve that keeps moving to new places (a spiral) is kept whole: nothing is dropped
// that would change the drawing.
TEST(CurveThinner, SpiralIsKeptWhole) {
  plot::CurveThinner thinner;
  constexpr int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double a = 0.05 * i, r = 1.0 + 0.001 * i;
    thinner.add(r * std::cos(a), r * std::sin(a));
  }
  const plot::DecimatedSeries kept = thinner.finish();
  EXPECT_EQ(kept.x.size(), static_cast<std::size_t>(n));
}

}  // namespace
}  // namespace vibroimpact
