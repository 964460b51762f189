// SPDX-License-Identifier: MIT
#include "vibroimpact/design/rainflow.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vibroimpact {

std::vector<std::size_t> turning_point_indices(std::span<const double> history, double hysteresis) {
  if (!(hysteresis >= 0.0)) throw std::invalid_argument("turning_point_indices: hysteresis must be >= 0");
  std::vector<std::size_t> finite;
  finite.reserve(history.size());
  for (std::size_t i = 0; i < history.size(); ++i)
    if (!std::isnan(history[i])) finite.push_back(i);
  std::vector<std::size_t> turns;
  if (finite.empty()) return turns;
  turns.push_back(finite.front());
  // `extreme` is the candidate turning point of the current excursion; direction 0 = not yet
  // known (still within the hysteresis band of the start).
  std::size_t extreme = finite.front();
  int direction = 0;
  for (std::size_t j = 1; j < finite.size(); ++j) {
    const std::size_t i = finite[j];
    const double x = history[i];
    const double e = history[extreme];
    if (direction == 0) {
      const double from_start = x - history[turns.back()];
      if (std::abs(from_start) > hysteresis) {
        direction = from_start > 0.0 ? 1 : -1;
        extreme = i;
      }
      continue;
    }
    if ((direction > 0 && x > e) || (direction < 0 && x < e)) {
      extreme = i;
    } else if (std::abs(x - e) > hysteresis) {
      // Reversal: the extreme so far is a turning point.
      turns.push_back(extreme);
      direction = -direction;
      extreme = i;
    }
  }
  // The extreme of the last excursion ends the history (a history that never left the
  // hysteresis band of its start has a single turning point).
  if (direction != 0) turns.push_back(extreme);
  return turns;
}

std::vector<RainflowCycle> rainflow_count(std::span<const double> history, double hysteresis) {
  const std::vector<std::size_t> turns = turning_point_indices(history, hysteresis);
  std::vector<RainflowCycle> cycles;
  std::vector<std::size_t> stack;  // indices into `history`
  stack.reserve(turns.size());
  auto cycle_of = [&](std::size_t a, std::size_t b, double count) {
    const double va = history[a], vb = history[b];
    return RainflowCycle{std::abs(va - vb), 0.5 * (va + vb), count, a, b};
  };
  for (const std::size_t t : turns) {
    stack.push_back(t);
    while (stack.size() >= 3) {
      const std::size_t n = stack.size();
      const double x = std::abs(history[stack[n - 1]] - history[stack[n - 2]]);
      const double y = std::abs(history[stack[n - 2]] - history[stack[n - 3]]);
      if (x < y) break;
      if (n == 3) {
        // Y contains the starting point: a half cycle; the start point is discarded.
        cycles.push_back(cycle_of(stack[0], stack[1], 0.5));
        stack.erase(stack.begin());
      } else {
        cycles.push_back(cycle_of(stack[n - 3], stack[n - 2], 1.0));
        stack.erase(stack.end() - 3, stack.end() - 1);
      }
    }
  }
  for (std::size_t i = 0; i + 1 < stack.size(); ++i) cycles.push_back(cycle_of(stack[i], stack[i + 1], 0.5));
  return cycles;
}

std::vector<RangeCount> count_by_range(std::span<const RainflowCycle> cycles, double tolerance) {
  std::vector<RangeCount> out;
  for (const auto& c : cycles) out.push_back({c.range, c.count});
  std::sort(out.begin(), out.end(), [](const RangeCount& a, const RangeCount& b) { return a.range < b.range; });
  std::vector<RangeCount> merged;
  for (const auto& rc : out) {
    if (!merged.empty() && std::abs(rc.range - merged.back().range) <= tolerance * std::max(1.0, std::abs(rc.range)))
      merged.back().count += rc.count;
    else merged.push_back(rc);
  }
  return merged;
}

double total_cycles(std::span<const RainflowCycle> cycles) {
  double n = 0.0;
  for (const auto& c : cycles) n += c.count;
  return n;
}

}  // namespace vibroimpact
