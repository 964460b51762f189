// SPDX-License-Identifier: MIT
#include "fit_optimum.hpp"

#include <cmath>
#include <limits>

#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

/// The residual summary of channel k (`residuals` valid when have_point).
ChannelResidual channel_residual(const UsedChannel& ch, std::size_t k, std::size_t samples,
                                 const std::vector<double>& residuals, bool have_point) {
  ChannelResidual cr;
  cr.channel = ch.channel;
  cr.estimated = ch.estimated;
  cr.noise_estimated = ch.noise_estimated;
  cr.samples = samples;
  cr.noise_std = ch.sigma;
  double mean = 0.0;
  for (double v : ch.measured) mean += v;
  mean /= static_cast<double>(ch.measured.size());
  double ss = 0.0, sr = 0.0;
  for (std::size_t i = 0; i < samples; ++i) {
    ss += (ch.measured[i] - mean) * (ch.measured[i] - mean);
    if (have_point) sr += (residuals[k * samples + i] * ch.sigma) * (residuals[k * samples + i] * ch.sigma);
  }
  cr.rms_measured = std::sqrt(ss / static_cast<double>(samples));
  cr.rms_residual =
      have_point ? std::sqrt(sr / static_cast<double>(samples)) : std::numeric_limits<double>::quiet_NaN();
  return cr;
}

}  // namespace

FitOptimum evaluate_optimum(const ResidualModel& model, const DifferenceScheme& scheme, const std::vector<double>& best,
                            bool usable) {
  const std::size_t m = model.residual_count(), n = model.parameter_count();
  FitOptimum out;
  out.have_point = usable && model.sample(best.data(), out.fitted);
  if (!out.have_point) return out;
  const std::vector<UsedChannel>& channels = model.channels();
  const std::size_t N = model.times().size();
  out.residuals.resize(m);
  for (std::size_t k = 0; k < channels.size(); ++k) {
    const UsedChannel& ch = channels[k];
    for (std::size_t i = 0; i < N; ++i)
      out.residuals[k * N + i] = (out.fitted.motion[ch.channel][i] - ch.measured[i]) / ch.sigma;
  }
  out.jacobian.resize(m * n);
  if (!finite_difference_jacobian(model, scheme, best.data(), out.residuals.data(), out.jacobian.data()))
    out.jacobian.clear();
  return out;
}

void record_channels(const IdentificationProblem& problem, const std::vector<UsedChannel>& channels,
                     const FitOptimum& optimum, IdentificationResult& result) {
  const std::vector<double>& times = problem.measured.t_s;
  result.measured.source = problem.measured.source;
  result.measured.t_s = times;
  result.fitted.source = problem.base_case.name;
  result.fitted.t_s = times;
  for (std::size_t k = 0; k < channels.size(); ++k) {
    const auto& ch = channels[k];
    result.channels.push_back(channel_residual(ch, k, times.size(), optimum.residuals, optimum.have_point));
    result.measured[ch.channel] = ch.measured;
    if (optimum.have_point) result.fitted[ch.channel] = optimum.fitted.motion[ch.channel];
  }
}

void record_cost_and_impacts(const ResidualModel& model, const std::vector<double>& best, const FitOptimum& optimum,
                             IdentificationResult& result) {
  const std::size_t m = model.residual_count(), n = model.parameter_count();
  const std::vector<double>& times = model.times();
  double cost = 0.0;
  for (double v : optimum.residuals) cost += 0.5 * v * v;
  result.cost = cost;
  result.residual_variance = 2.0 * cost / static_cast<double>(m - n);
  // Impacts in the window: one run with the event-located contact onsets.
  Case c = model.case_at(best.data());
  c.duration_s = times.back();
  SimulateOptions so;
  so.solver = model.sampling().solver;
  so.output.timeseries = false;
  const SimulationResult run = simulate(c, so);
  ++model.simulations;
  for (const auto& imp : run.impacts)
    if (imp.onset_s >= times.front() && imp.onset_s <= times.back()) ++result.impacts_in_window;
}

}  // namespace vibroimpact
