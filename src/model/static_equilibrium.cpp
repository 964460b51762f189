// SPDX-License-Identifier: MIT
#include <algorithm>
#include <cmath>
#include <variant>
#include <vector>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/model/case.hpp"

namespace vibroimpact {
namespace {

/// Penetration at which the contact's elastic force carries the load's weight, m.
struct StaticPenetration {
  double weight_n;
  double operator()(const TaylorSeriesContact& law) const {
    // Newton's method on the elastic polynomial, from the linear estimate.
    const double k1 = law.alpha[1][0];
    if (!(k1 > 0.0)) throw InvalidCase("contact.alpha_10", "must be > 0 for a static equilibrium");
    double delta = weight_n / k1;
    for (int i = 0; i < 100; ++i) {
      double slope = 0.0, dp = 1.0;
      for (int p = 1; p <= TaylorSeriesContact::kMaxOrder; ++p) {
        slope += p * law.alpha[p][0] * dp;
        dp *= delta;
      }
      const double step = (law.elastic_force(delta) - weight_n) / slope;
      delta -= step;
      if (std::abs(step) < 1e-15 * std::max(1e-9, std::abs(delta))) break;
    }
    return delta;
  }
  double operator()(const KelvinVoigtContact& law) const { return weight_n / law.stiffness_n_per_m; }
  double operator()(const HuntCrossleyContact& law) const {
    return std::pow(weight_n / law.stiffness, 1.0 / law.exponent);
  }
  double operator()(const HertzContact& law) const { return std::pow(weight_n / law.stiffness, 2.0 / 3.0); }
  double operator()(const NewtonRestitutionContact&) const { return 0.0; }
};

/// Solves R(w1) = load for the piecewise-linear spring (R is increasing in w1).
double spring_deflection(const MultiStageSpring& s, double load_n) {
  // Visit the stages in order of engagement; within each segment R is linear.
  std::vector<double> offsets;
  for (std::size_t i = 0; i < s.extra_count; ++i) offsets.push_back(s.extra_stages[i].offset_m);
  std::sort(offsets.begin(), offsets.end());
  double lower = -1e300;
  offsets.push_back(1e300);
  for (double upper : offsets) {
    // Linear on [lower, upper]: R(w) = R(a) + slope (w - a) with a any point of the segment.
    const double a = std::clamp(0.0, lower, upper);
    double slope = s.base_stiffness_n_per_m;
    for (std::size_t i = 0; i < s.extra_count; ++i)
      if (s.extra_stages[i].offset_m <= lower) slope += s.extra_stages[i].stiffness_n_per_m;
    const double w = a + (load_n - s.spring_force(a)) / slope;
    if (w <= upper) return w;
    lower = upper;
  }
  return lower;
}

}  // namespace

StaticEquilibrium static_equilibrium(const Case& c) {
  const double m2 = initial_mass(c.load_mass);
  const double weight = m2 * c.gravity_mps2;
  const double penetration = std::visit(StaticPenetration{weight}, c.contact);
  if (c.excitation.kind == ExcitationKind::PrescribedMotion) {
    const double w1 = c.excitation.prescribed_position(0.0);
    return {w1, w1 + penetration};
  }
  const double w1 = spring_deflection(c.support, (c.frame_mass_kg + m2) * c.gravity_mps2);
  return {w1, w1 + penetration};
}

}  // namespace vibroimpact
