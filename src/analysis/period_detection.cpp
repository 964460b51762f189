// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/period_detection.hpp"

#include <algorithm>
#include <cmath>

namespace vibroimpact {

const char* to_string(PeriodTest t) {
  return t == PeriodTest::Repeat ? "repeat test |x_n - x_(n-k)|"
                                 : "drift-compensated test |x_n - 2 x_(n-k) + x_(n-2k)|";
}

double scaled_distance(const StroboscopicPoint& a, const StroboscopicPoint& b, const PointScale& s) {
  return std::max({std::abs(a.w1 - b.w1) / s.length_m, std::abs(a.w2 - b.w2) / s.length_m,
                   std::abs(a.v1 - b.v1) / s.velocity_mps, std::abs(a.v2 - b.v2) / s.velocity_mps});
}

PointScale scale_of(const std::vector<StroboscopicPoint>& points, double omega_rad_s) {
  // The scale is the size of the motion: a period-1 orbit samples one point, so the spread of
  // the samples alone would be zero; the static-deflection-sized floor keeps it meaningful.
  double w_lo = 1e300, w_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
  for (const auto& p : points) {
    w_lo = std::min({w_lo, p.w1, p.w2});
    w_hi = std::max({w_hi, p.w1, p.w2});
    v_lo = std::min({v_lo, p.v1, p.v2});
    v_hi = std::max({v_hi, p.v1, p.v2});
  }
  PointScale s;
  const double w_span = points.empty() ? 0.0 : w_hi - w_lo;
  const double v_span = points.empty() ? 0.0 : v_hi - v_lo;
  s.length_m = std::max({w_span, v_span / omega_rad_s, 1e-3});
  s.velocity_mps = s.length_m * omega_rad_s;
  return s;
}

double period_residual(const std::vector<StroboscopicPoint>& points, int k, std::size_t window, PeriodTest test,
                       const PointScale& scale) {
  if (k < 1) return INFINITY;
  const std::size_t lag = static_cast<std::size_t>(k);
  if (window == 0) window = default_settle_window(k);
  const std::size_t need = window + (test == PeriodTest::Repeat ? lag : 2 * lag);
  if (points.size() < need) return INFINITY;
  double worst = 0.0;
  const std::size_t n_end = points.size();
  for (std::size_t n = n_end - window; n < n_end; ++n) {
    if (test == PeriodTest::Repeat) {
      worst = std::max(worst, scaled_distance(points[n], points[n - lag], scale));
    } else {
      const auto& a = points[n];
      const auto& b = points[n - lag];
      const auto& c = points[n - 2 * lag];
      const StroboscopicPoint second{a.w1 - 2 * b.w1 + c.w1, a.v1 - 2 * b.v1 + c.v1, a.w2 - 2 * b.w2 + c.w2,
                                     a.v2 - 2 * b.v2 + c.v2};
      worst = std::max(worst, scaled_distance(second, StroboscopicPoint{}, scale));
    }
  }
  return worst;
}

std::optional<int> smallest_lag_within(const std::vector<double>& residuals, double tolerance) {
  for (std::size_t i = 0; i < residuals.size(); ++i)
    if (residuals[i] <= tolerance) return static_cast<int>(i) + 1;
  return std::nullopt;
}

std::vector<double> period_residuals(const std::vector<StroboscopicPoint>& points, int max_k, std::size_t window,
                                     PeriodTest test, const PointScale& scale) {
  std::vector<double> r;
  for (int k = 1; k <= max_k; ++k) r.push_back(period_residual(points, k, window, test, scale));
  return r;
}

std::optional<int> detect_multiplicity(const std::vector<StroboscopicPoint>& points, int max_k, std::size_t window,
                                       double tolerance, PeriodTest test, const PointScale& scale) {
  return smallest_lag_within(period_residuals(points, max_k, window, test, scale), tolerance);
}

}  // namespace vibroimpact
