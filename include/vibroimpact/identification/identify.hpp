// SPDX-License-Identifier: MIT
#pragma once
// Identification of case parameters from measured motion (paper section 1.1):
//
//   theta* = argmin_theta  1/2 sum_channels sum_i ((y_sim(t_i; theta) - y_meas(t_i)) / sigma_ch)^2
//
// over any numeric case keys theta (formats/case_keys.hpp: typically the Taylor coefficients
// contact.alpha_pk, also support stiffness or damping, excitation amplitude or phase, the mass
// law's load.ke), each with a start value and bounds. y are the measured channels w1, w2, v1,
// v2, m2; sigma_ch is the noise standard deviation of each channel (given, or estimated from
// the data). Solved with Ceres (Levenberg-Marquardt, bounds by projection), derivatives by
// finite differences of the simulation, several starts, the best kept. The answer carries the
// covariance from the Jacobian at the optimum and warnings for parameters the data cannot
// determine. docs/identification.md states the method, its choices and their reasons.
//
// The simulation always starts at t = 0 from the case's initial conditions (initial.kind =
// static skips most of the start-up transient) and runs to the last measured time; the data may
// start later (a time window), the samples before the first measured time just do not count.
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "vibroimpact/identification/measured_data.hpp"
#include "vibroimpact/identification/model_sampling.hpp"
#include "vibroimpact/identification/signal_estimates.hpp"
#include "vibroimpact/model/case.hpp"

namespace vibroimpact {

/// One unknown: a numeric case key with its start value and bounds, all SI.
struct FittedParameter {
  std::string key;              // e.g. "contact.alpha_10"
  std::optional<double> start;  // unset: the case's current value
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  /// Typical magnitude, SI, used to scale the parameter to O(1) inside the solver
  /// (alpha_10 ~ 2e7 N/m and alpha_01 ~ 1e5 N s/m would otherwise differ by orders).
  /// 0: |start|; if that is 0, the largest finite |bound|; if there is none, an error.
  double scale = 0.0;
};

/// What to compare when a velocity is not measured.
enum class VelocityEstimate {
  None,           // fit the measured channels only (e.g. displacements only)
  SavitzkyGolay,  // derive v1 / v2 from measured w1 / w2 (signal_estimates.hpp) and fit them too
};

enum class FiniteDifference {
  Forward,  // (r(x + h) - r(x)) / h: n extra simulations per Jacobian
  Central,  // (r(x + h) - r(x - h)) / 2h: 2n extra simulations, truncation error O(h^2)
};

struct IdentificationOptions {
  int starts = 3;          // number of starts; the first is the given start values
  std::uint32_t seed = 1;  // std::mt19937 seed of the further starts
  /// Further starts: each parameter is the first start times exp(u), u uniform in
  /// [-ln(1 + start_spread), ln(1 + start_spread)] (start 0: plus start_spread * scale * (2v - 1)),
  /// clamped to the bounds.
  double start_spread = 0.5;
  bool starts_within_bounds = false;  // further starts uniform (log-uniform for positive
                                      // bounds spanning > 10x) between finite bounds instead
  /// The integrator's settings of the simulations inside the fit (the case file's [solver]),
  /// except the tolerances, which are the two below.
  SolverOptions solver{};
  /// Solver tolerances of the simulations inside the fit (they replace solver's): tight,
  /// so that finite differences of relative step `relative_step` stay accurate.
  double simulation_relative_tolerance = 1e-10;
  double simulation_absolute_tolerance_m = 1e-13;
  /// How the model is sampled at the measurement times (model_sampling.hpp).
  SamplingOptions sampling{};
  FiniteDifference finite_difference = FiniteDifference::Forward;
  /// Step of the finite differences relative to the scaled parameter (O(1)), i.e.
  /// h_j = relative_step * max(|theta_j|, scale_j) in SI; one-sided inwards at a bound.
  double relative_step = 1e-6;
  int max_iterations = 60;  // Levenberg-Marquardt iterations per start
  /// Convergence in statistical units: stop when a step changes the cost by less than
  /// cost_tolerance * s^2, s^2 = 2 cost / (m - n) the residual variance (Ceres'
  /// function_tolerance set to 2 cost_tolerance / (m - n)). Moving k standard errors changes
  /// the cost by k^2 s^2 / 2, so 1e-4 stops ~0.014 standard errors from the optimum, above
  /// the cost's jitter from the simulation tolerance and far below the statistical error.
  double cost_tolerance = 1e-4;
  /// Lack-of-fit test: a converged fit whose reduced chi-square (residuals against the noise
  /// std) exceeds the larger of this and 1 + 6 sqrt(2 / (m - n)) (six standard deviations of
  /// the chi-square of a fitting model) ends as LackOfFit. 10 means residuals 3.2 x the noise,
  /// more than a mis-estimated noise level explains.
  double max_reduced_chi_square = 10.0;  // 1, > 1
  double parameter_tolerance = 1e-10;    // Ceres: stop when |delta x| / (|x| + tol) < this
  double gradient_tolerance = 1e-12;     // Ceres: stop when max |projected gradient| < this
  VelocityEstimate velocity_estimate = VelocityEstimate::None;
  SavitzkyGolayOptions savitzky_golay{};
  /// Channels that may be used (if measured); index channel_index(ch). Default: all.
  std::array<bool, kMeasuredChannelCount> use_channel{true, true, true, true, true};
  // Identifiability diagnostics:
  double flat_direction_tolerance = 1e-7;    // singular value / largest one below this: flat
  double max_relative_standard_error = 0.5;  // std error / max(|value|, scale) above this: warn
  double max_correlation = 0.995;            // |correlation| above this: warn
  double bound_tolerance = 1e-6;             // |value - bound| / scale below this: at the bound
  int threads = 0;                           // simulations run at once; 0: hardware threads
  /// Called with a line of progress (a start finished, ...). May be empty.
  std::function<void(const std::string&)> progress;

