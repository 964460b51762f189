// SPDX-License-Identifier: MIT
#include "fit_inputs.hpp"

#include <algorithm>
#include <set>

#include <fmt/format.h>

namespace vibroimpact {

std::vector<PreparedParameter> prepare_parameters(const IdentificationProblem& p) {
  if (p.parameters.empty()) throw InputError("identify: no parameter to fit (give at least one key)");
  std::vector<PreparedParameter> out;
  std::set<std::string> seen;
  for (const auto& fp : p.parameters) {
    if (!seen.insert(fp.key).second) throw InputError(fmt::format("identify: key {} is listed twice", fp.key));
    if (fp.key == "duration")
      throw InputError("duration: the simulated span is the measured data's: it cannot be fitted");
    if (find_case_key(fp.key) && is_run_setting_key(fp.key))
      throw InputError(fmt::format("{}: a run setting, not a property of the machine: it cannot be fitted", fp.key));
    const double current = get_case_value(p.base_case, fp.key);  // throws InvalidCase naming the key
    PreparedParameter q;
    q.key = fp.key;
    q.unit = si_unit(case_key_dimension(p.base_case, fp.key));
    q.start = fp.start.value_or(current);
    q.lower = fp.lower;
    q.upper = fp.upper;
    if (std::isnan(q.lower) || std::isnan(q.upper) || !(q.lower < q.upper))
      throw InputError(fmt::format("{}: lower bound {} must be below upper bound {}", fp.key, q.lower, q.upper));
    if (!std::isfinite(q.start)) throw InputError(fmt::format("{}: start value {} is not finite", fp.key, q.start));
    if (q.start < q.lower || q.start > q.upper)
      throw InputError(fmt::format("{}: start value {} {} is outside the bounds [{}, {}]", fp.key, q.start, q.unit,
                                   q.lower, q.upper));
    if (fp.scale < 0.0 || !std::isfinite(fp.scale))
      throw InputError(fmt::format("{}: scale {} must be finite and >= 0", fp.key, fp.scale));
    q.scale = fp.scale;
    if (q.scale == 0.0) q.scale = std::abs(q.start);
    if (q.scale == 0.0) {
      for (double b : {q.lower, q.upper})
        if (std::isfinite(b)) q.scale = std::max(q.scale, std::abs(b));
    }
    if (q.scale == 0.0)
      throw InputError(
          fmt::format("{}: the start value is 0 and there are no bounds: give a scale (its typical "
                      "magnitude, {}) or a non-zero start",
                      fp.key, q.unit));
    out.push_back(std::move(q));
  }
  return out;
}

std::vector<UsedChannel> prepare_channels(const IdentificationProblem& p) {
  const auto& o = p.options;
  const auto& data = p.measured;
  std::vector<UsedChannel> out;
  for (MeasuredChannel ch : kMeasuredChannels) {
    const std::size_t k = channel_index(ch);
    if (!o.use_channel[k]) continue;
    UsedChannel u{ch, {}, 0.0, false, false};
    double derived_sigma_gain = 0.0;
    if (data.has(ch)) {
      u.measured = data[ch];
    } else if (const auto w = displacement_of(ch); w && o.velocity_estimate == VelocityEstimate::SavitzkyGolay &&
                                                   data.has(*w) && o.use_channel[channel_index(*w)]) {
      const SmoothedDerivative d = savitzky_golay_derivative(data.t_s, data[*w], o.savitzky_golay);
      u.measured = d.derivative;
      u.estimated = true;
      double sum = 0.0;
      for (double g : d.noise_gain) sum += g * g;
      derived_sigma_gain = std::sqrt(sum / static_cast<double>(d.noise_gain.size()));
    } else {
      continue;
    }
    const double given = p.noise_std[k];
    if (!(given >= 0.0) || !std::isfinite(given))
      throw InputError(
          fmt::format("identify: noise std of {} must be finite and >= 0, got {}", channel_name(ch), given));
    if (given > 0.0) {
      u.sigma = given;
    } else {
      u.noise_estimated = true;
      if (u.estimated) {
        const auto w = *displacement_of(ch);
        const double sw =
            p.noise_std[channel_index(w)] > 0.0 ? p.noise_std[channel_index(w)] : estimate_noise_std(data.t_s, data[w]);
        u.sigma = sw * derived_sigma_gain;
      } else {
        u.sigma = estimate_noise_std(data.t_s, u.measured);
      }
      // Noise-free data (synthetic, or a constant mass): fall back to a tiny fraction of the
      // signal, so the weights stay finite.
      double peak = 0.0;
      for (double v : u.measured) peak = std::max(peak, std::abs(v));
      u.sigma = std::max(u.sigma, 1e-9 * std::max(peak, 1e-300));
    }
    out.push_back(std::move(u));
  }
  if (out.empty()) {
    std::string have;
    for (MeasuredChannel ch : data.channels())
      have += std::string(have.empty() ? "" : ", ") + std::string(channel_name(ch));
    throw InputError(fmt::format("identify: no channel to fit (measured: {}; check the channels selected)",
                                 have.empty() ? "none" : have));
  }
  // A noise level for a channel that is not fitted would be silently unused.
  for (MeasuredChannel ch : kMeasuredChannels) {
    const bool used = std::any_of(out.begin(), out.end(), [ch](const UsedChannel& u) { return u.channel == ch; });
    const double given = p.noise_std[channel_index(ch)];
    if (given != 0.0 && !used)
      throw InputError(
          fmt::format("identify: a noise std is given for channel {}, which is not fitted (not "
                      "measured, not estimated from a measured displacement, or not selected)",
                      channel_name(ch)));
  }
  return out;
}

std::string format_values(const std::vector<PreparedParameter>& ps, const std::vector<double>& si) {
  std::string s;
  for (std::size_t j = 0; j < ps.size(); ++j)
    s += fmt::format("{}{} = {:.6g} {}", j ? ", " : "", ps[j].key, si[j], ps[j].unit);
  return s;
}

ScaledParameters scale_parameters(const std::vector<PreparedParameter>& params) {
  ScaledParameters s;
  for (const auto& q : params) {
    s.keys.push_back(q.key);
    s.scales.push_back(q.scale);
    s.lower.push_back(q.lower / q.scale);
    s.upper.push_back(q.upper / q.scale);
    s.first.push_back(q.start / q.scale);
  }
  return s;
}

Case fit_case_at_start(const IdentificationProblem& problem, const std::vector<PreparedParameter>& params) {
  Case fit_case = problem.base_case;
  fit_case.duration_s = std::max(problem.measured.t_s.back(), 1e-9);
  for (const auto& q : params) set_case_value(fit_case, q.key, q.start);
  validate(fit_case);
  return fit_case;
}

SamplingOptions fit_sampling_options(const IdentificationOptions& o) {
  SamplingOptions sampling = o.sampling;
  sampling.solver = o.solver;
  sampling.solver.relative_tolerance = o.simulation_relative_tolerance;
  sampling.solver.absolute_tolerance_m = o.simulation_absolute_tolerance_m;
  validate(sampling.solver);
  return sampling;
}

}  // namespace vibroimpact
