// SPDX-License-Identifier: MIT
#include "vibroimpact/identification/signal_estimates.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "vibroimpact/errors.hpp"

namespace vibroimpact {

double estimate_noise_std(std::span<const double> t, std::span<const double> y) {
  const std::size_t n = std::min(t.size(), y.size());
  if (n < 3) return 0.0;
  std::vector<double> scaled;
  scaled.reserve(n - 2);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double span = t[i + 1] - t[i - 1];
    if (!(span > 0.0)) continue;
    const double a = (t[i + 1] - t[i]) / span, b = 1.0 - a;
    const double r = y[i] - (a * y[i - 1] + b * y[i + 1]);
    scaled.push_back(std::abs(r) / std::sqrt(1.0 + a * a + b * b));
  }
  if (scaled.empty()) return 0.0;
  const auto mid = scaled.begin() + static_cast<std::ptrdiff_t>(scaled.size() / 2);
  std::nth_element(scaled.begin(), mid, scaled.end());
  return 1.4826 * *mid;
}

void SavitzkyGolayOptions::validate() const {
  if (half_window < 1) throw InputError(fmt::format("savitzky_golay.half_window: must be >= 1, got {}", half_window));
  if (polynomial_order < 1 || polynomial_order > 2 * half_window)
    throw InputError(fmt::format("savitzky_golay.polynomial_order: must be in [1, {}] (2 * half_window), got {}",
                                 2 * half_window, polynomial_order));
}

SmoothedDerivative savitzky_golay_derivative(std::span<const double> t, std::span<const double> y,
                                             const SavitzkyGolayOptions& options) {
  options.validate();
  const std::size_t n = t.size();
  const std::size_t window = 2 * static_cast<std::size_t>(options.half_window) + 1;
  if (y.size() != n) throw InputError(fmt::format("savitzky_golay: {} times but {} values", n, y.size()));
  if (n < window) throw InputError(fmt::format("savitzky_golay: {} samples, the window needs at least {}", n, window));
  for (std::size_t i = 1; i < n; ++i)
    if (!(t[i] > t[i - 1])) throw InputError("savitzky_golay: times must strictly increase");

  const int order = options.polynomial_order;
  SmoothedDerivative out;
  out.derivative.resize(n);
  out.noise_gain.resize(n);
  Eigen::MatrixXd v(static_cast<Eigen::Index>(window), order + 1);
  Eigen::VectorXd ys(static_cast<Eigen::Index>(window));
  for (std::size_t i = 0; i < n; ++i) {
    // The window of `window` samples nearest i, shifted inwards at the ends.
    const std::size_t hw = static_cast<std::size_t>(options.half_window);
    const std::size_t first = std::min(i >= hw ? i - hw : 0, n - window);
    // Local, scaled time coordinate: conditioning independent of the time origin and units.
    const double scale = 0.5 * (t[first + window - 1] - t[first]);
    for (std::size_t j = 0; j < window; ++j) {
      const double s = (t[first + j] - t[i]) / scale;
      double p = 1.0;
      for (int k = 0; k <= order; ++k) {
        v(static_cast<Eigen::Index>(j), k) = p;
        p *= s;
      }
      ys(static_cast<Eigen::Index>(j)) = y[first + j];
    }
    // Derivative at s = 0 is the coefficient of s^1 divided by the scale: row 1 of pinv(V).
    const Eigen::MatrixXd pinv = v.colPivHouseholderQr().solve(
        Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(window), static_cast<Eigen::Index>(window)));
    const Eigen::RowVectorXd c = pinv.row(1) / scale;
    out.derivative[i] = c.dot(ys);
    out.noise_gain[i] = c.norm();
  }
  return out;
}

}  // namespace vibroimpact
