// SPDX-License-Identifier: MIT
#pragma once
// Private to identification/: the problem checked and put in the solver's terms: the fitted
// parameters with their scales, the channels compared with their noise, the fit's case.
#include <string>
#include <vector>

#include "fit_model.hpp"

namespace vibroimpact {

/// A fitted parameter, checked: start inside the bounds, a positive scale.
struct PreparedParameter {
  std::string key;
  std::string unit;
  double start, lower, upper, scale;
};

/// The parameters of the problem, checked (throws InputError naming the key).
std::vector<PreparedParameter> prepare_parameters(const IdentificationProblem& p);

/// The channels compared, measured or estimated, each with its noise std (given, or estimated
/// from the data). Throws InputError when there is none.
std::vector<UsedChannel> prepare_channels(const IdentificationProblem& p);

/// "key = value unit, ..." for progress lines.
std::string format_values(const std::vector<PreparedParameter>& ps, const std::vector<double>& si);

/// The parameters as the solver sees them: value / scale, bounds likewise.
struct ScaledParameters {
  std::vector<std::string> keys;
  std::vector<double> scales;
  std::vector<double> lower, upper;  // scaled bounds
  std::vector<double> first;         // the given start, scaled
};
ScaledParameters scale_parameters(const std::vector<PreparedParameter>& params);

/// The case the fit simulates: the base case at the start values, run to the last measured
/// time. Throws when it is not valid (bad start values are
/// user input: thrown here, not inside the solver).
Case fit_case_at_start(const IdentificationProblem& problem, const std::vector<PreparedParameter>& params);

/// The sampling of the simulations inside the fit: the options' solver with the fit's tight
/// tolerances (simulation_relative_tolerance, simulation_absolute_tolerance_m). Throws
/// InvalidCase naming the solver key when they are not valid.
SamplingOptions fit_sampling_options(const IdentificationOptions& o);

}  // namespace vibroimpact
