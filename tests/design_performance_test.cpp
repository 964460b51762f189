// SPDX-License-Identifier: MIT
// The design's performance limit (limits.min_grid_acceleration) and its grid values.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "vibroimpact/design/design_recommendation.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/design/envelope_check.hpp"

namespace vibroimpact {
namespace {

std::string fmt_shortest(double v) { return fmt::format("{}", v); }

AttractorSearch one_harmonic_attractor(double frame_amplitude_m, double frequency_hz) {
  Attractor a;
  a.report.regime = RegimeClass::Periodic;
  a.report.multiplicity = 1;
  a.report.excitation_frequency_hz = frequency_hz;
  a.report.frame_amplitude_m = frame_amplitude_m;
  a.report.max_impact_force_n = 117.6e3;
  a.report.window_periods = 24;
  a.report.impacts_in_window = 24;
  a.report.impacts_per_cycle = 1.0;
  a.starts_reached = 4;
  a.basin_share = 1.0;
  a.sigma = 1.0;
  AttractorSearch s;
  s.starts = 4;
  s.attractors.push_back(a);
  return s;
}

// Reference: the grid acceleration of a harmonic motion of amplitude A at f is (2 pi f)^2 A:
// the single-spring paper machine (A1 = 2.078 mm at 16 Hz) reaches 2.142 g.
TEST(DesignPerformance, GridAccelerationBelowItsMinimumFails) {
  EnvelopePoint p;
  p.mass_kg = 5000.0;
  p.frequency_hz = 16.0;
  DesignLimits limits;
  limits.min_grid_acceleration_g = 2.2;
  const auto findings = envelope_point_findings(p, one_harmonic_attractor(2.078e-3, 16.0), limits);
  ASSERT_EQ(findings.size(), 1u);
  EXPECT_EQ(findings[0].kind, FindingKind::GridAcceleration);
  const double expected = std::pow(2.0 * std::numbers::pi * 16.0, 2) * 2.078e-3 / 9.80665;
  EXPECT_NEAR(findings[0].value, expected, 1e-12);
  EXPECT_NEAR(expected, 2.142, 1e-3);
  EXPECT_STREQ(to_string(findings[0].kind), "grid_acceleration");
  // 2.239 mm (the coil engaged at 20 mm): 2.31 g passes.
  EXPECT_TRUE(envelope_point_findings(p, one_harmonic_attractor(2.239e-3, 16.0), limits).empty());
  // Unset: no performance check.
  EXPECT_TRUE(envelope_point_findings(p, one_harmonic_attractor(2.078e-3, 16.0), DesignLimits{}).empty());
}

TEST(DesignPerformance, LimitMustBePositive) {
  DesignLimits limits;
  limits.min_grid_acceleration_g = -1.0;
  EXPECT_THROW(limits.validate(), InvalidCase);
}

// Grid values are written into recommended_case.toml: 20 mm .. 50 mm in 16 points holds
// 0.036 (shortest round trip "0.036"), not 0.036000000000000004.
TEST(DesignGrid, ValuesAreShortDecimals) {
  const DesignVariable v{"support.offset", 0.020, 0.050, 16};
  for (std::size_t j = 0; j < 16; ++j) {
    const double value = design_grid_value(v, j);
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", value);
    EXPECT_NEAR(value, 0.020 + 0.002 * static_cast<double>(j), 1e-15);
    EXPECT_EQ(fmt_shortest(value).size() <= 6, true) << fmt_shortest(value) << " (" << text << ")";
  }
  EXPECT_EQ(design_grid_value(v, 8), 0.036);
  EXPECT_EQ(design_grid_value(v, 0), 0.020);
  EXPECT_EQ(design_grid_value(v, 15), 0.050);
}

}  // namespace
}  // namespace vibroimpact
