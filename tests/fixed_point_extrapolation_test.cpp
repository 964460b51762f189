// SPDX-License-Identifier: MIT
// Reduced rank extrapolation (analysis/fixed_point_extrapolation.hpp) against exact linear
// algebra: samples of an affine contraction y -> M y + b converge to x* = (I - M)^-1 b, and six
// of them determine x* and the spectrum of M exactly, whatever the mix of real and spiralling
// modes. Then on the machine: a slowly converging harmonic regime is recognised sooner, and it
// is the same regime a long run without extrapolation finds.
#include <gtest/gtest.h>

#include <cmath>
#include <Eigen/Dense>

#include "vibroimpact/analysis/fixed_point_extrapolation.hpp"
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

Eigen::Matrix4d contraction() {
  // A slow real mode (0.97), a spiral of modulus 0.9 turning 2 pi / 7 per step, a fast mode,
  // in a non-orthogonal basis.
  Eigen::Matrix4d d = Eigen::Matrix4d::Zero();
  const double r = 0.9, a = 2.0 * 3.141592653589793 / 7.0;
  d(0, 0) = 0.97;
  d(1, 1) = r * std::cos(a);
  d(1, 2) = -r * std::sin(a);
  d(2, 1) = r * std::sin(a);
  d(2, 2) = r * std::cos(a);
  d(3, 3) = -0.3;
  Eigen::Matrix4d basis;
  basis << 1, 0.2, 0, 0.1, 0.3, 1, 0.1, 0, 0, 0.4, 1, 0.2, 0.1, 0, 0.3, 1;
  return basis * d * basis.inverse();
}

TEST(FixedPointExtrapolation, SixSamplesOfAnAffineContractionGiveItsFixedPointAndSpectrum) {
  const Eigen::Matrix4d m = contraction();
  const Eigen::Vector4d b(0.01, -0.02, 0.005, 0.03);
  const Eigen::Vector4d exact = (Eigen::Matrix4d::Identity() - m).inverse() * b;
  const PointScale scale{1.0, 1.0};
  std::vector<StroboscopicPoint> samples;
  Eigen::Vector4d y(0.5, -0.4, 0.3, 0.2);
  for (int n = 0; n < 8; ++n) {
    samples.push_back({y[0], y[1], y[2], y[3]});
    y = m * y + b;
  }
  const auto estimate = extrapolate_fixed_point(samples, 1, scale);
  ASSERT_TRUE(estimate.has_value());
  EXPECT_NEAR(estimate->limit.w1, exact[0], 1e-10);
  EXPECT_NEAR(estimate->limit.v1, exact[1], 1e-10);
  EXPECT_NEAR(estimate->limit.w2, exact[2], 1e-10);
  EXPECT_NEAR(estimate->limit.v2, exact[3], 1e-10);
  EXPECT_NEAR(estimate->largest_multiplier, 0.97, 1e-8);
  // The last sample itself is still far off: the slow mode decays as 0.97^n.
  EXPECT_GT(std::abs(samples.back().w1 - exact[0]), 1e-3);
  // Too few samples: no estimate.
  EXPECT_FALSE(extrapolate_fixed_point({samples.begin(), samples.begin() + 5}, 1, scale).has_value());
}

TEST(FixedPointExtrapolation, LagKUsesEveryKthSampleAndSeesAnExpandingMap) {
  // Samples of a 2-cycle interleaved with another sequence: lag 2 picks one of them. An
  // expanding map (a saddle) is reported with a multiplier above 1, so callers do not jump.
  Eigen::Matrix4d m = 1.2 * Eigen::Matrix4d::Identity();
  m(1, 0) = 0.1;
  m(3, 3) = 0.5;
  const Eigen::Vector4d b(0.0, 0.1, 0.0, 0.0);
  std::vector<StroboscopicPoint> samples;
  Eigen::Vector4d y(0.01, 0.02, -0.01, 0.03);
  for (int n = 0; n < 6; ++n) {
    samples.push_back({y[0], y[1], y[2], y[3]});
    samples.push_back({7.0, 7.0, 7.0, 7.0});  // the other phase of the cycle
    y = m * y + b;
  }
  samples.pop_back();  // end on the phase of interest
  const auto estimate = extrapolate_fixed_point(samples, 2, PointScale{1.0, 1.0});
  ASSERT_TRUE(estimate.has_value());
  EXPECT_GT(estimate->largest_multiplier, 1.0);
}

TEST(FixedPointExtrapolation, SlowHarmonicRegimeIsFoundSoonerAndIsTheLongRunsRegime) {
  // Dual springs where the harmonic regime converges slowly (found while mapping the paper's
  // machine): without extrapolation the repeat test needs more than 200 periods.
  Case c;
  c.support = dual_spring(5.28e6, 29584761.9, 0.0342857, 127680.0);
  RegimeOptions plain, fast;
  plain.extrapolate = false;
  plain.max_transient_periods = 2000;
  const RegimeReport reference = analyse_regime(c, initial_state(c), plain);
  const RegimeReport r = analyse_regime(c, initial_state(c), fast);
  ASSERT_EQ(reference.regime, RegimeClass::Periodic) << reference.detail;
  ASSERT_EQ(r.regime, RegimeClass::Periodic) << r.detail;
  EXPECT_EQ(r.multiplicity, reference.multiplicity);
  EXPECT_GE(r.extrapolations, 1);
  EXPECT_LT(r.transient_periods, reference.transient_periods / 2);
  EXPECT_NEAR(r.max_impact_force_n, reference.max_impact_force_n, 1e-4 * reference.max_impact_force_n);
  EXPECT_TRUE(same_attractor(r, reference, 1e-3));
}

}  // namespace
}  // namespace vibroimpact
