// SPDX-License-Identifier: MIT
// Regime detection on systems whose answer is known independently of our code.
#include <gtest/gtest.h>

#include <random>

#include <cmath>
#include <numbers>

#include "vibroimpact/analysis/chaos_test.hpp"
#include "vibroimpact/analysis/period_detection.hpp"
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

constexpr double kG = 9.81;

/// Bouncing ball (rigid Newton impact, restitution e) on a table with prescribed motion of
/// normalised acceleration Gamma = a omega^2 / g at 10 Hz.
Case bouncing_ball(double restitution, double gamma) {
  Case c;
  c.name = "bouncing ball";
  c.load_mass = ConstantMass{1.0};
  c.contact = NewtonRestitutionContact{restitution, 1e-4};
  c.support = linear_spring(0.0, 0.0);
  c.excitation.kind = ExcitationKind::PrescribedMotion;
  c.excitation.frequency_hz = 10.0;
  const double omega = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
  c.excitation.motion_amplitude_m = gamma * kG / (omega * omega);
  return c;
}

/// A state just after an impact on the exact period-n bouncing orbit (flight time n T).
/// Closed form (e.g. Luck & Mehta, Phys. Rev. E 48, 1993): the ball leaves and lands at the
/// same table height, so its take-off speed is g n T / 2, and the impact law gives the
/// table phase:  cos(phi) = n pi (1 - e) / ((1 + e) Gamma),  sin(phi) > 0 on the stable branch.
/// Table height s(t) = A sin(omega t + phi) upward = -w1, so w1 = a sin(omega t + phi - pi).
MachineState on_period_n_orbit(Case& c, int n, double restitution, double gamma, double perturbation) {
  const double cos_phi = n * std::numbers::pi * (1.0 - restitution) / ((1.0 + restitution) * gamma);
  const double phi = std::acos(cos_phi);
  c.excitation.phase_rad = phi - std::numbers::pi;
  MachineState s = initial_state(c);  // frame on its prescribed motion
  const double period = c.excitation.period_s();
  s.x[kW2] = s.x[kW1];
  s.x[kV2] = -kG * n * period / 2.0 * (1.0 + perturbation);  // upward take-off
  s.mode = consistent_contact_mode(c, s.x);
  return s;
}

/// Flip (period-doubling) threshold of the period-1 orbit, from the linearised impact map:
/// trace = 1 + e^2 + (1 + e)^2 s''/g, det = e^2; the eigenvalue -1 is reached at
/// Gamma_2 = sqrt( (pi (1-e)/(1+e))^2 + (2 (1+e^2)/(1+e)^2)^2 ).
double flip_threshold(double e) {
  const double a = std::numbers::pi * (1.0 - e) / (1.0 + e);
  const double b = 2.0 * (1.0 + e * e) / ((1.0 + e) * (1.0 + e));
  return std::sqrt(a * a + b * b);
}

TEST(RegimeDetection, LinearForcedOscillatorIsPeriodOneWithExactAmplitude) {
  // Reference: steady amplitude of a damped forced linear oscillator,
  // X = A / sqrt((C - m omega^2)^2 + (H omega)^2). The load floats far above without gravity.
  Case c;
  c.gravity_mps2 = 0.0;
  c.initial.kind = InitialConditionKind::Given;
  c.initial.w2_m = -1.0;  // 1 m above the grid, at rest: never touches
  const MachineState start = initial_state(c);
  RegimeOptions o;
  o.tolerance = 1e-9;  // settle far enough that the decaying transient is below 1e-6 of X
  o.max_transient_periods = 600;
  const RegimeReport r = analyse_regime(c, start, o);
  EXPECT_EQ(r.regime, RegimeClass::NoImpacts);
  EXPECT_EQ(r.multiplicity, 1);
  EXPECT_TRUE(r.settled);
  const double omega = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
  const double m = c.frame_mass_kg, k = c.support.base_stiffness_n_per_m, h = c.support.damping_n_s_per_m;
  const double exact = c.excitation.force_amplitude_n / std::hypot(k - m * omega * omega, h * omega);
  EXPECT_NEAR(r.frame_amplitude_m, exact, 1e-6 * exact);
  EXPECT_NE(r.detail.find("never touches"), std::string::npos) << r.detail;
}

