// SPDX-License-Identifier: MIT
// sin_of_turns, cos_of_turns and sincos_of_turns (util/sin_of_turns.hpp) against the C
// library's sin and cos of the reduced angle and at exact points; the excitation's force and
// prescribed motion (model/excitation.hpp), which take their sines of the phase in turns,
// against the same expressions evaluated in long double.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "vibroimpact/model/excitation.hpp"
#include "vibroimpact/util/sin_of_turns.hpp"

using namespace vibroimpact;

// Reference: std::sin and std::cos of the same angle reduced to [-pi, pi] (where the C
// library is correctly rounded to within an ulp), over the phases of a 16 Hz excitation up
// to 200 s (3200 turns, 20 000 rad): the difference stays within 2 ulp of 1.
TEST(SinOfTurns, MatchesTheLibrarySinAndCosOfTheReducedAngle) {
  double worst_sin = 0.0, worst_cos = 0.0;
  for (int i = 0; i <= 400'000; ++i) {
    const double u = 16.0 * (200.0 * i / 400'000.0) + 0.123;
    const double r = u - std::nearbyint(u);
    worst_sin = std::max(worst_sin, std::abs(sin_of_turns(u) - std::sin(2.0 * std::numbers::pi * r)));
    worst_cos = std::max(worst_cos, std::abs(cos_of_turns(u) - std::cos(2.0 * std::numbers::pi * r)));
  }
  EXPECT_LT(worst_sin, 4.5e-16);
  EXPECT_LT(worst_cos, 4.5e-16);
}

// Reference: libm's sin and cos over the angles of the exact flight's steps (|x| <= 1.6 rad,
// simulation/exact_flight.hpp), given to sincos_of_turns as x / (2 pi).
TEST(SinOfTurns, MatchesTheLibraryOverAFlightStepsAngles) {
  for (double u = -0.26; u <= 0.26; u += 1.5e-4) {
    double s, c;
    sincos_of_turns(u, s, c);
    const double x = 2.0 * std::numbers::pi * u;
    EXPECT_NEAR(s, std::sin(x), 4e-16) << u;
    EXPECT_NEAR(c, std::cos(x), 4e-16) << u;
  }
}

// Reference: exact values at the quarter turns, sin(-x) = -sin(x), cos(-x) = cos(x).
TEST(SinOfTurns, QuarterTurnsAndSymmetries) {
  EXPECT_EQ(sin_of_turns(0.0), 0.0);
  EXPECT_EQ(sin_of_turns(0.25), 1.0);
  EXPECT_EQ(sin_of_turns(0.75), -1.0);
  EXPECT_EQ(sin_of_turns(1920.25), 1.0);
  EXPECT_NEAR(sin_of_turns(0.5), 0.0, 1e-300);
  EXPECT_EQ(cos_of_turns(0.0), 1.0);
  EXPECT_EQ(cos_of_turns(0.5), -1.0);
  EXPECT_EQ(cos_of_turns(-1920.5), -1.0);
  EXPECT_NEAR(cos_of_turns(0.25), 0.0, 1e-300);
  for (double u : {0.01, 0.13, 0.3, 0.49, 7.77, 1e9 + 0.37}) {
    EXPECT_EQ(sin_of_turns(-u), -sin_of_turns(u)) << u;
    EXPECT_EQ(cos_of_turns(-u), cos_of_turns(u)) << u;
  }
}

// Reference: sincos_of_turns is the pair of the single functions, bit for bit, in every
// quadrant; and sin^2 + cos^2 = 1.
TEST(SinOfTurns, SincosIsThePairOfSinAndCos) {
  for (double u = -3.0; u <= 3.0; u += 1.0 / 64 + 1e-7) {
    double s, c;
    sincos_of_turns(u, s, c);
    EXPECT_EQ(s, sin_of_turns(u)) << u;
    EXPECT_EQ(c, cos_of_turns(u)) << u;
    EXPECT_NEAR(s * s + c * c, 1.0, 4.5e-16) << u;
  }
}

// Beyond 2^51 turns every double is an integer or half-integer: sin is 0 (or -0); a NaN
// phase stays NaN (no undefined conversion).
TEST(SinOfTurns, HugeAndNonFinitePhases) {
  EXPECT_EQ(sin_of_turns(std::ldexp(1.0, 53)), 0.0);
  EXPECT_EQ(cos_of_turns(std::ldexp(1.0, 53) + 2.0), 1.0);
  EXPECT_EQ(cos_of_turns(std::ldexp(1.0, 51) + 0.5), -1.0);
  EXPECT_TRUE(std::isnan(sin_of_turns(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(cos_of_turns(std::numeric_limits<double>::infinity())));
}

namespace {
constexpr long double kTwoPiL = 6.283185307179586476925286766559L;

/// sin(2 pi u) in long double, whole turns removed in long double (u exact to 64 bits).
long double sin_turns_l(long double u) { return std::sin(kTwoPiL * (u - std::nearbyint(u))); }
long double cos_turns_l(long double u) { return std::cos(kTwoPiL * (u - std::nearbyint(u))); }
long double phi_turns_l(const Excitation& e) { return static_cast<long double>(e.phase_rad) / kTwoPiL; }
}  // namespace

// Reference: -A sin(2 pi f t + phi) with the phase in long double (the turn count f t to
// 64 bits), up to 120 s at 16 Hz (1920 turns). The double phase is rounded twice (f t, then
// + phi / 2 pi), each to half an ulp of the turn count, so the force stays within
// 2 pi ulp(1920) = 1.4e-12 of A at 120 s; glibc's sin of 2 pi f t + phi in radians is as far
// off (its argument is rounded twice to half an ulp of 12 000 rad, 1.8e-12 rad in all).
TEST(ExcitationPhase, VibratorForceAtConstantFrequencyStaysAccurateAt120s) {
  Excitation e;
  e.force_amplitude_n = 293e3;
  e.frequency_hz = 16.0;
  e.phase_rad = 0.7;
  double worst = 0.0;
  for (int i = 0; i <= 120'000; ++i) {
    const double t = 120.0 * i / 120'000.0 + 1.3e-4;
    const long double u = static_cast<long double>(e.frequency_hz) * t + phi_turns_l(e);
    const double reference = static_cast<double>(-e.force_amplitude_n * sin_turns_l(u));
    worst = std::max(worst, std::abs(e.frame_force(t) - reference) / e.force_amplitude_n);
  }
  EXPECT_LT(worst, 1.4e-12);
}

// Reference: a ramp's phase is the exact integral of its linear frequency,
// theta / 2 pi = f0 t + r t^2 / 2 up to te = (f - f0) / r, then + f (t - te), evaluated in
// long double (764 turns at 60 s, a few roundings of ulp(764) = 1.1e-13 turns); the
// unbalanced mass's force is -m_e e (2 pi f(t))^2 sin(theta + phi).
TEST(ExcitationPhase, RampPhaseIsTheIntegralOfTheFrequency) {
  Excitation e;
  e.kind = ExcitationKind::UnbalancedMass;
  e.unbalance_kg_m = 30.0;
  e.frequency_hz = 16.0;
  e.phase_rad = -1.1;
  e.ramp = {true, 2.0, 0.5};  // 2 Hz to 16 Hz in 28 s
  ASSERT_DOUBLE_EQ(e.ramp_end_s(), 28.0);
  double worst = 0.0;
  for (int i = 0; i <= 60'000; ++i) {
    const long double t = 60.0L * i / 60'000.0L + 2.1e-4L;
    const double td = static_cast<double>(t);
    const long double tl = td, te = 28.0L, tr = tl < te ? tl : te;
    long double turns = 2.0L * tr + 0.25L * tr * tr;
    if (tl > te) turns += 16.0L * (tl - te);
    const long double f = tl < te ? 2.0L + 0.5L * tl : 16.0L;
    const long double w = kTwoPiL * f;
    const double reference = static_cast<double>(-30.0L * w * w * sin_turns_l(turns + phi_turns_l(e)));
    EXPECT_NEAR(e.phase_turns_at(td), static_cast<double>(turns), 4e-13 + 1e-15 * static_cast<double>(turns)) << td;
    worst = std::max(worst, std::abs(e.frame_force(td) - reference) / (30.0 * std::pow(2.0 * std::numbers::pi * 16.0, 2)));
  }
  EXPECT_LT(worst, 1e-12);
}

// Reference: the table's motion a sin(theta + phi), its velocity a omega cos(theta + phi) and
// acceleration -a omega^2 sin(theta + phi) in long double, up to 120 s at 25 Hz (3000 turns).
// Two roundings of the turn count (f t, then + phi / 2 pi) bound the phase's error by one ulp
// of 3000 turns, 2 pi 4.5e-13 = 2.9e-12 rad.
TEST(ExcitationPhase, PrescribedMotionStaysAccurateAt120s) {
  Excitation e;
  e.kind = ExcitationKind::PrescribedMotion;
  e.motion_amplitude_m = 2e-3;
  e.frequency_hz = 25.0;
  e.phase_rad = 2.5;
  const long double w = kTwoPiL * 25.0L, a = 2e-3L;
  double worst_w = 0.0, worst_v = 0.0, worst_a = 0.0;
  for (int i = 0; i <= 60'000; ++i) {
    const double t = 120.0 * i / 60'000.0 + 3.7e-5;
    const long double u = 25.0L * t + phi_turns_l(e);
    worst_w = std::max(worst_w, std::abs(e.prescribed_position(t) - static_cast<double>(a * sin_turns_l(u))));
    worst_v = std::max(worst_v, std::abs(e.prescribed_velocity(t) - static_cast<double>(a * w * cos_turns_l(u))));
    worst_a = std::max(worst_a, std::abs(e.prescribed_acceleration(t) - static_cast<double>(-a * w * w * sin_turns_l(u))));
  }
  constexpr double kPhaseBound = 2.9e-12;  // rad, relative to the amplitudes
  EXPECT_LT(worst_w, kPhaseBound * 2e-3);
  EXPECT_LT(worst_v, kPhaseBound * 2e-3 * 157.1);
  EXPECT_LT(worst_a, kPhaseBound * 2e-3 * 157.1 * 157.1);
}
