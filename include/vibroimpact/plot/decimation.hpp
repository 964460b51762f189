// SPDX-License-Identifier: MIT
#pragma once
// Decimation of long time histories for drawing.
//
// A 120 s run sampled at 2 kHz has 240 000 samples but the plot is ~1000 pixel columns wide.
// Taking every n-th sample would drop the short contact-force pulses (a few ms each). Instead
// the x range is cut into `columns` equal buckets (one per pixel column) and, per bucket, the
// samples holding the minimum and the maximum y are kept, in their original order, placed at
// the column's centre (a shift of at most half a pixel). A line drawn through the result
// covers the same pixels vertically in every column as the full data, so every impact peak is
// still drawn at its true height.
#include <span>
#include <vector>

namespace vibroimpact::plot {

struct DecimatedSeries {
  std::vector<double> x, y;
};

/// Min/max-per-column decimation of (x, y) over [x_min, x_max].
/// Preconditions: x.size() == y.size(), x non-decreasing, columns >= 1, x_min <= x_max.
/// Samples outside [x_min, x_max] are dropped, except the nearest one on each side, which is
/// kept so that the line reaches the frame. NaN y values are kept (they break the line).
/// The first and last sample inside the range are always kept. Kept samples of interior
/// columns get x = the column's centre; y values are never changed. At most 2 * columns + 4 points
/// are returned (plus one NaN per column that had NaNs). When the range holds no more than
/// 2 * columns samples, they are returned unchanged.
DecimatedSeries decimate_min_max(std::span<const double> x, std::span<const double> y, double x_min, double x_max,
                                 int columns);

/// True when x is non-decreasing (a time axis); only such series can be decimated.
bool is_non_decreasing(std::span<const double> x);

}  // namespace vibroimpact::plot
