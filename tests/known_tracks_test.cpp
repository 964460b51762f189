// SPDX-License-Identifier: MIT
// Capture by known transients (analysis/known_tracks.hpp), checked against its definition on
// constructed sequences whose distances are known exactly: a start is captured when its last m
// samples follow m consecutive points of a track within the tolerance, the separation not
// growing, and only where the track moves by more than the tolerance in k periods.
#include <gtest/gtest.h>

#include <vector>

#include "vibroimpact/analysis/known_tracks.hpp"

namespace vibroimpact {
namespace {

constexpr double kOmega = 1.0;      // rad/s: with one orbit point at 0 the scale is the 1 mm floor
constexpr double kUnit = 1e-3;      // m (and m/s): one scaled unit
constexpr double kTolerance = 0.1;  // scaled
constexpr int kPeriods = 4;

RegimeReport period_one_orbit_at_origin(RegimeClass regime = RegimeClass::Periodic) {
  RegimeReport r;
  r.regime = regime;
  r.multiplicity = 1;
  r.stroboscope = {StroboscopicPoint{}};
  return r;
}

/// A track along w2 towards the orbit, `step` scaled units a period.
KnownTrack straight_track(double step, int points = 30) {
  KnownTrack t;
  t.attractor = 0;
  for (int j = 0; j < points; ++j) t.points.push_back({0.0, 0.0, kUnit * (20.0 - step * j), 0.0});
  return t;
}

/// The track's points first..first + count - 1, each moved by offsets[q] scaled units in w1.
std::vector<StroboscopicPoint> following(const KnownTrack& t, int first, const std::vector<double>& offsets) {
  std::vector<StroboscopicPoint> s;
  for (std::size_t q = 0; q < offsets.size(); ++q) {
    StroboscopicPoint p = t.points[static_cast<std::size_t>(first) + q];
    p.w1 += kUnit * offsets[q];
    s.push_back(p);
  }
  return s;
}

KnownTrackIndex index_of(const KnownTrack& t, RegimeClass regime = RegimeClass::Periodic) {
  return KnownTrackIndex({t}, {period_one_orbit_at_origin(regime)}, kOmega, kTolerance, kPeriods);
}

TEST(KnownTracks, FollowingWithinTheToleranceIsCaptured) {
  const KnownTrack t = straight_track(0.5);
  EXPECT_EQ(index_of(t).captured_by(following(t, 5, {0.05, 0.05, 0.05, 0.05})), 0);
  // Approaching the track (separation shrinking) is captured too.
  EXPECT_EQ(index_of(t).captured_by(following(t, 5, {0.09, 0.06, 0.04, 0.02})), 0);
}

TEST(KnownTracks, OneSampleOutsideTheToleranceIsNotCaptured) {
  const KnownTrack t = straight_track(0.5);
  EXPECT_FALSE(index_of(t).captured_by(following(t, 5, {0.05, 0.11, 0.05, 0.05})));
  EXPECT_FALSE(index_of(t).captured_by(following(t, 5, {0.05, 0.05, 0.05, 0.11})));
}

TEST(KnownTracks, SeparatingFromTheTrackIsNotCaptured) {
  // Within the tolerance throughout, but moving away along the track: near a basin boundary.
  const KnownTrack t = straight_track(0.5);
  EXPECT_FALSE(index_of(t).captured_by(following(t, 5, {0.02, 0.04, 0.06, 0.08})));
}

TEST(KnownTracks, FewerSamplesThanPeriodsAreNotCaptured) {
  const KnownTrack t = straight_track(0.5);
  EXPECT_FALSE(index_of(t).captured_by(following(t, 5, {0.0, 0.0, 0.0})));
}

TEST(KnownTracks, TheTrackMustBeFollowedInItsOwnOrder) {
  const KnownTrack t = straight_track(0.5);
  std::vector<StroboscopicPoint> reversed = following(t, 5, {0.0, 0.0, 0.0, 0.0});
  std::swap(reversed[0], reversed[3]);
  std::swap(reversed[1], reversed[2]);
  EXPECT_FALSE(index_of(t).captured_by(reversed));
}

TEST(KnownTracks, ALingeringTrackCapturesNothing) {
  // 0.05 scaled a period is less than the tolerance: the track lingers near an invariant set.
  const KnownTrack t = straight_track(0.05);
  EXPECT_TRUE(index_of(t).empty());
  EXPECT_FALSE(index_of(t).captured_by(following(t, 5, {0.0, 0.0, 0.0, 0.0})));
}

TEST(KnownTracks, OnlyTracksOfPeriodicAttractorsAreUsed) {
  const KnownTrack t = straight_track(0.5);
  EXPECT_TRUE(index_of(t, RegimeClass::Chaotic).empty());
  EXPECT_FALSE(index_of(t, RegimeClass::Chaotic).captured_by(following(t, 5, {0.0, 0.0, 0.0, 0.0})));
}

TEST(KnownTracks, FarFromEveryTrackIsNotCaptured) {
  const KnownTrack t = straight_track(0.5);
  EXPECT_FALSE(index_of(t).captured_by(following(t, 5, {3.0, 3.0, 3.0, 3.0})));
}

TEST(KnownTracks, TrackEndsWhereTheOrbitItselfWouldCapture) {
  // Orbit capture needs k + 2 = 3 samples in a row within the capture tolerance 0.1. Steps
  // of 0.04 units from 0.2 give 0.2, 0.16, 0.12, 0.08, 0.04, 0.0, ...: samples 3, 4, 5 are the
  // first three within 0.1, so the track keeps samples 0..5.
  KnownTrack slow;
  for (int j = 0; j < 10; ++j) slow.points.push_back({0.0, 0.0, kUnit * (0.2 - 0.04 * j), 0.0});
  const auto kept = track_before_capture(slow.points, period_one_orbit_at_origin(), kOmega, 0.1);
  EXPECT_EQ(kept.size(), 6u);
}

}  // namespace
}  // namespace vibroimpact
