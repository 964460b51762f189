// SPDX-License-Identifier: MIT
#include "vibroimpact/identification/model_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/simulation/machine_state.hpp"

namespace vibroimpact {
namespace {

void check_times(std::span<const double> times_s) {
  for (std::size_t i = 0; i < times_s.size(); ++i) {
    if (!(times_s[i] >= 0.0) || !std::isfinite(times_s[i]))
      throw InputError(fmt::format("sample_simulation: time {} s at index {} is not finite and >= 0", times_s[i], i));
    if (i > 0 && !(times_s[i] > times_s[i - 1]))
      throw InputError(fmt::format("sample_simulation: times must strictly increase (index {})", i));
  }
}

SampledSimulation empty_result(const Case& c, std::span<const double> times_s) {
  SampledSimulation out;
  out.motion.source = c.name;
  out.motion.t_s.assign(times_s.begin(), times_s.end());
  for (auto& v : out.motion.values) v.assign(times_s.size(), std::numeric_limits<double>::quiet_NaN());
  return out;
}

SampledSimulation sample_by_restart(const Case& c, std::span<const double> times_s, const SolverOptions& solver) {
  SampledSimulation out = empty_result(c, times_s);
  SimulateOptions options;
  options.solver = solver;
  options.output.timeseries = false;
  options.record_impacts = false;
  MachineState state = initial_state(c);
  for (std::size_t i = 0; i < times_s.size(); ++i) {
    if (times_s[i] > state.t_s) {
      const SimulationResult r = simulate_from(c, state, times_s[i], options);
      out.steps += r.stats.steps;
      if (r.status != RunStatus::Finished || r.final_state.t_s < times_s[i]) {
        out.status = r.status == RunStatus::Finished ? RunStatus::Cancelled : r.status;
        out.status_message = r.status_message;
        return out;
      }
      state = r.final_state;
    }
    auto& m = out.motion;
    m[MeasuredChannel::W1][i] = state.x[kW1];
    m[MeasuredChannel::W2][i] = state.x[kW2];
    m[MeasuredChannel::V1][i] = state.x[kV1];
    m[MeasuredChannel::V2][i] = state.x[kV2];
    m[MeasuredChannel::M2][i] = state.x[kMass];
  }
  return out;
}

/// Cubic Hermite on [t0, t0 + h] with values y0, y1 and slopes d0, d1, at t0 + s h.
double hermite(double y0, double y1, double d0, double d1, double h, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * y1 + (s3 - s2) * h * d1;
}

/// Lagrange cubic through (x[k], y[k]), k = 0..3, at t.
double lagrange4(const double* x, const double* y, double t) {
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) {
    double w = 1.0;
    for (int j = 0; j < 4; ++j)
      if (j != k) w *= (t - x[j]) / (x[k] - x[j]);
    sum += w * y[k];
  }
  return sum;
}

SampledSimulation sample_by_dense_output(const Case& c, std::span<const double> times_s, double oversampling,
                                         const SolverOptions& solver) {
  SampledSimulation out = empty_result(c, times_s);
  const std::size_t n = times_s.size();
  if (n == 0) return out;
  const double aligned = aligned_uniform_rate(times_s);
  double rate = aligned;
  if (rate <= 0.0) {
    const double span = times_s.back() - times_s.front();
    rate = n > 1 && span > 0.0 ? oversampling * static_cast<double>(n - 1) / span : 1000.0;
  }
  Case run = c;
  run.duration_s = times_s.back() + 3.0 / rate;
  SimulateOptions options;
  options.solver = solver;
  options.output.sample_rate_hz = rate;
  options.output.timeseries = true;
  options.record_impacts = false;
  const SimulationResult r = simulate(run, options);
  out.steps = r.stats.steps;
  out.output_rate_hz = rate;
  out.exact_grid = aligned > 0.0;
  const TimeSeries& s = r.series;
  const std::size_t rows = s.size();
  if (r.status != RunStatus::Finished) {
    out.status = r.status;
    out.status_message = r.status_message;
  }
  const std::vector<double>* cols[kMeasuredChannelCount] = {&s.w1_m, &s.w2_m, &s.v1_mps, &s.v2_mps, &s.m2_kg};
  for (std::size_t i = 0; i < n; ++i) {
    const double t = times_s[i];
    const double pos = t * rate;
    auto k = static_cast<std::size_t>(std::floor(pos));
    const bool on_grid = std::abs(pos - std::round(pos)) <= 1e-9;
    if (on_grid) k = static_cast<std::size_t>(std::llround(pos));
    if (on_grid ? k >= rows : k + 1 >= rows) {
      if (out.status == RunStatus::Finished) {
        out.status = RunStatus::Cancelled;
        out.status_message = fmt::format("the simulation's time series ends at {} s, before the sample at {} s",
                                         rows ? s.t_s.back() : 0.0, t);
      }
      break;
    }
    auto& m = out.motion;
    if (on_grid) {
      for (std::size_t ch = 0; ch < kMeasuredChannelCount; ++ch) m.values[ch][i] = (*cols[ch])[k];
      continue;
    }
    const double h = s.t_s[k + 1] - s.t_s[k];
    const double frac = (t - s.t_s[k]) / h;
    m[MeasuredChannel::W1][i] = hermite(s.w1_m[k], s.w1_m[k + 1], s.v1_mps[k], s.v1_mps[k + 1], h, frac);
    m[MeasuredChannel::W2][i] = hermite(s.w2_m[k], s.w2_m[k + 1], s.v2_mps[k], s.v2_mps[k + 1], h, frac);
    // Four rows k-1..k+2, shifted inwards at the ends of the series.
    const std::size_t first = std::min(k > 0 ? k - 1 : 0, rows >= 4 ? rows - 4 : 0);
    if (rows < 4) {
      for (MeasuredChannel ch : {MeasuredChannel::V1, MeasuredChannel::V2, MeasuredChannel::M2}) {
        const auto& y = *cols[channel_index(ch)];
        m[ch][i] = y[k] + frac * (y[k + 1] - y[k]);
      }
      continue;
    }
    for (MeasuredChannel ch : {MeasuredChannel::V1, MeasuredChannel::V2, MeasuredChannel::M2}) {
      const auto& y = *cols[channel_index(ch)];
      m[ch][i] = lagrange4(&s.t_s[first], &y[first], t);
    }
  }
  return out;
}

}  // namespace

double aligned_uniform_rate(std::span<const double> times_s) {
  if (times_s.size() < 2) return 0.0;
  const double dt = (times_s.back() - times_s.front()) / static_cast<double>(times_s.size() - 1);
  if (!(dt > 0.0)) return 0.0;
  const double k0 = std::round(times_s.front() / dt);
  if (k0 < 0.0) return 0.0;
  for (std::size_t i = 0; i < times_s.size(); ++i)
    if (std::abs(times_s[i] - (k0 + static_cast<double>(i)) * dt) > 1e-9 * dt) return 0.0;
  return 1.0 / dt;
}

SampledSimulation sample_simulation(const Case& c, std::span<const double> times_s, const SamplingOptions& options) {
  check_times(times_s);
  if (!(options.oversampling >= 1.0) || !std::isfinite(options.oversampling))
    throw InputError(fmt::format("sampling oversampling must be finite and >= 1, got {}", options.oversampling));
  validate(c);
  return options.method == SamplingMethod::Restart
             ? sample_by_restart(c, times_s, options.solver)
             : sample_by_dense_output(c, times_s, options.oversampling, options.solver);
}

}  // namespace vibroimpact
