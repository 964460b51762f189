// SPDX-License-Identifier: MIT
#pragma once
// What "safe" means for a design, and the findings that say why a design is not.
//
// A design is safe when, everywhere in its operating envelope, every regime reachable from
// the initial-condition set is the harmonic impacting regime (periodic, k = 1), and the loads
// stay under the limits that are given: impact force Fmax, support force, sigma = Fmax(k) /
// Fmax(1), frame amplitude, the start-up / run-down peaks, Miner's damage per operating hour,
// and the machine keeps doing its job: the grid acceleration stays above its minimum.
// Unset limits are not checked.
#include <cstddef>
#include <limits>
#include <optional>
#include <string>

namespace vibroimpact {

struct DesignLimits {
  bool require_harmonic = true;                       // a subharmonic (k >= 2), quasi-periodic or chaotic regime fails
  bool allow_no_impacts = false;                      // a point where the load never bounces (no shake-out) passes
  std::optional<double> max_impact_force_n;           // Fmax of any reachable regime, N
  std::optional<double> max_support_force_n;          // support force of any reachable regime, N
  std::optional<double> max_sigma;                    // Fmax(k) / Fmax(1), 1
  std::optional<double> max_frame_amplitude_m;        // half peak-to-peak of w1, m
  std::optional<double> max_startup_support_force_n;  // peak support force in run-up / run-down, N
  std::optional<double> max_startup_displacement_m;   // peak |w1 - w1 static| in run-up / run-down, m
  std::optional<double> max_damage_per_hour;          // Miner's damage per operating hour, any component
  /// Performance: the grid acceleration (2 pi nu)^2 A1 (A1 the frame amplitude) of every
  /// reachable impacting regime must reach this many g (g = 9.80665 m/s^2), 1. The shake-out
  /// intensity: a detuned design that no longer shakes the mould out hard enough fails.
  std::optional<double> min_grid_acceleration_g;

  /// Throws InvalidCase naming the field ("limits.<field>") for a non-positive limit.
  void validate() const;
};

enum class FindingKind {
  Regime,         // a regime other than the harmonic one is reachable
  NoImpacts,      // the load does not bounce (no shake-out)
  SolverFailure,  // the run diverged or the solver gave up
  ImpactForce,
  SupportForce,
  Sigma,
  FrameAmplitude,
  StartupSupportForce,
  StartupDisplacement,
  FatigueDamage,
  GridAcceleration,  // performance: the grid acceleration falls below its minimum
};
const char* to_string(FindingKind kind);

/// One reason a design fails: where, what, and the value against its limit.
struct Finding {
  FindingKind kind = FindingKind::Regime;
  std::string where;                                        // "m2 = 5000 kg, nu = 16 Hz", "run-up", "springs"
  std::string what;                                         // "k = 3 reached from 4 of 4 starts, Fmax 141.7 kN"
  double value = std::numeric_limits<double>::quiet_NaN();  // the offending value (SI)
  double limit = std::numeric_limits<double>::quiet_NaN();  // its limit (SI), NaN if none
  std::optional<std::size_t> envelope_point;                // index into EnvelopeGrid::points, if any
};

}  // namespace vibroimpact
