// SPDX-License-Identifier: MIT
#pragma once
// The simulated motion at the measurement times: what identification compares with the data.
#include <span>
#include <string>

#include "vibroimpact/identification/measured_data.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

enum class SamplingMethod {
  /// One simulate() run whose output grid is the data's when the data are uniformly sampled
  /// on multiples of their step (exact: the engine's dense output at those times), else
  /// `oversampling` times finer than the data, interpolated: cubic Hermite for w1, w2 (with
  /// v1, v2 as slopes, error O(h^4)), 4-point Lagrange for v1, v2, m2 (O(h^4) where smooth,
  /// O(h * jump of the acceleration) next to a contact onset).
  DenseOutput,
  /// simulate_from() from each sample time to the next: every value is an integrated state
  /// (the method's own order), never an interpolant. Exact at any times, ~10x the cost.
  Restart,
};

struct SamplingOptions {
  SamplingMethod method = SamplingMethod::DenseOutput;
  double oversampling = 8.0;  // DenseOutput, non-uniform data: output rate / mean data rate
  SolverOptions solver{};     // the integrator's settings of the model's runs
};

struct SampledSimulation {
  RunStatus status = RunStatus::Finished;
  std::string status_message;  // why the run ended early, if it did
  /// All five channels (w1, w2, v1, v2, m2) at the requested times, SI. When the run ended
  /// early the samples after its end are NaN.
  MeasuredData motion;
  long steps = 0;               // accepted integration steps
  double output_rate_hz = 0.0;  // DenseOutput: the simulation's output rate; Restart: 0
  bool exact_grid = false;      // DenseOutput: the times were on the output grid (no interpolation)
};

/// Simulates the case from its initial conditions at t = 0 (its duration is ignored) and
/// returns the state at each of `times_s` (strictly increasing, >= 0; throws InputError
/// otherwise, InvalidCase when the case is not valid).
SampledSimulation sample_simulation(const Case& c, std::span<const double> times_s,
                                    const SamplingOptions& options = {});

/// The rate 1/dt when times_s[i] = (k0 + i) dt for an integer k0 >= 0 to within 1e-9 dt
/// (uniform samples on multiples of their step, e.g. t = 0, 0.0005, ...), else 0.
double aligned_uniform_rate(std::span<const double> times_s);

}  // namespace vibroimpact
