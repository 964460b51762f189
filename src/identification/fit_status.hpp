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
FitStatus fit_status(const IdentificationResult& result, bool have_point, bool have_jacobian);

}  // namespace vibroimpact
