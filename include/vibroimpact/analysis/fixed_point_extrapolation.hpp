// SPDX-License-Identifier: MIT
#pragma once
// Extrapolating a converging stroboscopic sequence to its limit (reduced rank extrapolation).
//
// Near a stable k-periodic orbit the samples taken k periods apart follow a linear map,
// y_(j+1) - x* = M (y_j - x*), so the differences u_j = y_(j+1) - y_j = (M - I)(y_j - x*).
// Coefficients g with sum g_j = 1 that make sum g_j u_j = 0 give sum g_j y_j = x* exactly
// when M - I is invertible: with a 4-dimensional state, five differences (six samples) are
// always linearly dependent, so the limit of a slowly converging orbit is found from the
// samples already simulated, without any extra run. A nonlinear or poorly conditioned case
// gives a poor estimate; the caller only uses it as a new start and lets the ordinary repeat
// test decide.
#include <optional>
#include <span>

#include "vibroimpact/analysis/period_detection.hpp"

namespace vibroimpact {

struct FixedPointEstimate {
  StroboscopicPoint limit;
  /// Largest |eigenvalue| of the linear map fitted to the differences, M = U1 U0^-1: an
  /// estimate of the largest Floquet multiplier. At 1 or more the limit is not an attractor
  /// (a saddle the samples happen to approach), and jumping there would mislead.
  double largest_multiplier = 0.0;
};

/// The estimated limit of the samples at lag k: the last six samples k apart (needs
/// 5 k + 1 samples), in the scaled coordinates of `scale`. nullopt when there are too few
/// samples or the least-squares problem is degenerate.
std::optional<FixedPointEstimate> extrapolate_fixed_point(std::span<const StroboscopicPoint> samples, int k,
                                                          const PointScale& scale);

}  // namespace vibroimpact
