// SPDX-License-Identifier: MIT
#pragma once
// Private to analysis/: phase 1 of analyse_regime, settling the transient.
//
// The machine is run from the start and sampled once per period (the stroboscope). After
// every sample one decision is taken (TransientSampler::judge): keep sampling, stop because
// the samples repeat at some lag, stop because they follow a known attractor (capture), or
// stop to jump to the extrapolated limit of a contracting map and go on from there.
#include <cstddef>
#include <optional>
#include <variant>
#include <vector>

#include "known_orbit_capture.hpp"
#include "regime_setup.hpp"
#include "vibroimpact/analysis/known_tracks.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

/// The decisions after one stroboscopic sample.
struct KeepSampling {};
struct SamplesRepeat {
  int lag = 0;
};  // the smallest lag within the tolerance
struct CapturedByKnown {
  int index = 0;          // into analyse_regime's `known`
  bool by_track = false;  // by a known transient leading there, not the orbit itself
  bool by_cloud = false;  // by a known irregular attractor's cloud (captured_by_cloud)
};
struct JumpToLimit {
  MachineState state;
};  // the extrapolated limit, at the sample's instant
using TransientDecision = std::variant<KeepSampling, SamplesRepeat, CapturedByKnown, JumpToLimit>;

/// The samples of the transient and the decision each new one leads to.
class TransientSampler {
 public:
  /// `tracks` (may be null): known transients that capture a start too (known_tracks.hpp).
  TransientSampler(const RegimeSetup& setup, const std::vector<RegimeReport>& known, const KnownTrackIndex* tracks);

  /// Adds the sample of `s` and decides: capture first (by a known orbit, then a known track), then (after min_transient_periods)
  /// the repeat test, then an extrapolation jump if the samples nearly repeat, else capture by
  /// a known irregular attractor. A jump replaces the sample by the limit.
  TransientDecision judge(const MachineState& s);

  std::vector<StroboscopicPoint>& points() { return points_; }

 private:
  const RegimeSetup& setup_;
  std::vector<KnownOrbit> orbits_;  // empty: no capture
  std::vector<KnownCloud> clouds_;  // empty: no capture by irregular attractors
  const std::vector<RegimeReport>* known_ = nullptr;  // the attractors the clouds are of
  const KnownTrackIndex* tracks_ = nullptr;  // null: no capture by known transients
  bool may_extrapolate_ = false;
  std::vector<StroboscopicPoint> points_;
  std::size_t last_jump_ = 0;  // sample count at the last jump (later samples are post-jump)
};

/// What settling the transient ended with.
struct SettledTransient {
  SimulationResult run;                   // the last leg: status and final state
  std::vector<StroboscopicPoint> points;  // every sample, a jump's sample replaced by its limit
  std::optional<int> repeat_lag;          // the samples repeat at this lag (before divisor checks)
  std::optional<int> captured_by;         // index into `known` of the capturing attractor
  bool captured_by_track = false;         // by a known transient leading to it (known_tracks.hpp)
  bool captured_by_cloud = false;         // by a known irregular attractor's cloud
  int extrapolations = 0;                 // jumps to an extrapolated limit
};

/// Runs from setup.start until the samples repeat, a known attractor captures the run, or
/// max_transient_periods have passed; after a jump the run goes on from the limit. `tracks`
/// (may be null): known transients that capture the run too.
SettledTransient settle_transient(const RegimeSetup& setup, const std::vector<RegimeReport>& known,
                                  const KnownTrackIndex* tracks = nullptr);

}  // namespace vibroimpact
