// SPDX-License-Identifier: MIT
#pragma once
// Private to analysis/: capture of a start by an attractor already found for the same case.
// A start whose last k + 2 stroboscopic samples follow the k points of a known periodic
// orbit, in order, has reached that orbit: its transient need not be run to the end.
#include <optional>
#include <vector>

#include "vibroimpact/analysis/period_detection.hpp"
#include "vibroimpact/analysis/regime.hpp"

namespace vibroimpact {

/// A known periodic orbit to capture starts by.
struct KnownOrbit {
  int index = -1;                         // into the `known` reports it was taken from
  std::vector<StroboscopicPoint> points;  // the k points in time order
  PointScale scale;
};

/// The periodic (or impact-free periodic) reports of `known` that carry their k points.
std::vector<KnownOrbit> known_orbits(const std::vector<RegimeReport>& known, double omega_rad_s);

/// The index of the known orbit whose points the last k + 2 samples follow, in order, within
/// `tolerance` (scaled distance), or nullopt.
std::optional<int> captured_by(const std::vector<StroboscopicPoint>& samples, const std::vector<KnownOrbit>& orbits,
                               double tolerance);

}  // namespace vibroimpact
