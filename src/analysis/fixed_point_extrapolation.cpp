// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/fixed_point_extrapolation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <Eigen/Dense>

namespace vibroimpact {
namespace {

constexpr int kDifferences = 5;  // dimension of the state + 1

Eigen::Vector4d scaled(const StroboscopicPoint& p, const PointScale& s) {
  return {p.w1 / s.length_m, p.v1 / s.velocity_mps, p.w2 / s.length_m, p.v2 / s.velocity_mps};
}

}  // namespace

std::optional<FixedPointEstimate> extrapolate_fixed_point(std::span<const StroboscopicPoint> samples, int k,
                                                          const PointScale& scale) {
  if (k < 1) return std::nullopt;
  const std::size_t lag = static_cast<std::size_t>(k);
  const std::size_t need = kDifferences * lag + 1;
  if (samples.size() < need) return std::nullopt;
  // y_0 .. y_5, k samples apart, ending at the last sample.
  std::array<Eigen::Vector4d, kDifferences + 1> y;
  for (int j = 0; j <= kDifferences; ++j)
    y[static_cast<std::size_t>(j)] = scaled(samples[samples.size() - 1 - (kDifferences - j) * lag], scale);
  std::array<Eigen::Vector4d, kDifferences> u;
  for (int j = 0; j < kDifferences; ++j)
    u[static_cast<std::size_t>(j)] = y[static_cast<std::size_t>(j) + 1] - y[static_cast<std::size_t>(j)];
  // With g_last = 1 - sum of the others: minimise |u_last + sum_j g_j (u_j - u_last)|.
  Eigen::Matrix<double, 4, kDifferences - 1> d;
  for (int j = 0; j < kDifferences - 1; ++j) d.col(j) = u[static_cast<std::size_t>(j)] - u[kDifferences - 1];
  const Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix<double, 4, kDifferences - 1>> cod(d);
  if (cod.rank() == 0) return std::nullopt;
  const Eigen::Vector4d g = cod.solve(-u[kDifferences - 1]);
  Eigen::Vector4d x = (1.0 - g.sum()) * y[kDifferences - 1];
  for (int j = 0; j < kDifferences - 1; ++j) x += g[j] * y[static_cast<std::size_t>(j)];
  if (!x.allFinite()) return std::nullopt;
  FixedPointEstimate e;
  e.limit = {x[0] * scale.length_m, x[1] * scale.velocity_mps, x[2] * scale.length_m, x[3] * scale.velocity_mps};
  // The linear map behind the differences: u_(j+1) = M u_j for j = 0..3.
  Eigen::Matrix4d u0, u1;
  for (int j = 0; j < 4; ++j) {
    u0.col(j) = u[static_cast<std::size_t>(j)];
    u1.col(j) = u[static_cast<std::size_t>(j) + 1];
  }
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(u0);
  if (!lu.isInvertible()) {
    e.largest_multiplier = std::numeric_limits<double>::infinity();  // cannot tell: do not trust
    return e;
  }
  const Eigen::Matrix4d m = u1 * lu.inverse();
  const Eigen::EigenSolver<Eigen::Matrix4d> eigen(m, false);
  for (int i = 0; i < 4; ++i) e.largest_multiplier = std::max(e.largest_multiplier, std::abs(eigen.eigenvalues()[i]));
  return e;
}

}  // namespace vibroimpact
