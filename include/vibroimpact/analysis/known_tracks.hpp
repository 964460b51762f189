// SPDX-License-Identifier: MIT
#pragma once
// Capture by known transients (after the recurrence algorithm of DynamicalSystems.jl's
// basins_of_attraction, which labels a trajectory once it visits a state-space cell that an
// earlier trajectory with a known fate visited).
//
// A track is the stroboscopic samples x_0, x_1, ... of a start that went on to a known
// periodic attractor. A new start has reached that attractor when its last m samples follow m
// consecutive points of one track, each within the tolerance:
//     max over q = 0..m-1 of d(s_{n-q}, x_{j-q}) <= tolerance   for some track and index j,
// d the scaled max-norm distance of period_detection.hpp, scaled by the attractor's own orbit
// spread (the scale of capture by the orbit itself, known_orbit_capture). The comparison is in
// the whole stroboscopic state (w1, v1, w2, v2 at the stroboscope phase), never in a 2-D
// slice of it: a state near a point of the track, followed for m periods as the track was,
// lies on the same side of any basin boundary unless it is within the tolerance of that
// boundary. Requiring m periods (not one point) rejects starts near a boundary, which separate
// from the track along the boundary's unstable direction.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "vibroimpact/analysis/period_detection.hpp"
#include "vibroimpact/analysis/regime.hpp"

namespace vibroimpact {

/// The samples of a transient that ended on attractor `attractor` (an index into the known
/// attractors it is used with).
struct KnownTrack {
  int attractor = -1;
  std::vector<StroboscopicPoint> points;
};

/// An index over tracks for capture; immutable once built, so it may be shared by threads.
class KnownTrackIndex {
 public:
  KnownTrackIndex() = default;
  /// Tracks whose attractor (known[track.attractor]) is periodic with its k points, scaled by
  /// that orbit's spread (scale_of at omega_rad_s); the others are left out.
  KnownTrackIndex(const std::vector<KnownTrack>& tracks, const std::vector<RegimeReport>& known, double omega_rad_s,
                  double tolerance, int periods);

  bool empty() const { return entries_.empty(); }
  /// The attractor whose track the last `periods` samples follow (the first such track point in
  /// a fixed order, whatever the thread), or nullopt.
  std::optional<int> captured_by(const std::vector<StroboscopicPoint>& samples) const;

 private:
  struct Entry {
    std::uint64_t key = 0;     // the grid box of the point (cells of the tolerance's size)
    std::uint32_t track = 0;   // into tracks_
    std::uint32_t index = 0;   // into the track's points
  };
  struct Track {
    int attractor = -1;
    PointScale scale;
    std::vector<StroboscopicPoint> points;
  };
  std::vector<Track> tracks_;
  std::vector<Entry> entries_;  // sorted by (key, track, index)
  std::vector<PointScale> scales_;  // the distinct scales, one grid each
  double tolerance_ = 0.0;
  std::size_t periods_ = 1;

  bool follows(const std::vector<StroboscopicPoint>& samples, const Entry& e) const;
};

/// The part of a start's samples worth keeping as a track: up to the first sample at which
/// the orbit `attractor` (k points) would capture it (within capture_tolerance for k + 2
/// samples, known_orbit_capture), later ones being within the orbit's own neighbourhood.
std::vector<StroboscopicPoint> track_before_capture(const std::vector<StroboscopicPoint>& samples,
                                                    const RegimeReport& attractor, double omega_rad_s,
                                                    double capture_tolerance);

/// What analyse_regime (the overload below) adds to capture by known orbits.
struct RegimeCaptureExtras {
  const KnownTrackIndex* tracks = nullptr;                 // capture by known transients too
  std::vector<StroboscopicPoint>* transient = nullptr;     // receives the transient's samples
};

/// analyse_regime (regime.hpp) that also stops a start following a known track (capture,
/// captured_by = the track's attractor) and hands out its transient samples.
RegimeReport analyse_regime(const Case& c, const MachineState& start, const RegimeOptions& options,
                            const std::vector<RegimeReport>& known, const RegimeCaptureExtras& extras);

}  // namespace vibroimpact
