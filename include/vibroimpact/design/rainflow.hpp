// SPDX-License-Identifier: MIT
#pragma once
// Rainflow cycle counting of a load history, ASTM E1049-85 (reapproved 2017), section 5.4.4
// ("rainflow counting"), for a history that is not repeated: ranges left on the stack at the
// end are counted as half cycles.
//
// The history is first reduced to its turning points (peaks and valleys; plateaus collapse to
// one point, and reversals smaller than `hysteresis` are ignored). Then, with X the range
// between the last two points on the stack and Y the range before it:
//   while X >= Y: if Y contains the first point of the stack, count Y as a half cycle and drop
//   that first point; otherwise count Y as one cycle and drop Y's two points.
// Each cycle carries its range |a - b| and mean (a + b) / 2 in the unit of the history.
#include <cstddef>
#include <span>
#include <vector>

namespace vibroimpact {

struct RainflowCycle {
  double range = 0.0;     // |a - b|
  double mean = 0.0;      // (a + b) / 2
  double count = 0.0;     // 1 (full cycle) or 0.5 (half cycle)
  std::size_t start = 0;  // index into the history of the cycle's first turning point
  std::size_t end = 0;    // index into the history of the cycle's second turning point
};

/// Indices of the turning points of `history`: the first sample, every extreme after which
/// the history reverses by more than `hysteresis` (>= 0, same unit; 0 keeps every reversal),
/// and the extreme of the last excursion. A plateau counts once (its first sample). NaN
/// samples are skipped. Throws std::invalid_argument for a negative hysteresis.
std::vector<std::size_t> turning_point_indices(std::span<const double> history, double hysteresis = 0.0);

/// Rainflow count of `history` (any length; fewer than two turning points give no cycles).
/// Cycles are listed in the order they close; half cycles of the residue come last.
std::vector<RainflowCycle> rainflow_count(std::span<const double> history, double hysteresis = 0.0);

/// Cycle counts gathered by range: ranges and counts of each distinct range (to within a
/// relative `tolerance`), sorted by increasing range. E.g. the E1049 table "range: cycles".
struct RangeCount {
  double range = 0.0;
  double count = 0.0;
};
std::vector<RangeCount> count_by_range(std::span<const RainflowCycle> cycles, double tolerance = 1e-12);

/// Total number of cycles (full + 0.5 * half).
double total_cycles(std::span<const RainflowCycle> cycles);

}  // namespace vibroimpact
