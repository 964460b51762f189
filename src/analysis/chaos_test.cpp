// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/chaos_test.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace vibroimpact {
namespace {

double correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx <= 0.0 || syy <= 0.0) return 0.0;
  return sxy / std::sqrt(sxx * syy);
}

}  // namespace

double zero_one_test_k(const std::vector<double>& series, const ZeroOneTestOptions& options) {
  const std::size_t total = series.size();
  if (total < 20) return 0.0;
  // Remove the mean: a constant offset only adds a bounded oscillation, but it slows the test.
  double mean = 0.0;
  for (double v : series) mean += v;
  mean /= static_cast<double>(total);
  const std::size_t n_cut = total / 10;
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> draw(std::numbers::pi / 5.0, 4.0 * std::numbers::pi / 5.0);
  std::vector<double> ks, p(total + 1), q(total + 1), m(n_cut), n_axis(n_cut);
  for (std::size_t n = 0; n < n_cut; ++n) n_axis[n] = static_cast<double>(n + 1);
  for (int f = 0; f < options.frequencies; ++f) {
    const double c = draw(rng);
    p[0] = q[0] = 0.0;
    for (std::size_t j = 0; j < total; ++j) {
      const double phi = series[j] - mean;
      p[j + 1] = p[j] + phi * std::cos(static_cast<double>(j + 1) * c);
      q[j + 1] = q[j] + phi * std::sin(static_cast<double>(j + 1) * c);
    }
    for (std::size_t n = 1; n <= n_cut; ++n) {
      double sum = 0.0;
      const std::size_t count = total - n;
      for (std::size_t j = 0; j < count; ++j) {
        const double dp = p[j + n] - p[j], dq = q[j + n] - q[j];
        sum += dp * dp + dq * dq;
      }
      m[n - 1] = sum / static_cast<double>(count);
    }
    ks.push_back(correlation(n_axis, m));
  }
  std::sort(ks.begin(), ks.end());
  return ks[ks.size() / 2];
}

}  // namespace vibroimpact
