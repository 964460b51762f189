// SPDX-License-Identifier: MIT
#pragma once
// How to run a machine, as opposed to what the machine is (model/case.hpp): the integrator's
// settings and what a run records. A case file holds both (formats/case_file.hpp: CaseFile,
// tables [solver] and [output]); simulate() takes them in SimulateOptions, and the analyses
// in their own options. Plain values with the defaults of the case-file schema.

namespace vibroimpact {

/// dopri5, rk4 (explicit); rosenbrock: Rodas4, linearly implicit and L-stable, for stiff
/// machines; auto: dopri5 unless the run-cost estimate says the explicit method would be
/// stiff-limited (simulation/run_cost.hpp: resolved_method), then rosenbrock; dop853:
/// Dormand-Prince 8(5,3), explicit, order 8; exact_flight: free flight in closed form, dop853
/// in contact (simulation/exact_flight.hpp; dop853 everywhere for a case without the closed
/// form). New methods are listed last: the others keep their values.
enum class IntegrationMethod { DormandPrince54, RungeKutta4, Rosenbrock, Auto, DormandPrince853, ExactFlight };

/// The integrator's settings (case-file table [solver]).
struct SolverOptions {
  IntegrationMethod method = IntegrationMethod::DormandPrince54;
  double relative_tolerance = 1e-8;            // 1
  double absolute_tolerance_m = 1e-10;         // m, displacements; velocities use it times omega
  double max_step_s = 0.0;                     // s; 0: period / 5
  double rk4_step_s = 0.0;                     // s, fixed step for RK4; 0: period / 2000
  double min_step_s = 1e-14;                   // s
  long max_steps = 200'000'000;                // step budget of the run
  /// MB (1e6 bytes): memory budget of what a run holds as it goes (time-series rows kept in
  /// memory, the impact list, stroboscopic samples; capacity counted). Beyond it the run ends
  /// as RunStatus::MemoryBudgetExceeded with what it has. Streamed rows do not count.
  double max_memory_mb = 4000.0;
  int guard_samples_per_step = 4;              // dense-output samples per step scanned for events, 1..kMaxGuardSamples
  static constexpr int kMaxGuardSamples = 32;  // the integrator's limit (integration/earliest_crossing.hpp)
  double divergence_bound_m = 10.0;            // m, |w| beyond this is "diverged"
};

/// What a run records (case-file table [output]).
struct OutputOptions {
  double sample_rate_hz = 2000.0;  // Hz, time-series rows per second of machine time; 0: every step
  bool timeseries = true;          // record the time series (and write timeseries.csv)
};

/// Throw vibroimpact::InvalidCase naming the case-file key ("solver.rtol", ...,
/// "output.sample_rate") of the first setting out of range.
void validate(const SolverOptions& s);
void validate(const OutputOptions& o);

}  // namespace vibroimpact