TEST(RegimeDetection, BouncingBallPeriodDoublesAtClosedFormThreshold) {
  const double e = 0.5;
  const double threshold = flip_threshold(e);  // 1.5268 for e = 0.5
  {
    Case c = bouncing_ball(e, 0.95 * threshold);
    const RegimeReport r = analyse_regime(c, on_period_n_orbit(c, 1, e, 0.95 * threshold, 1e-3));
    EXPECT_EQ(r.regime, RegimeClass::Periodic) << r.detail;
    EXPECT_EQ(r.multiplicity, 1) << r.detail;
    EXPECT_DOUBLE_EQ(r.impacts_per_cycle, 1.0);
  }
  {
    Case c = bouncing_ball(e, 1.04 * threshold);
    const RegimeReport r = analyse_regime(c, on_period_n_orbit(c, 1, e, 1.04 * threshold, 1e-3));
    EXPECT_EQ(r.regime, RegimeClass::Periodic) << r.detail;
    EXPECT_EQ(r.multiplicity, 2) << r.detail;
    EXPECT_DOUBLE_EQ(r.impacts_per_cycle, 2.0);
  }
}

TEST(RegimeDetection, ConstructedPeriodThreeOrbit) {
  // The ball flying three table periods between impacts: by the same linearisation the
  // orbit exists and is stable for (3 pi (1-e)/(1+e))^2 <= Gamma^2 <= that + (2(1+e^2)/(1+e)^2)^2,
  // i.e. 3.1416 <= Gamma <= 3.332 for e = 0.5, where the period-1 orbit is long unstable.
  const double e = 0.5, gamma = 3.25;
  Case c = bouncing_ball(e, gamma);
  const RegimeReport r = analyse_regime(c, on_period_n_orbit(c, 3, e, gamma, 1e-3));
  EXPECT_EQ(r.regime, RegimeClass::Periodic) << r.detail;
  EXPECT_EQ(r.multiplicity, 3) << r.detail;
  EXPECT_DOUBLE_EQ(r.impacts_per_cycle, 1.0);  // one impact per three periods
}

TEST(RegimeDetection, ChaoticBouncingBallHasNoPeriod) {
  // A hard-driven, weakly dissipative bouncing ball is chaotic (Holmes, J. Sound Vib. 84,
  // 1982; Tufillaro et al., Am. J. Phys. 54, 1986); the 0-1 test must say so.
  Case c = bouncing_ball(0.8, 4.0);
  const RegimeReport r = analyse_regime(c, initial_state(c));
  EXPECT_EQ(r.regime, RegimeClass::Chaotic) << r.detail;
  EXPECT_GT(r.zero_one_k, 0.9);
  EXPECT_NE(r.method.find("0-1 test"), std::string::npos);
}

TEST(RegimeDetection, ChaosTestWithoutExtraPeriodsUsesTheTransientsSamples) {
  // The same chaotic ball with chaos_test_periods = 0 (the large-map setting): the 0-1 test
  // runs on the second half of the transient's samples and still says chaotic.
  Case c = bouncing_ball(0.8, 4.0);
  RegimeOptions o;
  o.chaos_test_periods = 0;
  o.max_transient_periods = 400;
  const RegimeReport r = analyse_regime(c, initial_state(c), o);
  EXPECT_EQ(r.regime, RegimeClass::Chaotic) << r.detail;
  EXPECT_GT(r.zero_one_k, 0.9);
  // Half of the 401 samples (the start and one per period), no extra periods run.
  EXPECT_NE(r.method.find("on 201 stroboscopic samples"), std::string::npos) << r.method;
  EXPECT_EQ(r.transient_periods, 401);
}

TEST(ZeroOneTest, LogisticMapIsChaoticRotationIsRegular) {
  // References: the logistic map at r = 4 is chaotic (Lyapunov exponent ln 2); an irrational
  // rotation is quasi-periodic; a period-5 sequence is periodic.
  std::vector<double> logistic, rotation, periodic;
  double x = 0.3;
  for (int i = 0; i < 2000; ++i) {
    x = 4.0 * x * (1.0 - x);
    logistic.push_back(x);
    rotation.push_back(std::sin(2.0 * std::numbers::pi * 0.6180339887 * i) +
                       0.5 * std::sin(2.0 * std::numbers::pi * 0.2071 * i));
    periodic.push_back(static_cast<double>((i * 3) % 5));
  }
  EXPECT_GT(zero_one_test_k(logistic), 0.9);
  EXPECT_LT(zero_one_test_k(rotation), 0.3);
  EXPECT_LT(zero_one_test_k(periodic), 0.3);
}

