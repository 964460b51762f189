// SPDX-License-Identifier: MIT
#pragma once
// What an engineer reads from one simulation run: the steady state at its end beside the
// whole-run maxima, the accelerations of frame and load, the force passed to the foundation,
// their spectra, and the shake-out intensity.
//
// Steady window: the last `steady_fraction` of the run, cut to whole excitation periods
// (at least one). Accelerations come from the equations of motion evaluated on the recorded
// series (no numerical differentiation):
//   frame  a1 = g + (F - R(w1) - H v1 + f_exc(t)) / m1     (force or unbalance drive)
//          a1 = prescribed acceleration                       (prescribed motion)
//   load   a2 = g - F / m2                                    (the reactive term is left out)
// with F the contact force and R + H v1 the support force (both columns of the series). The
// foundation force is the support force R(w1) + H v1. For the rigid contact law the impulses
// are instantaneous: accelerations between impacts only.
// Multiplicity: the smallest k for which the run's stroboscopic samples in the window repeat
// with lag k (period_detection.hpp; the drift-compensated test when the load mass varies).
#include <optional>
#include <string>
#include <vector>

#include "vibroimpact/analysis/amplitude_spectrum.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

inline constexpr double kStandardGravity_mps2 = 9.80665;  // 1 g

struct RunMeasureOptions {
  double steady_fraction = 0.2;   // tail of the run taken as the steady window, 1
  int max_multiplicity = 12;      // largest k looked for, 1
  double period_tolerance = 1e-3;  // scaled distance for "repeats" (the regime's loose tolerance), 1
  int max_subharmonic = 4;        // spectra mark f/k for k = 2 .. max_subharmonic, 1
  int harmonics = 6;              // spectra mark k f for k = 1 .. harmonics, 1
};

/// One spectral line: a harmonic (order >= 1) or subharmonic f/k (order = -k) of the drive.
struct SpectralLine {
  int order = 1;        // n for n f, -k for f / k
  double frequency_hz = 0.0;
  double amplitude = 0.0;  // peak, in the signal's unit
};

struct SteadyStateMeasures {
  bool available = false;  // false: too short a run, no series or no fixed drive frequency
  std::string note;        // why not available, or how the window was chosen
  double window_start_s = 0.0, window_end_s = 0.0;
  int window_periods = 0;
  int impacts_in_window = 0;
  double impacts_per_period = 0.0;
  double max_contact_force_n = 0.0;  // Fmax in the window (impact records' peaks)
  double max_support_force_n = 0.0;  // largest |support force| of the window's samples
  double frame_amplitude_m = 0.0;    // half peak-to-peak of w1
  double load_amplitude_m = 0.0;     // half peak-to-peak of w2
  std::optional<int> multiplicity;   // detected k (none: not periodic within max_multiplicity)
  std::string regime;                // "periodic, k = 1", "no impacts", "not periodic (k <= 12)"
  // Accelerations and forces over the window (from the samples, so at output.sample_rate):
  double frame_acceleration_amplitude_mps2 = 0.0;  // half peak-to-peak of a1
  double frame_acceleration_peak_mps2 = 0.0;       // largest |a1|
  double load_acceleration_peak_mps2 = 0.0;        // largest |a2|
  double foundation_force_amplitude_n = 0.0;       // half peak-to-peak of R + H v1
  double impact_energy_per_period_j = 0.0;         // contact dissipation per drive period
  double mean_impact_velocity_mps = 0.0;           // mean approach velocity of the window's impacts
  // Spectra (Hann window) of the window's frame acceleration and foundation force:
  AmplitudeSpectrum frame_acceleration_spectrum, foundation_force_spectrum;
  std::vector<SpectralLine> frame_acceleration_lines, foundation_force_lines;
  double excitation_force_amplitude_n = 0.0;  // the drive's force amplitude at the working frequency
  /// Foundation force at the working frequency / excitation force amplitude (force drive only).
  std::optional<double> transmissibility;
};

/// Frame and load accelerations at every sample of the series (m/s^2), per the equations above.
struct AccelerationSeries {
  std::vector<double> t_s, frame_mps2, load_mps2;
};
AccelerationSeries accelerations_of(const Case& c, const TimeSeries& series);

/// The steady-state measures of a finished (or partial) run. Never throws on a short run.
SteadyStateMeasures steady_state_measures(const Case& c, const SimulationResult& result,
                                          const RunMeasureOptions& options = {});
/// The same with the samples taken from `series` instead of result.series (a streamed run's
/// rows of the steady window: SteadyWindowCollector, steady_window_collector.hpp).
SteadyStateMeasures steady_state_measures(const Case& c, const SimulationResult& result, const TimeSeries& series,
                                          const RunMeasureOptions& options = {});

/// Linear transmissibility of the suspended machine as one rigid mass (m1 + m2) on the
/// support's first stage C1 with damping H:  T(r) = sqrt(1 + (2 zeta r)^2) /
/// sqrt((1 - r^2)^2 + (2 zeta r)^2),  r = f / f_n, f_n = sqrt(C1 / m) / 2 pi, zeta = H / (2 sqrt(C1 m)).
double linear_transmissibility(double frequency_hz, double mass_kg, double stiffness_n_per_m,
                               double damping_n_s_per_m);

}  // namespace vibroimpact
