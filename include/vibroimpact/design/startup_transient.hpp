// SPDX-License-Identifier: MIT
#pragma once
// Start-up and run-down of the vibrator: the excitation frequency ramps linearly from
// `start_hz` to the working frequency at `rate_hz_per_s` (model/excitation.hpp, FrequencyRamp)
// and, for the run-down, from the working frequency down to `run_down_end_hz`. On the way it
// passes the natural frequencies of the machine on its supports (about 2.5-2.9 Hz for the
// paper's machine), where the transient resonance peak of the frame displacement and of the
// support force occurs; this peak often sizes the springs.
//
// Transient resonance of a linear oscillator (Lewis 1932; e.g. Markert & Seidler 2001): the
// faster the passage, the lower the peak and the later (above the natural frequency on a
// run-up, below it on a run-down) it occurs; very slow passages approach the stationary
// resonance peak.
//
// The vibrator: a real unbalance gives a force growing with the square of the frequency. A
// case with excitation.kind = force gives the amplitude A at the working frequency; with
// `force_scales_with_frequency` the transient uses the equivalent unbalance
// m_e e = A / (2 pi nu)^2, i.e. A(t) = A (f(t) / nu)^2. A case with kind = unbalance already
// scales. Prescribed motion cannot be ramped (InvalidCase).
//
// The run-up is made with the load at `run_up_mass_kg` (default: the mass law's initial mass,
// the machine starts loaded), starting at rest in static equilibrium; the run-down at
// `run_down_mass_kg` (default: the final mass, the cast alone), after `settle_s` at the
// working frequency. Pure: no I/O.
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

struct StartupOptions {
  /// The integrator's settings; the runs bound the step by a fifth of the working period.
  SolverOptions solver{};
  double start_hz = 0.0;                    // run-up start frequency, Hz (>= 0, below the working one)
  double rate_hz_per_s = 1.0;               // |df/dt| of both ramps, Hz/s (> 0)
  double settle_s = 2.0;                    // at the working frequency after the run-up / before the run-down, s
  bool run_down = true;                     // also simulate the run-down
  double run_down_end_hz = 0.5;             // run-down target frequency, Hz (> 0, below the working one)
  bool force_scales_with_frequency = true;  // see the header comment
  std::optional<double> run_up_mass_kg;     // default: initial mass of the mass law
  std::optional<double> run_down_mass_kg;   // default: final mass of the mass law
  double samples_per_period = 100.0;        // recorded samples per working period (> 0)
  double resonance_window_factor = 2.0;     // resonance peak: searched where f <= this x the upper natural frequency
  /// Set to true (Ctrl-C, another thread): the run under way ends within 256 steps
  /// (RunStatus::Cancelled). Not an option of the field lists.
  const std::atomic<bool>* cancel = nullptr;

  /// Throws InvalidCase naming the field ("startup.<field>").
  void validate(const Case& c) const;
};

/// The natural frequencies of the machine on its supports, linearised at the static
/// equilibrium: low = sqrt(K / (m1 + m2)) (load resting on the grid), high = sqrt(K / m1)
/// (load in flight), both / 2 pi, with K the tangent support stiffness at the equilibrium.
/// For a multi-stage spring the band is widened to cover C1 alone as well.
struct NaturalFrequencyBand {
  double low_hz = 0.0;
  double high_hz = 0.0;
};
NaturalFrequencyBand support_natural_frequencies(const Case& c, double load_mass_kg);

/// A maximum of a transient quantity: its value, when, and at which excitation frequency.
struct TransientPeak {
  double value = 0.0;
  double time_s = 0.0;
  double frequency_hz = 0.0;
};

/// One ramp (run-up or run-down).
struct TransientPassage {
  std::string name;  // "run-up" or "run-down"
  double load_mass_kg = 0.0;
  double from_hz = 0.0, to_hz = 0.0;
  double ramp_duration_s = 0.0;              // |to - from| / rate
  double static_frame_displacement_m = 0.0;  // w1 of the static equilibrium
  double static_support_force_n = 0.0;       // (m1 + m2) g
  TransientPeak peak_displacement;           // max |w1 - w1 static| over the ramp, m
  TransientPeak peak_support_force;          // max support force over the ramp, N
  TransientPeak resonance_displacement;      // the same within the resonance window (f low enough)
  TransientPeak resonance_support_force;
  double max_impact_force_n = 0.0;         // over the ramp
  double working_frame_amplitude_m = 0.0;  // half peak-to-peak of w1 over the last working period
  RunStatus status = RunStatus::Finished;
  std::string status_message;
  /// Recorded history (ramp and settle; run-down: settle, then ramp), times from the start of
  /// the ramp (run-down: negative while settling), SI.
  std::vector<double> t_s, frequency_hz, w1_m, support_force_n, contact_force_n;
};

struct StartupTransient {
  NaturalFrequencyBand natural_frequencies;  // at the run-up mass
  TransientPassage run_up;
  std::optional<TransientPassage> run_down;
  double wall_time_s = 0.0;
};

/// Simulates the run-up (and run-down) of the design at its working frequency
/// (excitation.frequency).
StartupTransient simulate_startup(const Case& design, const StartupOptions& options = {});

}  // namespace vibroimpact