TEST(PeriodDetection, DriftCompensatedTestSeesThroughLinearDrift) {
  // A period-3 sequence plus a slow linear drift (what a slowly changing load mass does):
  // the plain repeat test sees no period; the drift-compensated one finds k = 3 exactly.
  std::vector<StroboscopicPoint> points;
  const double pattern[3] = {0.0, 1e-3, -0.5e-3};
  for (int n = 0; n < 60; ++n) {
    const double drift = 2e-6 * n;
    points.push_back({0.04 + pattern[n % 3] + drift, 0.1 * pattern[(n + 1) % 3], 0.04, 0.0});
  }
  const PointScale scale{1e-3, 0.1};
  EXPECT_FALSE(detect_multiplicity(points, 12, 24, 1e-4, PeriodTest::Repeat, scale).has_value());
  const auto k = detect_multiplicity(points, 12, 24, 1e-4, PeriodTest::DriftCompensated, scale);
  ASSERT_TRUE(k.has_value());
  EXPECT_EQ(*k, 3);
}

TEST(RegimeDetection, VariableMassIsFrozenOrDriftCompensatedAndSaysWhich) {
  Case c;
  c.load_mass = LinearMassLoss{5000.0, 2500.0, 120.0};
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  RegimeOptions frozen;
  frozen.frozen_mass_kg = 4000.0;
  const RegimeReport a = analyse_regime(c, initial_state(c), frozen);
  EXPECT_EQ(a.regime, RegimeClass::Periodic) << a.detail;
  EXPECT_EQ(a.multiplicity, 1);
  EXPECT_NE(a.detail.find("frozen at 4000"), std::string::npos) << a.detail;

  RegimeOptions drift;
  drift.mass_handling = MassHandling::DriftCompensated;
  drift.tolerance = 1e-4;
  const RegimeReport b = analyse_regime(c, initial_state(c), drift);
  EXPECT_EQ(b.regime, RegimeClass::Periodic) << b.detail;
  EXPECT_EQ(b.multiplicity, 1) << b.detail;
  EXPECT_NE(b.method.find("drift-compensated"), std::string::npos) << b.method;
}

TEST(AttractorSearch, DeterministicAcrossThreadCountsAndSigmaOfHarmonicIsOne) {
  Case c;
  AttractorSearchOptions one, two;
  one.threads = 1;
  two.threads = 2;
  one.starts.random_starts = two.starts.random_starts = 3;
  const AttractorSearch a = find_attractors(c, one);
  const AttractorSearch b = find_attractors(c, two);
  ASSERT_EQ(a.attractors.size(), b.attractors.size());
  for (std::size_t i = 0; i < a.attractors.size(); ++i) {
    EXPECT_EQ(a.attractors[i].report.max_impact_force_n, b.attractors[i].report.max_impact_force_n);
    EXPECT_EQ(a.attractors[i].start_indices, b.attractors[i].start_indices);
  }
  // The paper's machine with linear supports runs in one harmonic regime (issue 2 facts).
  ASSERT_EQ(a.attractors.size(), 1u);
  EXPECT_EQ(a.attractors[0].report.multiplicity, 1);
  EXPECT_DOUBLE_EQ(a.attractors[0].sigma, 1.0);
  EXPECT_DOUBLE_EQ(a.attractors[0].basin_share, 1.0);
}

TEST(AttractorSearch, CaptureByAKnownAttractorGivesTheSameAnswerSooner) {
  // Consistency reference: a start analysed on its own, and the same start stopped once it
  // follows the orbit another start has already found, reach the same attractor; the
  // captured one in fewer periods. The orbit is the paper machine's harmonic regime.
  Case c;
  InitialConditionSet set;
  set.random_starts = 1;
  const std::vector<MachineState> starts = initial_states(c, set);  // zero, static, random
  const RegimeReport first = analyse_regime(c, starts[0]);
  ASSERT_EQ(first.regime, RegimeClass::Periodic) << first.detail;
  for (std::size_t i = 1; i < starts.size(); ++i) {
    const RegimeReport alone = analyse_regime(c, starts[i]);
    const RegimeReport captured = analyse_regime(c, starts[i], RegimeOptions{}, {first});
    EXPECT_EQ(alone.captured_by, -1);
    EXPECT_EQ(captured.captured_by, 0) << captured.detail;
    EXPECT_TRUE(same_attractor(alone, captured, 1e-3));
    EXPECT_LT(captured.transient_periods, alone.transient_periods + alone.window_periods);
  }
  // Without capture the search finds the same attractor with the same basin.
  AttractorSearchOptions with, without;
  with.starts = without.starts = set;
  without.regime.capture_tolerance = 0.0;
  for (bool sequential : {false, true}) {
    with.sequential_starts = without.sequential_starts = sequential;
    const AttractorSearch a = find_attractors(c, with), b = find_attractors(c, without);
    ASSERT_EQ(a.attractors.size(), 1u);
    ASSERT_EQ(b.attractors.size(), 1u);
    EXPECT_EQ(a.attractors[0].start_indices, b.attractors[0].start_indices);
    EXPECT_EQ(a.attractors[0].report.max_impact_force_n, b.attractors[0].report.max_impact_force_n);
  }
}

