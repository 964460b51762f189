// SPDX-License-Identifier: MIT
#include "fit_starts.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace vibroimpact {
namespace {

/// Uniform double in [0, 1) from the 32-bit output of std::mt19937, whose sequence the standard
/// fixes (std::uniform_real_distribution is implementation-defined): same starts everywhere.
double uniform01(std::mt19937& gen) { return static_cast<double>(gen()) / 4294967296.0; }

}  // namespace

std::vector<std::vector<double>> draw_starts(const IdentificationOptions& o, const ScaledParameters& p) {
  const std::size_t n = p.first.size();
  std::vector<std::vector<double>> starts{p.first};
  std::mt19937 gen(o.seed);
  for (int s = 1; s < o.starts; ++s) {
    std::vector<double> x(n);
    for (std::size_t j = 0; j < n; ++j) {
      const double u = uniform01(gen);
      const double lo = p.lower[j], hi = p.upper[j];
      if (o.starts_within_bounds && std::isfinite(lo) && std::isfinite(hi)) {
        x[j] = (lo > 0.0 && hi / lo > 10.0) ? lo * std::pow(hi / lo, u) : lo + (hi - lo) * u;
      } else if (p.first[j] != 0.0) {
        x[j] = p.first[j] * std::exp(std::log1p(o.start_spread) * (2.0 * u - 1.0));
      } else {
        x[j] = o.start_spread * (2.0 * u - 1.0);
      }
      x[j] = std::clamp(x[j], lo, hi);
    }
    starts.push_back(std::move(x));
  }
  return starts;
}

}  // namespace vibroimpact
