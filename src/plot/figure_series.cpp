// SPDX-License-Identifier: MIT
#include "vibroimpact/plot/figure_series.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vibroimpact::plot {
namespace {

// The six whole-run quantities of a row, in the order of FigureSeriesCollector::Bucket.
void quantities(const TimeSeriesRow& r, double (&q)[6]) {
  q[0] = r.w1_m;
  q[1] = r.w2_m;
  q[2] = r.m2_kg;
  q[3] = r.contact_force_n;
  q[4] = r.support_force_n;
  q[5] = r.dissipated_energy_j;
}

void append(TimeSeries& s, const TimeSeriesRow& r) {
  s.t_s.push_back(r.t_s);
  s.w1_m.push_back(r.w1_m);
  s.w2_m.push_back(r.w2_m);
  s.v1_mps.push_back(r.v1_mps);
  s.v2_mps.push_back(r.v2_mps);
  s.m2_kg.push_back(r.m2_kg);
  s.contact_force_n.push_back(r.contact_force_n);
  s.support_force_n.push_back(r.support_force_n);
  s.dissipated_energy_j.push_back(r.dissipated_energy_j);
}

double excitation_period(const Case& c, double fallback_s) {
  return c.excitation.frequency_hz > 0 ? 1.0 / c.excitation.frequency_hz : fallback_s;
}

}  // namespace

PhasePortraitBuilder::PhasePortraitBuilder(const Case& c, double from_s) : case_(&c), from_s_(from_s) {
  data_.from_s = from_s;
}

void PhasePortraitBuilder::add(double t_s, double w1_m, double v1_mps) {
  if (t_s >= from_s_) {
    thinner_.add(w1_m, v1_mps);
    // The state once per excitation period (theta(t) crossing a multiple of 2 pi), linearly
    // interpolated between samples: the stroboscopic (Poincare) points.
    if (have_previous_) {
      constexpr double two_pi = 2.0 * std::numbers::pi;
      const double p0 = case_->excitation.phase_at(previous_t_) / two_pi;
      const double p1 = case_->excitation.phase_at(t_s) / two_pi;
      const double k = std::floor(p1);
      if (std::floor(p0) < k && p1 > p0) {
        const double a = (k - p0) / (p1 - p0);
        data_.strobe_w1_m.push_back(previous_w1_ + a * (w1_m - previous_w1_));
        data_.strobe_v1_mps.push_back(previous_v1_ + a * (v1_mps - previous_v1_));
      }
    }
  }
  have_previous_ = true;
  previous_t_ = t_s;
  previous_w1_ = w1_m;
  previous_v1_ = v1_mps;
}

PhasePortraitData PhasePortraitBuilder::finish() {
  data_.orbit = thinner_.finish();
  // Once-per-period states that fall on one cell of a fine grid are drawn once.
  const auto n = data_.strobe_w1_m.size();
  if (n > 256) {
    const auto [xlo, xhi] = std::minmax_element(data_.strobe_w1_m.begin(), data_.strobe_w1_m.end());
    const auto [ylo, yhi] = std::minmax_element(data_.strobe_v1_mps.begin(), data_.strobe_v1_mps.end());
    const double cw = std::max(*xhi - *xlo, 1e-300) / 4096, ch = std::max(*yhi - *ylo, 1e-300) / 4096;
    std::vector<std::pair<long, long>> seen;
    std::vector<double> x, y;
    for (std::size_t i = 0; i < n; ++i) {
      const std::pair<long, long> cell{std::lround((data_.strobe_w1_m[i] - *xlo) / cw),
                                       std::lround((data_.strobe_v1_mps[i] - *ylo) / ch)};
      seen.push_back(cell);
    }
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return seen[a] < seen[b]; });
    std::vector<bool> keep(n, false);
    for (std::size_t j = 0; j < n; ++j)
      if (j == 0 || seen[order[j]] != seen[order[j - 1]]) keep[order[j]] = true;
    for (std::size_t i = 0; i < n; ++i)
      if (keep[i]) {
        x.push_back(data_.strobe_w1_m[i]);
        y.push_back(data_.strobe_v1_mps[i]);
      }
    data_.strobe_w1_m = std::move(x);
    data_.strobe_v1_mps = std::move(y);
  }
  return std::move(data_);
}

PhasePortraitData phase_portrait_data(const Case& c, const TimeSeries& ts, double from_s) {
  PhasePortraitBuilder builder(c, from_s);
  const bool has_columns = ts.w1_m.size() == ts.size() && ts.v1_mps.size() == ts.size();
  if (has_columns)
    for (std::size_t i = 0; i < ts.size(); ++i) builder.add(ts.t_s[i], ts.w1_m[i], ts.v1_mps[i]);
  return builder.finish();
}

FigureSeriesCollector::FigureSeriesCollector(const Case& c, double t_begin_s, double t_end_s, double sample_rate_hz,
                                             const PlotOptions& options)
    : case_(&c),
      t_begin_(t_begin_s),
      t_end_(std::max(t_end_s, t_begin_s)),
      zoom_s_(options.zoom_periods * excitation_period(c, t_end_s - t_begin_s)),
      first_s_(options.mass_zoom_s),
      steady_fraction_(options.steady_fraction),
      buckets_(kBuckets),
      phase_(c, t_end_ - options.steady_fraction * (t_end_ - t_begin_)) {
  // A little more than each window, so rounding at their edges never loses a row.
  zoom_s_ *= 1.01;
  first_s_ *= 1.01;
  const double per_second = sample_rate_hz > 0 ? sample_rate_hz : 0.0;
  const auto capacity = [per_second](double seconds) {
    const double rows = seconds * per_second + 4.0;
    return per_second > 0 && rows < 1e7 ? static_cast<std::size_t>(rows) : std::size_t{1024};
  };
  ring_.resize(capacity(zoom_s_));
  first_rows_.reserve(capacity(first_s_));
}

