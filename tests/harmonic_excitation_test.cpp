// SPDX-License-Identifier: MIT
// sin_of_turns against the C library's sin of the reduced angle, and at exact points.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vibroimpact/simulation/harmonic_excitation.hpp"

using namespace vibroimpact;

// Reference: std::sin of the same angle reduced to [-pi, pi] (where the C library is
// correctly rounded to within an ulp), over the phases of a 16 Hz excitation up to 200 s
// (3200 turns, 20 000 rad): the difference stays within 2 ulp of 1.
TEST(SinOfTurns, MatchesTheLibrarySinOfTheReducedAngle) {
  double worst = 0.0;
  for (int i = 0; i <= 400'000; ++i) {
    const double u = 16.0 * (200.0 * i / 400'000.0) + 0.123;
    const double r = u - std::nearbyint(u);
    worst = std::max(worst, std::abs(sin_of_turns(u) - std::sin(2.0 * std::numbers::pi * r)));
  }
  EXPECT_LT(worst, 4.5e-16);
}

// Reference: exact values at the quarter turns and the symmetry sin(-x) = -sin(x).
TEST(SinOfTurns, QuarterTurnsAndOddSymmetry) {
  EXPECT_EQ(sin_of_turns(0.0), 0.0);
  EXPECT_EQ(sin_of_turns(0.25), 1.0);
  EXPECT_EQ(sin_of_turns(0.75), -1.0);
  EXPECT_EQ(sin_of_turns(1920.25), 1.0);
  EXPECT_NEAR(sin_of_turns(0.5), 0.0, 1e-300);
  for (double u : {0.01, 0.13, 0.3, 0.49, 7.77})
    EXPECT_EQ(sin_of_turns(-u), -sin_of_turns(u)) << u;
}
