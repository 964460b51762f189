// SPDX-License-Identifier: MIT
#include "vibroimpact/plot/decimation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vibroimpact::plot {

bool is_non_decreasing(std::span<const double> x) {
  for (std::size_t i = 1; i < x.size(); ++i)
    if (!(x[i] >= x[i - 1])) return false;
  return true;
}

DecimatedSeries decimate_min_max(std::span<const double> x, std::span<const double> y, double x_min, double x_max,
                                 int columns) {
  if (x.size() != y.size()) throw std::invalid_argument("decimate_min_max: x and y differ in length");
  if (columns < 1) throw std::invalid_argument("decimate_min_max: columns must be >= 1");
  DecimatedSeries out;
  const auto n = x.size();
  if (n == 0) return out;
  const std::size_t first = static_cast<std::size_t>(std::lower_bound(x.begin(), x.end(), x_min) - x.begin());
  const std::size_t last = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), x_max) - x.begin());
  // Keep one sample beyond each end so the line runs to the frame.
  const std::size_t lo = first > 0 ? first - 1 : 0;
  const std::size_t hi = last < n ? last + 1 : n;
  auto keep = [&](std::size_t i) {
    out.x.push_back(x[i]);
    out.y.push_back(y[i]);
  };

  const double span = x_max - x_min;
  if (last <= first || last - first <= 2 * static_cast<std::size_t>(columns) || !(span > 0.0)) {
    for (std::size_t i = lo; i < hi; ++i) keep(i);
    return out;
  }
  out.x.reserve(2 * static_cast<std::size_t>(columns) + 8);
  out.y.reserve(out.x.capacity());
  if (lo < first) keep(lo);

  // One bucket per pixel column; per bucket keep the min and the max sample in time order.
  std::size_t i = first;
  while (i < last) {
    const auto column = [&](std::size_t k) {
      const double c = std::floor((x[k] - x_min) / span * columns);
      return std::clamp(static_cast<long>(c), 0L, static_cast<long>(columns) - 1);
    };
    const long bucket = column(i);
    std::size_t i_min = n, i_max = n;
    bool had_nan = false;
    std::size_t k = i;
    for (; k < last && column(k) == bucket; ++k) {
      if (std::isnan(y[k])) {
        had_nan = true;
        continue;
      }
      if (i_min == n || y[k] < y[i_min]) i_min = k;
      if (i_max == n || y[k] > y[i_max]) i_max = k;
    }
    // Drawn as one vertical stroke at the column's centre: every pixel column is then covered
    // over the full [min, max] of its samples (strokes at the samples' own times leave thin
    // uncovered slivers between columns). The first and last columns keep the true times, and
    // the first and last samples, so the curve starts and ends where the data does.
    const bool edge = i == first || k == last;
    const double centre = x_min + (static_cast<double>(bucket) + 0.5) * span / columns;
    std::size_t chosen[4] = {n, n, n, n};
    std::size_t count = 0;
    if (i == first) chosen[count++] = first;
    if (i_min != n) chosen[count++] = i_min;
    if (i_max != n) chosen[count++] = i_max;
    if (k == last) chosen[count++] = last - 1;
    std::sort(chosen, chosen + count);
    for (std::size_t c = 0; c < count; ++c) {
      if ((c > 0 && chosen[c] == chosen[c - 1]) || std::isnan(y[chosen[c]])) continue;
      out.x.push_back(edge ? x[chosen[c]] : centre);
      out.y.push_back(y[chosen[c]]);
    }
    if (had_nan) {
      out.x.push_back(x[k - 1]);
      out.y.push_back(std::nan(""));
    }
    i = k;
  }
  if (hi > last) keep(last);
  return out;
}

}  // namespace vibroimpact::plot