void FigureSeriesCollector::add_to_bucket(const TimeSeriesRow& row) {
  const double span = t_end_ - t_begin_;
  const double f = span > 0 ? (row.t_s - t_begin_) / span : 0.0;
  const auto index =
      static_cast<std::size_t>(std::clamp(f * static_cast<double>(kBuckets), 0.0, static_cast<double>(kBuckets - 1)));
  Bucket& b = buckets_[index];
  double q[kQuantities];
  quantities(row, q);
  for (std::size_t k = 0; k < kQuantities; ++k) {
    // NaN never replaces a number and is replaced by any.
    if (!b.used || q[k] < b.lo[k] || std::isnan(b.lo[k])) {
      b.lo[k] = q[k];
      b.lo_row[k] = row;
    }
    if (!b.used || q[k] > b.hi[k] || std::isnan(b.hi[k])) {
      b.hi[k] = q[k];
      b.hi_row[k] = row;
    }
  }
  b.used = true;
}

void FigureSeriesCollector::add_to_ring(const TimeSeriesRow& row) {
  while (ring_size_ > 0 && ring_[ring_start_].t_s < row.t_s - zoom_s_) {
    ring_start_ = (ring_start_ + 1) % ring_.size();
    --ring_size_;
  }
  if (ring_size_ == ring_.size()) {  // only when rows come faster than planned (rate 0: every step)
    std::vector<TimeSeriesRow> grown(2 * ring_.size());
    for (std::size_t i = 0; i < ring_size_; ++i) grown[i] = ring_[(ring_start_ + i) % ring_.size()];
    ring_ = std::move(grown);
    ring_start_ = 0;
  }
  ring_[(ring_start_ + ring_size_) % ring_.size()] = row;
  ++ring_size_;
}

void FigureSeriesCollector::add(const TimeSeriesRow& row) {
  ++rows_;
  if (!first_row_) first_row_ = row;
  last_row_ = row;
  add_to_bucket(row);
  add_to_ring(row);
  if (row.t_s <= first_row_->t_s + first_s_) first_rows_.push_back(row);
  phase_.add(row.t_s, row.w1_m, row.v1_mps);
}

FigureSeries FigureSeriesCollector::finish() {
  // The kept rows in time order, rows of equal time in the order first rows, ring, buckets,
  // last row (the first of them is drawn). Each source is in time order already (a bucket once
  // its own rows are sorted, as buckets follow each other in time), so stable merges give what
  // one stable sort of them all gives. Sorted as pointers: the rows are 72 bytes, and copying
  // ~50 000 of them (twice, with the merge buffer) cost more page faults than the sort itself.
  const auto earlier = [](const TimeSeriesRow* a, const TimeSeriesRow* b) { return a->t_s < b->t_s; };
  std::vector<const TimeSeriesRow*> kept;
  kept.reserve(first_rows_.size() + ring_size_ + kBuckets * 2 * kQuantities + 1);
  for (const TimeSeriesRow& row : first_rows_) kept.push_back(&row);
  const auto ring_begin = static_cast<std::ptrdiff_t>(kept.size());
  for (std::size_t i = 0; i < ring_size_; ++i) kept.push_back(&ring_[(ring_start_ + i) % ring_.size()]);
  const auto buckets_begin = static_cast<std::ptrdiff_t>(kept.size());
  for (const Bucket& b : buckets_) {
    if (!b.used) continue;
    const auto bucket_begin = kept.end() - kept.begin();
    for (std::size_t k = 0; k < kQuantities; ++k) {
      kept.push_back(&b.lo_row[k]);
      kept.push_back(&b.hi_row[k]);
    }
    std::stable_sort(kept.begin() + bucket_begin, kept.end(), earlier);
  }
  const auto last_begin = static_cast<std::ptrdiff_t>(kept.size());
  if (last_row_) kept.push_back(&*last_row_);
  const auto at = [&kept](std::ptrdiff_t i) { return kept.begin() + i; };
  if (std::is_sorted(at(0), at(ring_begin), earlier) && std::is_sorted(at(ring_begin), at(buckets_begin), earlier) &&
      std::is_sorted(at(buckets_begin), at(last_begin), earlier)) {
    std::inplace_merge(at(0), at(ring_begin), at(buckets_begin), earlier);
    std::inplace_merge(at(0), at(buckets_begin), at(last_begin), earlier);
    std::inplace_merge(at(0), at(last_begin), kept.end(), earlier);
  } else {  // rows that went back in time (not from a run): sort them all
    std::stable_sort(kept.begin(), kept.end(), earlier);
  }
  FigureSeries out;
  for (std::vector<double>* column :
       {&out.series.t_s, &out.series.w1_m, &out.series.w2_m, &out.series.v1_mps, &out.series.v2_mps, &out.series.m2_kg,
        &out.series.contact_force_n, &out.series.support_force_n, &out.series.dissipated_energy_j})
    column->reserve(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i)
    if (i == 0 || kept[i]->t_s != kept[i - 1]->t_s) append(out.series, *kept[i]);

  if (!phase_.empty()) {
    out.phase = phase_.finish();
  } else if (last_row_) {
    // The run ended before the planned steady window: the portrait of its last periods.
    const double whole = last_row_->t_s - t_begin_;
    const double from = std::max(ring_[ring_start_].t_s, last_row_->t_s - steady_fraction_ * whole);
    out.phase = phase_portrait_data(*case_, out.series, from);
  }
  return out;
}

}  // namespace vibroimpact::plot
