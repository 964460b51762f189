// SPDX-License-Identifier: MIT
#include "known_orbit_capture.hpp"

namespace vibroimpact {

std::vector<KnownOrbit> known_orbits(const std::vector<RegimeReport>& known, double omega) {
  std::vector<KnownOrbit> orbits;
  for (std::size_t i = 0; i < known.size(); ++i) {
    const RegimeReport& r = known[i];
    const bool periodic = r.regime == RegimeClass::Periodic || r.regime == RegimeClass::NoImpacts;
    if (!periodic || r.multiplicity < 1 || r.stroboscope.size() != static_cast<std::size_t>(r.multiplicity)) continue;
    orbits.push_back({static_cast<int>(i), r.stroboscope, scale_of(r.stroboscope, omega)});
  }
  return orbits;
}

std::optional<int> captured_by(const std::vector<StroboscopicPoint>& samples, const std::vector<KnownOrbit>& orbits,
                               double tolerance) {
  for (const KnownOrbit& orbit : orbits) {
    const std::size_t k = orbit.points.size();
    if (samples.size() < k + 2) continue;
    for (std::size_t shift = 0; shift < k; ++shift) {
      bool follows = true;
      for (std::size_t j = 0; j < k + 2 && follows; ++j)
        follows = scaled_distance(samples[samples.size() - 1 - j], orbit.points[(shift + k - j % k) % k],
                                  orbit.scale) <= tolerance;
      if (follows) return orbit.index;
    }
  }
  return std::nullopt;
}

}  // namespace vibroimpact
