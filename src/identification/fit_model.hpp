// SPDX-License-Identifier: MIT
#pragma once
// Private to identification/: the model of the fit. The weighted residuals as a function of
// the scaled parameters (value / scale), and their Jacobian by finite differences.
#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/identification/identify.hpp"
#include "vibroimpact/identification/model_sampling.hpp"

namespace vibroimpact {

/// One channel compared in the fit.
struct UsedChannel {
  MeasuredChannel channel;
  std::vector<double> measured;  // SI
  double sigma = 1.0;            // noise std, SI
  bool estimated = false;
  bool noise_estimated = false;
};

/// The weighted residuals as a function of the scaled parameters: the model of the fit.
/// Thread-safe: evaluate() only reads shared state (and counts in atomics).
class ResidualModel {
 public:
  ResidualModel(Case fit_case, std::vector<std::string> keys, std::vector<double> scales, std::vector<double> times,
                std::vector<UsedChannel> channels, SamplingOptions sampling)
      : case_(std::move(fit_case)),
        keys_(std::move(keys)),
        scales_(std::move(scales)),
        times_(std::move(times)),
        channels_(std::move(channels)),
        sampling_(sampling) {}

  std::size_t parameter_count() const { return keys_.size(); }
  std::size_t residual_count() const { return times_.size() * channels_.size(); }
  const std::vector<UsedChannel>& channels() const { return channels_; }
  const std::vector<double>& times() const { return times_; }
  const std::vector<double>& scales() const { return scales_; }
  const SamplingOptions& sampling() const { return sampling_; }

  /// The case at scaled parameters x (not validated).
  Case case_at(const double* x) const {
    Case c = case_;
    for (std::size_t j = 0; j < keys_.size(); ++j) set_case_value(c, keys_[j], x[j] * scales_[j]);
    return c;
  }

  /// Simulates at x; false when the case is invalid there or the run did not finish.
  bool sample(const double* x, SampledSimulation& out) const {
    ++simulations;
    try {
      out = sample_simulation(case_at(x), times_, sampling_);
    } catch (const InvalidCase&) {
      ++failures;
      return false;
    } catch (const InputError&) {
      ++failures;
      return false;
    }
    if (out.status != RunStatus::Finished) {
      ++failures;
      return false;
    }
    return true;
  }

  /// r[k * N + i] = (simulated - measured) / sigma_k for channel k at sample i.
  bool evaluate(const double* x, double* r) const {
    SampledSimulation s;
    if (!sample(x, s)) return false;
    const std::size_t n = times_.size();
    for (std::size_t k = 0; k < channels_.size(); ++k) {
      const auto& ch = channels_[k];
      const auto& sim = s.motion[ch.channel];
      for (std::size_t i = 0; i < n; ++i) {
        const double v = (sim[i] - ch.measured[i]) / ch.sigma;
        if (!std::isfinite(v)) {
          ++failures;
          return false;
        }
        r[k * n + i] = v;
      }
    }
    return true;
  }

  mutable std::atomic<long> simulations{0};
  mutable std::atomic<long> failures{0};

 private:
  Case case_;
  std::vector<std::string> keys_;
  std::vector<double> scales_;
  std::vector<double> times_;
  std::vector<UsedChannel> channels_;
  SamplingOptions sampling_;
};

/// Finite-difference settings of the Jacobian, in scaled parameters.
struct DifferenceScheme {
  FiniteDifference method = FiniteDifference::Forward;
  double relative_step = 1e-6;
  std::vector<double> lower, upper;  // scaled bounds
  int threads = 1;
};

/// Jacobian J (row-major m x n) of the residuals at x, whose residuals r0 are known.
/// Steps are one-sided inwards at a bound; a failed perturbed simulation is retried on the
/// other side. False when a column cannot be formed.
bool finite_difference_jacobian(const ResidualModel& model, const DifferenceScheme& scheme, const double* x,
                                const double* r0, double* jacobian);

}  // namespace vibroimpact