  /// Throws InputError naming the offending field.
  void validate() const;
};

struct IdentificationProblem {
  Case base_case;         // the model; fitted keys start from its values
  MeasuredData measured;  // SI, already restricted to the time window
  std::vector<FittedParameter> parameters;
  /// Noise standard deviation of each channel, SI (index channel_index(ch)): the residual
  /// weights. 0: estimated from the data (estimate_noise_std). Only their ratios matter for
  /// the fitted values and the standard errors (the covariance is scaled by the residual
  /// variance); their level sets the reported reduced chi-square.
  std::array<double, kMeasuredChannelCount> noise_std{};
  IdentificationOptions options;
};

enum class IdentificationStatus {
  Converged,      // the best start met a Ceres convergence criterion
  NoConvergence,  // the best start ran out of iterations (the values are still the best found)
  Failed,         // no start produced a usable fit (every simulation failed, ...)
  LackOfFit,      // converged, but the residuals far exceed the noise (max_reduced_chi_square)
};
const char* to_string(IdentificationStatus s);

struct ParameterEstimate {
  std::string key;
  std::string unit;             // SI unit of the key, e.g. "N/m"
  double value = 0.0;           // fitted, SI
  double standard_error = 0.0;  // SI; +inf when the data do not determine it
  double start = 0.0, lower = 0.0, upper = 0.0, scale = 0.0;
  bool at_bound = false;
};

struct ChannelResidual {
  MeasuredChannel channel = MeasuredChannel::W1;
  bool estimated = false;        // velocity derived from the displacement (Savitzky-Golay)
  bool noise_estimated = false;  // noise_std estimated from the data, not given
  std::size_t samples = 0;
  double noise_std = 0.0;     // the weight used, SI
  double rms_residual = 0.0;  // RMS of fitted - measured, SI
  double rms_measured = 0.0;  // RMS of the measured values about their mean, SI
};

enum class IdentifiabilityIssue {
  FlatDirection,       // the mismatch does not change along a direction involving the keys
  LargeStandardError,  // standard error above max_relative_standard_error of the value
  AtBound,             // the fit ended at a bound: the optimum may be beyond it
  StrongCorrelation,   // two keys so correlated that mainly a combination of them is determined
};
const char* to_string(IdentifiabilityIssue issue);

struct IdentificationWarning {
  IdentifiabilityIssue issue = IdentifiabilityIssue::FlatDirection;
  std::vector<std::string> keys;
  std::string message;
};

/// One start of the multi-start search.
struct StartOutcome {
  std::vector<double> start;                              // SI
  std::vector<double> end;                                // SI
  double cost = std::numeric_limits<double>::infinity();  // 1/2 sum of weighted squared residuals
  int iterations = 0;
  bool converged = false;
  bool usable = false;  // the solve produced a point whose simulation ran
  std::string message;  // Ceres' termination message
};

struct IdentificationResult {
  IdentificationStatus status = IdentificationStatus::Failed;
  std::string message;
  std::vector<ParameterEstimate> parameters;
  Eigen::MatrixXd covariance;   // SI, n x n; rows/columns of undetermined keys are +inf/NaN
  Eigen::MatrixXd correlation;  // n x n; NaN where undefined
  /// Singular values of the weighted Jacobian in scaled parameters, largest first, divided by
  /// the largest (1, ..., small = nearly flat direction).
  std::vector<double> relative_singular_values;
  std::vector<ChannelResidual> channels;
  double cost = 0.0;                  // 1/2 sum of weighted squared residuals at the optimum
  std::size_t residual_count = 0;     // m
  double residual_variance = 0.0;     // 2 cost / (m - n): the reduced chi-square
  std::size_t impacts_in_window = 0;  // contact onsets between the first and the last measured time
  std::vector<IdentificationWarning> warnings;
  long simulations = 0;  // model runs, all starts and the final covariance
  long failed_simulations = 0;
  int iterations = 0;  // Levenberg-Marquardt iterations, all starts
  double wall_time_s = 0.0;
  std::vector<StartOutcome> starts;
  int best_start = -1;
  Case fitted_case;       // the base case with the fitted values
  MeasuredData measured;  // the data compared: the used channels (incl. estimated)
  MeasuredData fitted;    // the fitted model at the same times and channels

  bool identifiable(std::string_view key) const;  // no warning other than StrongCorrelation names it
};

/// Runs the identification. Throws InvalidCase / InputError for bad input (unknown or
/// inapplicable key, start outside the bounds, no usable channel, too few samples, ...);
/// numerical trouble (simulations failing at some parameters, no convergence) is reported in
/// the result, never thrown. Measured times are counted from the record's start
/// (MeasuredData::record_start_s, else the first sample): the model's t = 0 (initial
/// conditions, excitation phase) is there.
IdentificationResult identify(const IdentificationProblem& problem);

}  // namespace vibroimpact
