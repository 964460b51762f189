// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/known_tracks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

#include "known_orbit_capture.hpp"

namespace vibroimpact {
namespace {

constexpr int kCoordinateBits = 14;  // per coordinate of the grid box; 4 x 14 + 8 scale bits
constexpr double kCoordinateLimit = (1 << (kCoordinateBits - 1)) - 1;

/// The point in units of the grid box (boxes of twice the tolerance: a query box of +-
/// tolerance then meets at most two boxes per coordinate).
std::array<double, 4> box_units(const StroboscopicPoint& p, const PointScale& s, double tolerance) {
  const double l = 2.0 * tolerance * s.length_m, v = 2.0 * tolerance * s.velocity_mps;
  return {p.w1 / l, p.v1 / v, p.w2 / l, p.v2 / v};
}

std::uint64_t box_key(std::size_t scale, const std::array<long, 4>& box) {
  std::uint64_t key = scale;
  for (long b : box) {
    const long clamped = std::clamp<long>(b, -static_cast<long>(kCoordinateLimit), static_cast<long>(kCoordinateLimit));
    key = (key << kCoordinateBits) | static_cast<std::uint64_t>(clamped + (1L << (kCoordinateBits - 1)));
  }
  return key;
}

/// The box index of a coordinate in box units, clamped (a far point shares the edge box; the
/// distance test still decides).
long box_index(double u) { return static_cast<long>(std::floor(std::clamp(u, -kCoordinateLimit, kCoordinateLimit))); }

std::array<long, 4> box_of(const std::array<double, 4>& u) {
  return {box_index(u[0]), box_index(u[1]), box_index(u[2]), box_index(u[3])};
}

bool finite(const StroboscopicPoint& p) {
  return std::isfinite(p.w1) && std::isfinite(p.v1) && std::isfinite(p.w2) && std::isfinite(p.v2);
}

bool same_scale(const PointScale& a, const PointScale& b) {
  return a.length_m == b.length_m && a.velocity_mps == b.velocity_mps;
}

}  // namespace

KnownTrackIndex::KnownTrackIndex(const std::vector<KnownTrack>& tracks, const std::vector<RegimeReport>& known,
                                 double omega_rad_s, double tolerance, int periods)
    : tolerance_(tolerance), periods_(static_cast<std::size_t>(std::max(1, periods))) {
  if (!(tolerance > 0.0)) return;
  const std::vector<KnownOrbit> orbits = known_orbits(known, omega_rad_s);
  for (const KnownTrack& t : tracks) {
    const auto orbit = std::find_if(orbits.begin(), orbits.end(), [&](const KnownOrbit& o) { return o.index == t.attractor; });
    if (orbit == orbits.end() || t.points.size() < periods_) continue;
    auto scale = std::find_if(scales_.begin(), scales_.end(), [&](const PointScale& s) { return same_scale(s, orbit->scale); });
    if (scale == scales_.end()) scale = scales_.insert(scales_.end(), orbit->scale);
    const auto scale_id = static_cast<std::size_t>(scale - scales_.begin());
    const auto track_id = static_cast<std::uint32_t>(tracks_.size());
    tracks_.push_back({t.attractor, orbit->scale, t.points});
    // A point is a candidate end of a followed stretch only with periods - 1 points before it,
    // and only where the whole stretch moves: a track that lingers (moves less than the
    // tolerance in k periods) is near an invariant set there, which may be another
    // attractor or a saddle on a basin boundary.
    const std::size_t k = orbit->points.size();
    std::size_t moving_run = 0;
    for (std::size_t j = 0; j < t.points.size(); ++j) {
      const bool moving = finite(t.points[j]) &&
                          (j < k || scaled_distance(t.points[j], t.points[j - k], orbit->scale) > tolerance);
      moving_run = moving ? moving_run + 1 : 0;
      if (moving_run < periods_) continue;
      entries_.push_back({box_key(scale_id, box_of(box_units(t.points[j], orbit->scale, tolerance))), track_id,
                          static_cast<std::uint32_t>(j)});
    }
  }
  std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
    return std::tie(a.key, a.track, a.index) < std::tie(b.key, b.track, b.index);
  });
}

bool KnownTrackIndex::follows(const std::vector<StroboscopicPoint>& samples, const Entry& e) const {
  const Track& t = tracks_[e.track];
  const std::size_t n = samples.size();
  double last = 0.0;
  for (std::size_t q = 0; q < periods_; ++q) {
    const double d = scaled_distance(samples[n - 1 - q], t.points[e.index - q], t.scale);
    if (!(d <= tolerance_)) return false;
    if (q == 0) last = d;
    if (q + 1 == periods_ && periods_ > 1 && last > d) return false;  // separating: near a boundary
  }
  return true;
}

std::optional<int> KnownTrackIndex::captured_by(const std::vector<StroboscopicPoint>& samples) const {
  if (entries_.empty() || samples.size() < periods_ || !finite(samples.back())) return std::nullopt;
  for (std::size_t g = 0; g < scales_.size(); ++g) {
    const std::array<double, 4> u = box_units(samples.back(), scales_[g], tolerance_);
    std::array<long, 4> lo{}, hi{};
    for (std::size_t i = 0; i < 4; ++i) {
      lo[i] = box_index(u[i] - 0.5);
      hi[i] = box_index(u[i] + 0.5);
    }
    std::array<long, 4> b = lo;
    for (b[0] = lo[0]; b[0] <= hi[0]; ++b[0])
      for (b[1] = lo[1]; b[1] <= hi[1]; ++b[1])
        for (b[2] = lo[2]; b[2] <= hi[2]; ++b[2])
          for (b[3] = lo[3]; b[3] <= hi[3]; ++b[3]) {
            const std::uint64_t key = box_key(g, b);
            auto it = std::lower_bound(entries_.begin(), entries_.end(), key,
                                       [](const Entry& e, std::uint64_t k) { return e.key < k; });
            for (; it != entries_.end() && it->key == key; ++it)
              if (follows(samples, *it)) return tracks_[it->track].attractor;
          }
  }
  return std::nullopt;
}

std::vector<StroboscopicPoint> track_before_capture(const std::vector<StroboscopicPoint>& samples,
                                                    const RegimeReport& attractor, double omega_rad_s,
                                                    double capture_tolerance) {
  const std::vector<KnownOrbit> orbits = known_orbits({attractor}, omega_rad_s);
  if (orbits.empty() || !(capture_tolerance > 0.0)) return {};
  std::vector<StroboscopicPoint> track;
  for (const StroboscopicPoint& p : samples) {
    track.push_back(p);
    if (captured_by(track, orbits, capture_tolerance)) break;
  }
  return track;
}

}  // namespace vibroimpact
