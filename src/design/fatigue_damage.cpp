// SPDX-License-Identifier: MIT
#include "vibroimpact/design/fatigue_damage.hpp"

#include <cmath>
#include <limits>

#include "vibroimpact/errors.hpp"

namespace vibroimpact {

void BasquinCurve::validate() const {
  auto fail = [&](const char* field, const char* why) { throw InvalidCase("fatigue." + component + "." + field, why); };
  if (!(stress_per_load > 0.0) || !std::isfinite(stress_per_load)) fail("stress_per_load", "must be positive");
  if (!(reference_range > 0.0) || !std::isfinite(reference_range)) fail("reference_range", "must be positive");
  if (!(reference_cycles > 0.0) || !std::isfinite(reference_cycles)) fail("reference_cycles", "must be positive");
  if (!(exponent > 0.0) || !std::isfinite(exponent)) fail("exponent", "must be positive");
  if (!(endurance_range >= 0.0) || !std::isfinite(endurance_range)) fail("endurance_range", "must be >= 0");
  if (!(ultimate_mean >= 0.0) || !std::isfinite(ultimate_mean)) fail("ultimate_mean", "must be >= 0");
}

double BasquinCurve::cycles_to_failure(double range, double mean) const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (!(range > 0.0) || range < endurance_range) return inf;
  double s = range;
  if (ultimate_mean > 0.0 && mean > 0.0) {
    // Goodman: a mean at or beyond the ultimate value fails in one cycle.
    if (mean >= ultimate_mean) return 1.0;
    s = range / (1.0 - mean / ultimate_mean);
  }
  return reference_cycles * std::pow(reference_range / s, exponent);
}

FatigueDamage miner_damage(std::span<const RainflowCycle> cycles, const BasquinCurve& curve) {
  curve.validate();
  FatigueDamage d;
  d.component = curve.component;
  for (const auto& c : cycles) {
    const double s = curve.stress_per_load * c.range;
    const double mean = curve.stress_per_load * c.mean;
    d.cycles += c.count;
    d.largest_range = std::max(d.largest_range, s);
    const double n = curve.cycles_to_failure(s, mean);
    if (std::isfinite(n)) {
      d.damage += c.count / n;
      d.damaging_cycles += c.count;
    }
  }
  return d;
}

}  // namespace vibroimpact
