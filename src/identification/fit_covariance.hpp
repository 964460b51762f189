// SPDX-License-Identifier: MIT
#pragma once
// Private to identification/: the covariance of the fitted parameters and the warnings for
// parameters the data do not determine.
#include <cstddef>
#include <vector>

#include "fit_inputs.hpp"

namespace vibroimpact {

/// Covariance s^2 (J^T J)^+ of the parameters (s^2 = result.residual_variance) from the
/// weighted Jacobian J (row-major m x n, scaled parameters) at the optimum, by the SVD of J;
/// directions whose singular value is at or below flat_direction_tolerance of the largest are
/// dropped and their keys warned about (FlatDirection; +inf variance, NaN covariance). Fills
/// result.covariance, correlation, relative_singular_values and parameters[].standard_error,
/// and warns of LargeStandardError and StrongCorrelation. An empty `jacobian`: covariance
/// and correlation NaN, no warning.
void estimate_covariance(const std::vector<double>& jacobian, std::size_t m, const ScaledParameters& p,
                         const IdentificationOptions& o, IdentificationResult& result);

/// One AtBound warning per parameter at a bound (ParameterEstimate::at_bound).
void add_bound_warnings(IdentificationResult& result);

}  // namespace vibroimpact
