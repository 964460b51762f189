// SPDX-License-Identifier: MIT
#include "known_orbit_capture.hpp"

#include <algorithm>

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

std::vector<KnownCloud> known_clouds(const std::vector<RegimeReport>& known) {
  constexpr std::size_t kMinPoints = 8;  // clouds_overlap's least sample
  std::vector<KnownCloud> clouds;
  for (std::size_t i = 0; i < known.size(); ++i) {
    const RegimeReport& r = known[i];
    const bool irregular = r.regime == RegimeClass::QuasiPeriodic || r.regime == RegimeClass::Chaotic;
    if (irregular && r.stroboscope.size() >= kMinPoints) clouds.push_back({static_cast<int>(i), r.stroboscope});
  }
  return clouds;
}

std::optional<int> captured_by_cloud(std::span<const StroboscopicPoint> samples, const std::vector<KnownCloud>& clouds,
                                     double omega_rad_s, std::size_t least_samples) {
  for (const KnownCloud& cloud : clouds) {
    const std::size_t w = cloud.points.size();
    // Disjoint windows of w from the first sample; a sample count short of a whole window waits.
    const std::size_t windows = std::max<std::size_t>(2, (least_samples + w - 1) / w);
    if (samples.size() != windows * w) continue;
    bool inside = true;
    for (std::size_t i = 0; i < windows && inside; ++i) {
      const std::vector<StroboscopicPoint> window(samples.begin() + static_cast<std::ptrdiff_t>(i * w),
                                                  samples.begin() + static_cast<std::ptrdiff_t>((i + 1) * w));
      inside = clouds_overlap(window, cloud.points, omega_rad_s);
    }
    if (inside) return cloud.index;
  }
  return std::nullopt;
}

}  // namespace vibroimpact
