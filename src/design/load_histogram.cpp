// SPDX-License-Identifier: MIT
#include "vibroimpact/design/load_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vibroimpact {

LoadHistogram make_histogram(std::span<const double> values, std::span<const double> weights, std::size_t bins,
                             double lo, double hi) {
  if (bins < 1) throw std::invalid_argument("make_histogram: bins must be at least 1");
  if (!weights.empty() && weights.size() != values.size())
    throw std::invalid_argument("make_histogram: weights and values differ in length");
  if (lo > hi) throw std::invalid_argument("make_histogram: lo > hi");
  if (lo == hi) {
    lo = 0.0;
    hi = 0.0;
    for (const double v : values)
      if (std::isfinite(v)) hi = std::max(hi, v);
    if (hi <= lo) hi = lo + 1.0;
  }
  LoadHistogram h;
  h.edges.resize(bins + 1);
  for (std::size_t i = 0; i <= bins; ++i)
    h.edges[i] = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(bins);
  h.edges.back() = hi;
  h.counts.assign(bins, 0.0);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (!(v >= lo && v <= hi)) continue;
    const double w = weights.empty() ? 1.0 : weights[i];
    auto b = static_cast<std::size_t>((v - lo) / (hi - lo) * static_cast<double>(bins));
    b = std::min(b, bins - 1);
    h.counts[b] += w;
    h.total += w;
  }
  return h;
}

LoadHistogram range_histogram(std::span<const RainflowCycle> cycles, std::size_t bins) {
  std::vector<double> ranges, counts;
  ranges.reserve(cycles.size());
  counts.reserve(cycles.size());
  for (const auto& c : cycles) {
    ranges.push_back(c.range);
    counts.push_back(c.count);
  }
  return make_histogram(ranges, counts, bins);
}

}  // namespace vibroimpact
