// SPDX-License-Identifier: MIT
#pragma once
// Private to identification/: how an identification ended, in words.
#include <string>

#include "vibroimpact/identification/identify.hpp"

namespace vibroimpact {

struct FitStatus {
  IdentificationStatus status = IdentificationStatus::Failed;
  std::string message;
};

/// Failed when no start was usable or the best point did not simulate; else Converged or
/// NoConvergence by the best start, with Ceres' message. `result` has its starts and
/// best_start; `have_point`: the best point simulated; `have_jacobian`: its Jacobian was formed.
/// A converged fit whose reduced chi-square exceeds max(max_reduced_chi_square,
/// 1 + 6 sqrt(2 / (m - n))) is LackOfFit (the residuals are not noise).
FitStatus fit_status(const IdentificationResult& result, bool have_point, bool have_jacobian,
                     double max_reduced_chi_square);

}  // namespace vibroimpact
