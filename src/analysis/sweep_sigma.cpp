// SPDX-License-Identifier: MIT
// The sigma reference of a study (sigma_reference.hpp): a point's own harmonic regime or
// orbit, else (only with search.neighbour_sigma_reference) the harmonic regime of the nearest
// point along axis 0 in the same row, named as another design's, else none.
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "sweep_value_text.hpp"
#include "vibroimpact/analysis/sigma_reference.hpp"
#include "vibroimpact/analysis/sweep.hpp"

namespace vibroimpact {
namespace {

/// The nearest point along axis 0 to point p (same axis-1 index) that has a harmonic regime;
/// ties to the lower index.
std::optional<std::size_t> nearest_harmonic_point(const SweepAxis& axis0, const SweepResults& results, std::size_t p) {
  const std::size_t n0 = axis0.values.size();
  const std::size_t i0 = p % n0;
  const std::size_t row = p - i0;
  std::optional<std::size_t> nearest;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < n0; ++j) {
    const std::size_t q = row + j;
    if (q == p || !results.points[q] || !results.points[q]->harmonic_force_n) continue;
    const double dist = std::abs(axis0.values[j] - axis0.values[i0]);
    if (dist < best || (dist == best && nearest && q < *nearest)) {
      best = dist;
      nearest = q;
    }
  }
  return nearest;
}

/// The reference of one point and the point whose harmonic regime it is.
struct PointReference {
  SigmaReference reference;
  std::optional<std::size_t> point;
};

PointReference point_reference(const SweepDefinition& def, const SweepResults& results, std::size_t p) {
  const SweepAxis& axis0 = def.axes[0];
  const SweepPointResult& point = *results.points[p];
  if (const auto& own = point.harmonic_force_n) {
    // The point's own reference, as find_attractors stated it (harmonic regime or orbit).
    std::string source = "coexisting harmonic regime (k = 1)";
    for (const auto& a : point.attractors)
      if (!a.sigma_reference.empty() && !a.sigma_reference.starts_with("none")) source = a.sigma_reference;
    return {{*own, source}, p};
  }
  if (!def.search.neighbour_sigma_reference)
    return {{std::numeric_limits<double>::quiet_NaN(), "none: no harmonic regime or orbit at this point"},
            std::nullopt};
  const std::optional<std::size_t> q = nearest_harmonic_point(axis0, results, p);
  if (!q)
    return {{std::numeric_limits<double>::quiet_NaN(),
             fmt::format("none: no harmonic regime here nor anywhere along {}", axis0.key)},
            std::nullopt};
  const std::size_t row = p - p % axis0.values.size();
  return {{*results.points[*q]->harmonic_force_n,
           fmt::format("warning: another design's reference: no harmonic regime or orbit here; harmonic "
                       "regime of point {} ({} = {}), nearest along {} (search.neighbour_sigma_reference)",
                       *q,
                       axis0.key, axis_value_text(axis0.values[*q - row]), axis0.key)},
          q};
}

}  // namespace

std::vector<std::vector<ResolvedSigma>> resolve_sigma(const SweepDefinition& def, const SweepResults& results) {
  std::vector<std::vector<ResolvedSigma>> out(results.points.size());
  if (def.axes.empty()) return out;
  for (std::size_t p = 0; p < results.points.size(); ++p) {
    if (!results.points[p]) continue;
    const PointReference ref = point_reference(def, results, p);
    for (const auto& a : results.points[p]->attractors) {
      ResolvedSigma s;
      s.reference = ref.reference.source;
      s.reference_point = ref.point;
      const bool failed = a.regime == RegimeClass::Diverged || a.regime == RegimeClass::Failed;
      s.sigma =
          failed ? std::numeric_limits<double>::quiet_NaN() : sigma_ratio(a.max_impact_force_n, ref.reference.force_n);
      out[p].push_back(s);
    }
  }
  return out;
}

}  // namespace vibroimpact
