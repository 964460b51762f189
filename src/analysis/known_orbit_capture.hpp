// SPDX-License-Identifier: MIT
#pragma once
// Private to analysis/: capture of a start by an attractor already found for the same case.
// A start whose last k + 2 stroboscopic samples follow the k points of a known periodic
// orbit, in order, has reached that orbit: its transient need not be run to the end. A start
// whose recent samples overlap the stroboscopic cloud of a known quasi-periodic or chaotic
// attractor (RegimeOptions::capture_irregular) has reached that one.
#include <optional>
#include <span>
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

/// A known quasi-periodic or chaotic attractor to capture starts by: the stroboscopic samples
/// of its steady window (RegimeReport::stroboscope).
struct KnownCloud {
  int index = -1;                         // into the `known` reports it was taken from
  std::vector<StroboscopicPoint> points;  // the window's samples, at least 8
};

/// The quasi-periodic and chaotic reports of `known` whose window holds at least 8 samples.
std::vector<KnownCloud> known_clouds(const std::vector<RegimeReport>& known);

/// The index of the first known cloud (W samples) such that `samples`, cut into n disjoint
/// windows of W from its first, each overlap it by clouds_overlap (regime.hpp: the very test
/// same_attractor merges two windows of one irregular set by), n = max(2, ceil(least_samples /
/// W)); or nullopt. Decided only when `samples` holds exactly n W (one decision per cloud, at
/// the sample that completes the last window).
std::optional<int> captured_by_cloud(std::span<const StroboscopicPoint> samples, const std::vector<KnownCloud>& clouds,
                                     double omega_rad_s, std::size_t least_samples);

}  // namespace vibroimpact