TEST(AttractorSearch, StroboscopicCloudsOverlapOnlyForOneSet) {
  // Constructed reference: two independent samples of 24 points (a window's worth) of one
  // set, uniform on a 1 mm square in (w1, w2), overlap; the same set moved by twice its size
  // does not. Ten seed pairs each.
  auto cloud = [](unsigned seed, double shift_mm) {
    std::mt19937_64 rng(seed);
    auto u = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
    std::vector<StroboscopicPoint> p;
    for (int n = 0; n < 24; ++n) p.push_back({1e-3 * (u() + shift_mm), 0.0, 1e-3 * (u() + shift_mm), 0.0});
    return p;
  };
  const double omega = 2.0 * std::numbers::pi * 16.0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    EXPECT_TRUE(clouds_overlap(cloud(seed, 0.0), cloud(100 + seed, 0.0), omega)) << seed;
    EXPECT_FALSE(clouds_overlap(cloud(seed, 0.0), cloud(100 + seed, 2.0), omega)) << seed;
  }
  EXPECT_FALSE(clouds_overlap(cloud(1, 0.0), {}, omega));  // too few points to tell
}

TEST(AttractorSearch, OneChaoticSetReachedFromEveryStartIsOneAttractor) {
  // Dual springs at 22 mm, C2 = 12 C1 (chaotic in the paper map): the starts sample one
  // chaotic set whose 24-period Fmax varies by +-8 % from window to window (six starts here). The clouds say it is
  // one set; its Fmax is the largest of the windows.
  Case c;
  c.support = dual_spring(5.28e6, 12 * 5.28e6, 0.022, 127680.0);
  AttractorSearchOptions o;
  o.starts.random_starts = 4;
  o.regime.record_portrait = false;
  const AttractorSearch s = find_attractors(c, o);
  ASSERT_EQ(s.attractors.size(), 1u);
  EXPECT_EQ(s.attractors[0].report.regime, RegimeClass::Chaotic);
  EXPECT_DOUBLE_EQ(s.attractors[0].basin_share, 1.0);
  double largest = 0.0;
  for (const MachineState& start : initial_states(c, o.starts))
    largest = std::max(largest, analyse_regime(c, start, o.regime).max_impact_force_n);
  EXPECT_DOUBLE_EQ(s.attractors[0].report.max_impact_force_n, largest);
}

TEST(AttractorSearch, NoHarmonicRegimeMeansSigmaIsUndefinedAndSaid) {
  // Dual springs at an offset where only a subharmonic regime was found (exploration):
  // sigma must not be divided by a made-up number.
  Case c;
  c.support = dual_spring(5.28e6, 6 * 5.28e6, 0.039, 127680.0);
  AttractorSearchOptions o;
  o.starts.random_starts = 0;
  const AttractorSearch s = find_attractors(c, o);
  ASSERT_FALSE(s.attractors.empty());
  bool harmonic = false;
  for (const auto& a : s.attractors) harmonic |= a.report.multiplicity == 1;
  if (!harmonic) {
    EXPECT_TRUE(std::isnan(s.attractors[0].sigma));
    EXPECT_NE(s.note.find("no stable harmonic"), std::string::npos);
  }
  AttractorSearchOptions with_reference = o;
  with_reference.reference_force_n = 117.6e3;
  const AttractorSearch t = find_attractors(c, with_reference);
  if (!harmonic) {
    EXPECT_NEAR(t.attractors[0].sigma, t.attractors[0].report.max_impact_force_n / 117.6e3, 1e-12);
    EXPECT_NE(t.attractors[0].sigma_reference.find("given reference"), std::string::npos);
  }
}

}  // namespace
}  // namespace vibroimpact
