// SPDX-License-Identifier: MIT
#pragma once
// The pure simulation call: Case (the machine) and SimulateOptions (how to run it) in,
// SimulationResult out. No files, no global state.
#include <functional>
#include <string>
#include <vector>

#include "vibroimpact/integration/run_status.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/model/run_settings.hpp"
#include "vibroimpact/simulation/machine_state.hpp"

namespace vibroimpact {

/// Decimated time history at the output rate (columns of timeseries.csv).
struct TimeSeries {
  std::vector<double> t_s, w1_m, w2_m, v1_mps, v2_mps, m2_kg;
  std::vector<double> contact_force_n, support_force_n, dissipated_energy_j;
  std::size_t size() const { return t_s.size(); }
};

/// One row of the time history (one line of timeseries.csv), handed to
/// SimulateOptions::on_timeseries_row as it is produced.
struct TimeSeriesRow {
  double t_s = 0.0, w1_m = 0.0, w2_m = 0.0, v1_mps = 0.0, v2_mps = 0.0, m2_kg = 0.0;
  double contact_force_n = 0.0, support_force_n = 0.0, dissipated_energy_j = 0.0;
};

/// One impact = one contact episode, from onset to release of the force pulse.
/// For the rigid (Newton) law an impact is instantaneous: duration 0, peak force is not
/// defined (reported as the impulse / 0 -> NaN); impulse_n_s carries the transmitted impulse.
struct ImpactRecord {
  double onset_s = 0.0;
  double release_s = 0.0;
  double duration_s = 0.0;
  double impact_velocity_mps = 0.0;  // relative approach velocity v2 - v1 at onset
  double peak_force_n = 0.0;
  double impulse_n_s = 0.0;
  double dissipated_energy_j = 0.0;
  double mass_lost_kg = 0.0;
};

struct SolverStatistics {
  long steps = 0;
  long rejected_steps = 0;
  long rhs_evaluations = 0;
  long events = 0;
};

struct SimulationResult {
  /// Why the run ended, as the integrator reported it (RunStatus::StoppedByObserver when
  /// on_stroboscope stopped it, Cancelled when progress did; ended_as_asked() for both ends
  /// a caller asked for).
  RunStatus status = RunStatus::Finished;
  std::string status_message;  // why the run ended, human readable
  TimeSeries series;             // empty when the rows went to SimulateOptions::on_timeseries_row
  std::size_t timeseries_rows = 0;  // rows recorded (into series or to on_timeseries_row)
  std::vector<ImpactRecord> impacts;
  double max_contact_force_n = 0.0;
  double max_support_force_n = 0.0;
  /// Half the peak-to-peak frame displacement over the last `steady_fraction` of the run, m.
  double frame_amplitude_m = 0.0;
  double load_amplitude_m = 0.0;  // the same for the load's w2
  double final_mass_kg = 0.0;
  double dissipated_energy_j = 0.0;
  SolverStatistics stats;
  double wall_time_s = 0.0;
  MachineState final_state;
  std::vector<MachineState> stroboscope;  // stroboscopic samples, if asked for
};

struct SimulateOptions {
  SolverOptions solver{};  // the integrator's settings (case-file table [solver])
  /// The time series: recorded at output.sample_rate_hz when output.timeseries is set.
  OutputOptions output{};
  /// When set, every time-series row goes here as it is produced instead of into
  /// SimulationResult::series, so memory does not grow with the run (the CLI streams it to
  /// timeseries.csv and into the figures' decimation). Called from the stepping loop: keep it
  /// cheap (amortised constant time).
  std::function<void(const TimeSeriesRow&)> on_timeseries_row;
  bool record_impacts = true;
  double steady_fraction = 0.2;  // tail of the run used for frame_amplitude_m
  /// Called now and then with the fraction of machine time done; return false to cancel
  /// (the run ends with RunStatus::Cancelled).
  std::function<bool(double fraction)> progress;
  /// Stroboscopic (Poincare) sampling: the state at t = offset + n * period (period 0 = off).
  /// Samples go to SimulationResult::stroboscope; the callback, if set, may stop the run
  /// (return false) e.g. once the steady regime is recognised: RunStatus::StoppedByObserver.
  double stroboscope_period_s = 0.0;
  double stroboscope_offset_s = 0.0;
  std::function<bool(const MachineState&)> on_stroboscope;
};

/// Initial machine state for the case's initial conditions at t = 0.
MachineState initial_state(const Case& c);

/// The contact mode consistent with a continuous state: pressing (soft laws) or sticking
/// (rigid law) when the bodies touch and the contact would push; separated otherwise.
ContactMode consistent_contact_mode(const Case& c, const ContinuousState& x);

/// Simulates the case from its initial conditions over [0, c.duration_s]. Validates the case
/// and options.solver / options.output first (InvalidCase).
SimulationResult simulate(const Case& c, const SimulateOptions& options = {});

/// Simulates from a given state to t_end (no time series unless asked). Used by the
/// steady-state analysis and, later, shooting: the flow map  state(t0) -> state(t_end).
SimulationResult simulate_from(const Case& c, const MachineState& start, double t_end_s,
                               const SimulateOptions& options = {});

}  // namespace vibroimpact
