// SPDX-License-Identifier: MIT
#pragma once
// Private to identification/: the fit's model as a Ceres cost function.
#include <algorithm>
#include <vector>

#include <ceres/ceres.h>

#include "fit_model.hpp"

namespace vibroimpact {

/// Ceres cost function: one parameter block (the scaled parameters), all residuals.
class SimulationCostFunction final : public ceres::CostFunction {
 public:
  SimulationCostFunction(const ResidualModel& model, DifferenceScheme scheme)
      : model_(model), scheme_(std::move(scheme)) {
    set_num_residuals(static_cast<int>(model.residual_count()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(model.parameter_count()));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* x = parameters[0];
    const std::size_t n = model_.parameter_count(), m = model_.residual_count();
    // Ceres evaluates a point several times (for a bounded problem the projected line search
    // evaluates the candidate, then its cost is taken, then cost and Jacobian once the step
    // is accepted): keep the last point's residuals and Jacobian.
    if (!(cache_valid_ && std::equal(x, x + n, cache_x_.begin()))) {
      cache_valid_ = cache_has_jacobian_ = false;
      cache_r_.resize(m);
      if (!model_.evaluate(x, cache_r_.data())) return false;
      cache_x_.assign(x, x + n);
      cache_valid_ = true;
    }
    std::copy(cache_r_.begin(), cache_r_.end(), residuals);
    if (jacobians == nullptr || jacobians[0] == nullptr) return true;
    if (!cache_has_jacobian_) {
      cache_j_.resize(m * n);
      if (!finite_difference_jacobian(model_, scheme_, x, cache_r_.data(), cache_j_.data())) return false;
      cache_has_jacobian_ = true;
    }
    std::copy(cache_j_.begin(), cache_j_.end(), jacobians[0]);
    return true;
  }

 private:
  const ResidualModel& model_;
  DifferenceScheme scheme_;
  mutable bool cache_valid_ = false, cache_has_jacobian_ = false;
  mutable std::vector<double> cache_x_, cache_r_, cache_j_;
};

}  // namespace vibroimpact
