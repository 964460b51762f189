// SPDX-License-Identifier: MIT
// Start-up and run-down transients: the run-up of a linear machine against the known
// transient-resonance behaviour (Lewis 1932; Markert & Seidler 2001: for a linear oscillator
// swept through resonance the peak lies near the natural frequency, falls as the sweep gets
// faster and is reached later, and tends to the stationary resonance peak for slow sweeps)
// and against an independent RK4 integration of the same linear two-body machine.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include "support/test_helpers.hpp"
#include "vibroimpact/design/startup_transient.hpp"
#include "vibroimpact/errors.hpp"

namespace vibroimpact {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The paper's frame and load on a single linear spring, lightly damped (zeta ~ 0.05) so the
// transient resonance is pronounced, driven by an unbalance small enough that the load never
// leaves the grid (peak frame acceleration < g): a linear two-body machine.
Case linear_machine() {
  Case c;
  c.support = linear_spring(5.28e6, 0.05 * 2.0 * std::sqrt(5.28e6 * 20960.0));
  c.load_mass = ConstantMass{5000.0};
  c.excitation.kind = ExcitationKind::UnbalancedMass;
  c.excitation.unbalance_kg_m = 1.0;
  c.excitation.frequency_hz = 6.0;
  return c;
}

struct ReferencePeak {
  double displacement, frequency_hz;
};

// Independent reference: classical RK4 of the linear equations (w positive down, contact
// force kc (w2 - w1) + cc (v2 - v1) always transmitted), swept phase
// theta = 2 pi (f0 t + r t^2 / 2), unbalance force -me e omega(t)^2 sin theta.
ReferencePeak reference_run_up(const Case& c, double rate) {
  const double m1 = c.frame_mass_kg, m2 = 5000.0, g = c.gravity_mps2;
  const double k1 = c.support.base_stiffness_n_per_m, c1 = c.support.damping_n_s_per_m;
  const auto& kv = std::get<KelvinVoigtContact>(c.contact);
  const double kc = kv.stiffness_n_per_m, cc = kv.damping_n_s_per_m, me = c.excitation.unbalance_kg_m;
  const double w1_eq = (m1 + m2) * g / k1, w2_eq = w1_eq + m2 * g / kc;
  const double t_end = c.excitation.frequency_hz / rate;
  using S = std::array<double, 4>;  // w1, v1, w2, v2
  auto rhs = [&](double t, const S& x) {
    const double om = kTwoPi * rate * t, th = kTwoPi * 0.5 * rate * t * t;
    const double fc = kc * (x[2] - x[0]) + cc * (x[3] - x[1]);
    const double fe = -me * om * om * std::sin(th);
    return S{x[1], g + (fc - k1 * x[0] - c1 * x[1] + fe) / m1, x[3], g - fc / m2};
  };
  S x{w1_eq, 0.0, w2_eq, 0.0};
  const double h = 1e-4;
  ReferencePeak peak{0.0, 0.0};
  for (double t = 0.0; t < t_end;) {
    const S k1s = rhs(t, x);
    S y;
    for (int i = 0; i < 4; ++i) y[i] = x[i] + 0.5 * h * k1s[i];
    const S k2s = rhs(t + 0.5 * h, y);
    for (int i = 0; i < 4; ++i) y[i] = x[i] + 0.5 * h * k2s[i];
    const S k3s = rhs(t + 0.5 * h, y);
    for (int i = 0; i < 4; ++i) y[i] = x[i] + h * k3s[i];
    const S k4s = rhs(t + h, y);
    for (int i = 0; i < 4; ++i) x[i] += h / 6.0 * (k1s[i] + 2 * k2s[i] + 2 * k3s[i] + k4s[i]);
    t += h;
    const double d = std::abs(x[0] - w1_eq);
    if (d > peak.displacement) peak = {d, rate * t};
  }
  return peak;
}

// Stationary resonance peak of the frame of the same linear machine (frequency response of
// the two-body system under the unbalance force me e omega^2), by a fine frequency scan.
double stationary_peak(const Case& c) {
  const double m1 = c.frame_mass_kg, m2 = 5000.0;
  const double k1 = c.support.base_stiffness_n_per_m, c1 = c.support.damping_n_s_per_m;
  const auto& kv = std::get<KelvinVoigtContact>(c.contact);
  double best = 0.0;
  for (double f = 1.0; f < 6.0; f += 1e-4) {
    const double w = kTwoPi * f;
    // [K - w^2 M + i w C] X = F, 2x2 complex, solved by Cramer's rule.
    using C = std::complex<double>;
    const C a11(k1 + kv.stiffness_n_per_m - w * w * m1, w * (c1 + kv.damping_n_s_per_m));
    const C a12(-kv.stiffness_n_per_m, -w * kv.damping_n_s_per_m);
    const C a22(kv.stiffness_n_per_m - w * w * m2, w * kv.damping_n_s_per_m);
    const C det = a11 * a22 - a12 * a12;
    const double force = c.excitation.unbalance_kg_m * w * w;
    best = std::max(best, std::abs(force * a22 / det));
  }
  return best;
}

StartupOptions run_up_only(double rate) {
  StartupOptions o;
  o.rate_hz_per_s = rate;
  o.run_down = false;
  o.settle_s = 0.0;
  return o;
}

TEST(StartupTransient, LinearRunUpPeakLiesInTheNaturalFrequencyBandAndFallsWithRate) {
  const Case c = linear_machine();
  const NaturalFrequencyBand band = support_natural_frequencies(c, 5000.0);
  // Reference: sqrt(C1 / (m1 + m2)) / 2 pi = 2.525 Hz, sqrt(C1 / m1) / 2 pi = 2.895 Hz.
  EXPECT_NEAR(band.low_hz, std::sqrt(5.28e6 / 20960.0) / kTwoPi, 1e-12);
  EXPECT_NEAR(band.high_hz, std::sqrt(5.28e6 / 15960.0) / kTwoPi, 1e-12);
  const double stationary = stationary_peak(c);
  double previous_peak = std::numeric_limits<double>::infinity();
  double previous_frequency = 0.0;
  for (const double rate : {0.05, 0.1, 0.2}) {
    const StartupTransient s = simulate_startup(c, run_up_only(rate));
    ASSERT_EQ(s.run_up.status, RunStatus::Finished) << s.run_up.status_message;
    const TransientPeak& p = s.run_up.peak_displacement;
    SCOPED_TRACE(::testing::Message() << "rate " << rate << " Hz/s: peak " << p.value * 1e3 << " mm at "
                                      << p.frequency_hz << " Hz (stationary peak " << stationary * 1e3 << " mm)");
    // In the band (a faster run-up reaches the peak later, higher in the band).
    EXPECT_GE(p.frequency_hz, band.low_hz);
    EXPECT_LE(p.frequency_hz, band.high_hz);
    // Falls and comes later as the ramp gets faster; never above the stationary peak.
    EXPECT_LT(p.value, previous_peak);
    EXPECT_GT(p.frequency_hz, previous_frequency);
    EXPECT_LT(p.value, stationary * 1.001);
    // Matches the independent RK4 integration of the linear machine.
    const ReferencePeak ref = reference_run_up(c, rate);
    EXPECT_TRUE(testing::near_relative(p.value, ref.displacement, 0.01));
    EXPECT_NEAR(p.frequency_hz, ref.frequency_hz, 0.02);
    // The linear machine has no impacts: the load never leaves the grid.
    EXPECT_NEAR(s.run_up.resonance_displacement.value, p.value, 1e-12);
    previous_peak = p.value;
    previous_frequency = p.frequency_hz;
  }
  // A very slow passage approaches the stationary peak (here within 10 %).
  const StartupTransient slow = simulate_startup(c, run_up_only(0.05));
  EXPECT_GT(slow.run_up.peak_displacement.value, 0.9 * stationary);
}

TEST(StartupTransient, RunDownPeaksBelowTheNaturalFrequencyAtTheFinalMass) {
  Case c = linear_machine();
  c.load_mass = LinearMassLoss{5000.0, 2500.0, 60.0};
  StartupOptions o;
  o.rate_hz_per_s = 0.1;
  o.settle_s = 8.0;
  const StartupTransient s = simulate_startup(c, o);
  ASSERT_TRUE(s.run_down.has_value());
  const TransientPassage& down = *s.run_down;
  ASSERT_EQ(down.status, RunStatus::Finished) << down.status_message;
  EXPECT_DOUBLE_EQ(down.load_mass_kg, 2500.0);
  EXPECT_DOUBLE_EQ(s.run_up.load_mass_kg, 5000.0);
  const NaturalFrequencyBand band = support_natural_frequencies(c, 2500.0);
  // A run-down passes the resonance late, i.e. below the natural frequency of the rigid mode.
  EXPECT_LT(down.peak_displacement.frequency_hz, band.high_hz);
  EXPECT_GT(down.peak_displacement.frequency_hz, band.low_hz - 0.2);
  EXPECT_GT(down.peak_displacement.value, 5.0 * down.working_frame_amplitude_m);
  // The history starts with the settling (negative times) and is continuous in frequency.
  ASSERT_FALSE(down.t_s.empty());
  EXPECT_LT(down.t_s.front(), 0.0);
  for (std::size_t i = 1; i < down.frequency_hz.size(); ++i)
    ASSERT_LE(down.frequency_hz[i], down.frequency_hz[i - 1] + 1e-12);
}

TEST(StartupTransient, ForceAmplitudeScalesWithTheSquareOfTheFrequency) {
  // The paper's force excitation: A = 293 kN at 16 Hz. Scaled, the passage at ~2.7 Hz sees
  // only A (2.7/16)^2 ~ 8 kN; unscaled, the full 293 kN: a far larger resonance peak.
  Case c;
  StartupOptions o = run_up_only(2.0);
  o.samples_per_period = 40.0;
  const StartupTransient scaled = simulate_startup(c, o);
  o.force_scales_with_frequency = false;
  const StartupTransient unscaled = simulate_startup(c, o);
  ASSERT_EQ(scaled.run_up.status, RunStatus::Finished);
  EXPECT_GT(unscaled.run_up.resonance_displacement.value, 5.0 * scaled.run_up.resonance_displacement.value);
}

TEST(StartupOptions, ValidateNamesTheField) {
  const Case c;
  StartupOptions o;
  o.rate_hz_per_s = 0.0;
  VIBROIMPACT_EXPECT_THROW_WITH(o.validate(c), InvalidCase, "startup.rate");
  o = {};
  o.start_hz = 20.0;
  VIBROIMPACT_EXPECT_THROW_WITH(simulate_startup(c, o), InvalidCase, "startup.start", "16 Hz");
  Case motion = c;
  motion.excitation.kind = ExcitationKind::PrescribedMotion;
  motion.excitation.motion_amplitude_m = 1e-3;
  VIBROIMPACT_EXPECT_THROW_WITH(StartupOptions{}.validate(motion), InvalidCase, "motion");
}

}  // namespace
}  // namespace vibroimpact
