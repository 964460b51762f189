// SPDX-License-Identifier: MIT
#include "fit_status.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace vibroimpact {

FitStatus fit_status(const IdentificationResult& result, bool have_point, bool have_jacobian,
                     double max_reduced_chi_square) {
  FitStatus out;
  if (result.best_start < 0 || !have_point) {
    out.status = IdentificationStatus::Failed;
    out.message = result.best_start < 0
                      ? fmt::format("no start produced a usable fit (first start: {})", result.starts.front().message)
                      : "the simulation at the best parameters failed";
    return out;
  }
  const StartOutcome& best = result.starts[static_cast<std::size_t>(result.best_start)];
  if (best.converged) {
    out.status = IdentificationStatus::Converged;
    out.message =
        fmt::format("converged (start {} of {}): {}", result.best_start + 1, result.starts.size(), best.message);
  } else {
    out.status = IdentificationStatus::NoConvergence;
    out.message = fmt::format("best start ({} of {}) did not converge: {}", result.best_start + 1, result.starts.size(),
                              best.message);
  }
  const double dof = static_cast<double>(result.residual_count) - static_cast<double>(result.parameters.size());
  const double limit = std::max(max_reduced_chi_square, 1.0 + 6.0 * std::sqrt(2.0 / std::max(dof, 1.0)));
  if (out.status == IdentificationStatus::Converged && !(result.residual_variance <= limit)) {
    out.status = IdentificationStatus::LackOfFit;
    out.message = fmt::format(
        "lack of fit: the reduced chi-square {:.4g} is above {:.4g} (residuals {:.3g} x the noise std): the model at "
        "the fitted values does not explain the data (start {} of {}: {})",
        result.residual_variance, limit, std::sqrt(result.residual_variance), result.best_start + 1,
        result.starts.size(), best.message);
  }
  if (!have_jacobian) out.message += "; the Jacobian at the optimum could not be formed (no covariance)";
  return out;
}

}  // namespace vibroimpact
