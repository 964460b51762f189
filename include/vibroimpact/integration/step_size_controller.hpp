// SPDX-License-Identifier: MIT
#pragma once
// Step-size control for embedded Runge-Kutta pairs: the PI controller of Hairer & Wanner's
// dopri5 (Solving ODEs I, section IV.2, and the code's "beta = 0.04" stabilisation).
//
//   accepted step, error err <= 1:  h_new = h * clamp(safety * err^-alpha * err_prev^beta,
//                                                     min_factor, max_factor)
//   rejected step (err > 1):        h_new = h * max(min_factor, safety * err^-1/(q+1))
// with q = 4 the order of the error estimate, alpha = 1/(q+1) - 0.75 beta = 0.17 and
// err_prev the previous accepted step's error (at least kPreviousErrorFloor). Right after a
// rejection the accepted step may not grow (factor at most 1): the step that just failed is
// the evidence, and growing again invites the next rejection.
#include <algorithm>
#include <cmath>

namespace vibroimpact {

class PiStepSizeController {
 public:
  static constexpr double kSafetyFactor = 0.9;            // margin below the predicted optimum
  static constexpr double kMinFactor = 0.2;               // strongest shrink per step
  static constexpr double kMaxFactor = 5.0;               // strongest growth per step
  static constexpr double kErrorExponent = 0.17;          // alpha, on this step's error
  static constexpr double kPreviousErrorExponent = 0.04;  // beta, on the previous step's error
  static constexpr double kRejectionExponent = 0.2;       // 1 / (q + 1), for a rejected step
  static constexpr double kErrorFloor = 1e-10;            // an error below it counts as it (log of 0)
  static constexpr double kPreviousErrorFloor = 1e-4;     // also the start value of err_prev
  /// First step when none is given: this fraction of the span, at most the maximum step.
  static constexpr double kInitialStepFraction = 1e-3;

  /// Step to try first over a span of `span` (> 0) with at most `max_step`.
  static double initial_step(double span, double max_step) {
    return std::min(max_step, kInitialStepFraction * std::max(span, 1e-12));
  }

  PiStepSizeController() = default;
  /// A controller for an error estimate of another order q: error_exponent = 1/(q+1) - 0.75
  /// beta, rejection_exponent = 1/(q+1).
  PiStepSizeController(double error_exponent, double rejection_exponent)
      : error_exponent_(error_exponent), rejection_exponent_(rejection_exponent) {}

  /// Next step after a step of size h was rejected with scaled error err (> 1, or not finite).
  double after_rejection(double h, double err) {
    just_rejected_ = true;
    const double factor =
        std::isfinite(err) ? std::max(kMinFactor, kSafetyFactor * std::pow(err, -rejection_exponent_)) : kMinFactor;
    return h * factor;
  }

  /// Next step after a step of size h was accepted with scaled error err (<= 1).
  double after_acceptance(double h, double err) {
    const double log_error = std::log(std::max(err, kErrorFloor));
    const double factor =
        std::clamp(kSafetyFactor * std::exp(-error_exponent_ * log_error + kPreviousErrorExponent * log_previous_error_),
                   kMinFactor, kMaxFactor);
    log_previous_error_ = std::max(log_error, std::log(kPreviousErrorFloor));
    const double next = h * (just_rejected_ ? std::min(factor, 1.0) : factor);
    just_rejected_ = false;
    return next;
  }

 private:
  double error_exponent_ = kErrorExponent;
  double rejection_exponent_ = kRejectionExponent;
  double log_previous_error_ = std::log(kPreviousErrorFloor);
  bool just_rejected_ = false;
};

}  // namespace vibroimpact
