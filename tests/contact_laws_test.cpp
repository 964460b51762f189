// SPDX-License-Identifier: MIT
// The contact force laws, alone and in single impacts against closed forms: elastic energy
// as the integral of the elastic force, the Taylor series against Kelvin-Voigt, Hertz's
// contact duration, Hunt-Crossley's exact exit velocity, Kelvin-Voigt's release at positive
// penetration, and Newton's law on a free (spring-mounted) frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "support/physics_helpers.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/model/contact_laws.hpp"
#include "vibroimpact/simulation/simulate.hpp"

using namespace vibroimpact;
using namespace vibroimpact::testing;

namespace {

constexpr double kFrameMass = 15960.0;  // kg (paper)
constexpr double kLoadMass = 5000.0;    // kg (paper)

/// Composite Simpson rule on [a, b] with n (even) intervals.
template <class F>
double simpson(F&& f, double a, double b, int n = 2000) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return sum * h / 3.0;
}

/// Index of the series row closest in time to t.
std::size_t row_nearest(const TimeSeries& s, double t) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < s.size(); ++i)
    if (std::abs(s.t_s[i] - t) < std::abs(s.t_s[best] - t)) best = i;
  return best;
}

/// One impact of the load (5000 kg) on a fixed wall at approach speed v0, gravity off.
SimulationResult wall_impact(const ContactLaw& law, double v0, double duration = 0.2) {
  const double gap = 1e-3;
  Case c = fixed_wall_case(0.0);
  c.contact = law;
  c.duration_s = duration;
  c = with_given_state(c, 0.0, 0.0, -gap, v0);
  return simulate(c, tight_run_options(0.0));  // one row per step: rows at every event
}

TaylorSeriesContact taylor(double a10, double a01, double a30 = 0.0) {
  TaylorSeriesContact t;
  t.alpha[1][0] = a10;
  t.alpha[0][1] = a01;
  t.alpha[3][0] = a30;
  return t;
}

}  // namespace

// Reference: definition of the contact's elastic energy, U(delta) = integral_0^delta of
// F_el, by Simpson's rule; and F_el is the law's force at zero rate.
TEST(ContactLaws, ElasticEnergyIsTheIntegralOfTheElasticForce) {
  TaylorSeriesContact t;
  t.alpha[1][0] = 2e7;
  t.alpha[2][0] = -3e8;
  t.alpha[3][0] = 5e11;
  t.alpha[0][1] = 1e5;
  t.alpha[1][1] = 2e6;
  const KelvinVoigtContact kv{2e7, 127680.0};
  const HuntCrossleyContact hc{1e9, 1.5, 0.2};
  const HertzContact hz{1e9};
  auto check = [](const auto& law, const char* name) {
    for (double delta : {1e-4, 1e-3, 4e-3}) {
      const double integral = simpson([&](double d) { return law.elastic_force(d); }, 0.0, delta);
      EXPECT_TRUE(near_relative(law.elastic_energy(delta), integral, 1e-9)) << name << " at delta = " << delta;
      EXPECT_DOUBLE_EQ(law.force(delta, 0.0), law.elastic_force(delta)) << name;
    }
  };
  check(t, "Taylor");
  check(kv, "Kelvin-Voigt");
  check(hc, "Hunt-Crossley");
  check(hz, "Hertz");
  // Hunt-Crossley and Hertz vanish (and store nothing) out of contact.
  EXPECT_EQ(hc.elastic_force(-1e-3), 0.0);
  EXPECT_EQ(hz.force(-1e-3, 0.1), 0.0);
  EXPECT_EQ(hz.elastic_energy(-1e-3), 0.0);
}

// Reference: eq. (2) with only alpha_10 = k and alpha_01 = c is the Kelvin-Voigt law; and
// the Taylor series is the polynomial sum of its terms (evaluated here term by term).
TEST(TaylorSeriesContact, ReducesToKelvinVoigtAndSumsItsTerms) {
  const KelvinVoigtContact kv{2e7, 127680.0};
  const TaylorSeriesContact linear = taylor(2e7, 127680.0);
  TaylorSeriesContact full;
  for (int p = 0; p <= 3; ++p)
    for (int k = 0; p + k <= 3; ++k) full.alpha[p][k] = 1.0 + 10.0 * p + 100.0 * k;
  for (double d : {-2e-3, 0.0, 1e-3, 3e-3})
    for (double r : {-0.3, 0.0, 0.2}) {
      EXPECT_TRUE(near_relative(linear.force(d, r), kv.force(d, r), 1e-14, 1e-9));
      double expected = 0.0;
      for (int p = 0; p <= 3; ++p)
        for (int k = 0; p + k <= 3; ++k) expected += full.alpha[p][k] * std::pow(d, p) * std::pow(r, k);
      EXPECT_TRUE(near_relative(full.force(d, r), expected, 1e-13, 1e-15));
    }
}

// Reference: the damped-oscillator closed form of one Kelvin-Voigt impact (KelvinVoigtImpact),
// reached through the Taylor-series law with alpha_10 = k, alpha_01 = c.
TEST(TaylorSeriesContact, LinearSeriesImpactMatchesKelvinVoigtClosedForm) {
  const double k = 2e7, c = 127680.0, v0 = 0.5;
  const SimulationResult r = wall_impact(taylor(k, c), v0);
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
  ASSERT_EQ(r.impacts.size(), 1u);
  const KelvinVoigtImpact exact(kLoadMass, k, c, v0);
  EXPECT_NEAR(r.impacts[0].duration_s, exact.release_time(), 1e-9);
  EXPECT_NEAR(-r.final_state.x[kV2] / v0, exact.restitution(), 1e-8);
  EXPECT_TRUE(near_relative(r.impacts[0].dissipated_energy_j, exact.dissipated_energy(), 1e-7));
  EXPECT_TRUE(near_relative(r.impacts[0].peak_force_n, exact.peak_force(), 1e-7));
}

// Reference: energy conservation of an elastic hardening spring F = k d + a3 d^3: the load
// leaves at its approach speed, and the maximum penetration solves
// m v0^2 / 2 = k d^2 / 2 + a3 d^4 / 4 (a quadratic in d^2); the peak force is F(d_max).
TEST(TaylorSeriesContact, ElasticCubicImpactConservesEnergyAndPeaksAtClosedForm) {
  const double k = 2e7, a3 = 4e12, v0 = 0.5;
  const SimulationResult r = wall_impact(taylor(k, 0.0, a3), v0);
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
  ASSERT_EQ(r.impacts.size(), 1u);
  const double energy = 0.5 * kLoadMass * v0 * v0;
  // a3/4 s^2 + k/2 s - E = 0, s = d^2
  const double s = (-k / 2.0 + std::sqrt(k * k / 4.0 + a3 * energy)) / (a3 / 2.0);
  const double d_max = std::sqrt(s);
  EXPECT_NEAR(-r.final_state.x[kV2], v0, 1e-9);
  EXPECT_TRUE(near_relative(r.impacts[0].peak_force_n, k * d_max + a3 * d_max * d_max * d_max, 1e-8));
  EXPECT_LT(std::abs(r.dissipated_energy_j), 1e-7 * energy);
}

// Reference: Hertz impact of a mass on a rigid wall (Johnson, Contact Mechanics, sec. 11.4):
// maximum penetration d_max = (5 m v0^2 / (4 k))^(2/5), peak force k d_max^1.5, restitution
// 1 and contact time t_c = 2 (d_max / v0) integral_0^1 dx / sqrt(1 - x^(5/2))
// = 2 (d_max / v0) (2/5) B(2/5, 1/2) = 2.9432 d_max / v0.
TEST(HertzContact, ImpactDurationAndPeakMatchClosedForm) {
  const double k = 1e9, v0 = 0.5;
  const SimulationResult r = wall_impact(HertzContact{k}, v0);
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
  ASSERT_EQ(r.impacts.size(), 1u);
  const double d_max = std::pow(5.0 * kLoadMass * v0 * v0 / (4.0 * k), 0.4);
  const double beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  const double t_c = 2.0 * (d_max / v0) * 0.4 * beta;
  EXPECT_NEAR(2.0 * 0.4 * beta, 2.9432, 1e-4);  // the published constant
  std::printf("[ measured ] Hertz impact: contact time %.12f s (closed form %.12f), peak %.6f N (%.6f)\n",
              r.impacts[0].duration_s, t_c, r.impacts[0].peak_force_n, k * std::pow(d_max, 1.5));
  EXPECT_TRUE(near_relative(r.impacts[0].duration_s, t_c, 1e-8));
  EXPECT_TRUE(near_relative(r.impacts[0].peak_force_n, k * std::pow(d_max, 1.5), 1e-8));
  // d^1.5 is not smooth at the surface (F'' is unbounded there), which costs the steps at
  // onset and release some accuracy: 2e-8 relative at rtol 1e-10 (measured 2.5e-9).
  EXPECT_NEAR(-r.final_state.x[kV2], v0, 1e-8);
  EXPECT_LT(std::abs(r.impacts[0].dissipated_energy_j), 1e-8 * 0.5 * kLoadMass * v0 * v0);
}

// Reference: exact exit velocity of a Hunt-Crossley impact on a wall. From
// m v dv/dd = -k d^n (1 + lambda v), integrating m v / (1 + lambda v) dv over the whole
// pulse (the right side integrates to zero between d = 0 and d = 0) gives, for any k and n,
//   lambda v_r - ln(1 + lambda v_r) = lambda v0 - ln(1 + lambda v0),   -1/lambda < v_r < 0,
// solved here by bisection. Checked for weak (lambda v0 = 0.1) and strong (2) damping.
TEST(HuntCrossleyContact, ExitVelocityMatchesExactEnergyRelation) {
  const double k = 1e9, n = 1.5;
  for (const auto& [lambda, v0] : {std::pair{0.2, 0.5}, std::pair{2.0, 1.0}}) {
    const SimulationResult r = wall_impact(HuntCrossleyContact{k, n, lambda}, v0);
    ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
    ASSERT_EQ(r.impacts.size(), 1u);
    const double rhs = lambda * v0 - std::log1p(lambda * v0);
    const double x = bisect_root([&](double y) { return y - std::log1p(y) - rhs; }, -1.0 + 1e-15, 0.0);
    const double v_r = x / lambda;  // negative: moving away
    const double e = -v_r / v0;
    std::printf("[ measured ] Hunt-Crossley lambda v0 = %.1f: e = %.10f (exact %.10f; 1 - 2/3 lambda v0 = %.4f)\n",
                lambda * v0, -r.final_state.x[kV2] / v0, e, 1.0 - 2.0 / 3.0 * lambda * v0);
    EXPECT_NEAR(-r.final_state.x[kV2] / v0, e, 1e-8) << "lambda v0 = " << lambda * v0;
    EXPECT_TRUE(near_relative(r.impacts[0].dissipated_energy_j, 0.5 * kLoadMass * (v0 * v0 - v_r * v_r), 1e-7));
    EXPECT_TRUE(near_relative(r.impacts[0].impulse_n_s, kLoadMass * (v0 - v_r), 1e-6));
    // Hunt-Crossley releases at zero penetration (its force vanishes with d).
    const std::size_t i = row_nearest(r.series, r.impacts[0].release_s);
    ASSERT_NEAR(r.series.t_s[i], r.impacts[0].release_s, 1e-12);
    EXPECT_NEAR(r.series.w2_m[i] - r.series.w1_m[i], 0.0, 1e-12);
  }
}

// Reference: the Kelvin-Voigt closed form again, for how contact ends: the force pulse ends
// when k d + c d' = 0, which happens while the load is still penetrated, at d(t_r) > 0 of the
// closed form; the contact never pulls (force >= 0 throughout) and is zero after release.
TEST(KelvinVoigtContact, ReleasesAtPositivePenetrationAndNeverPulls) {
  const double k = 2e7, c = 127680.0, v0 = 0.5;
  const SimulationResult r = wall_impact(KelvinVoigtContact{k, c}, v0);
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
  ASSERT_EQ(r.impacts.size(), 1u);
  const KelvinVoigtImpact exact(kLoadMass, k, c, v0);
  const double d_release = exact.penetration(exact.release_time());
  ASSERT_GT(d_release, 0.0);
  const std::size_t i = row_nearest(r.series, r.impacts[0].release_s);
  ASSERT_NEAR(r.series.t_s[i], r.impacts[0].release_s, 1e-12);
  EXPECT_TRUE(near_relative(r.series.w2_m[i] - r.series.w1_m[i], d_release, 1e-6));
  // The row at the located release lies just past the zero of k d + c d' (the event is
  // placed on the far side of the crossing), so it may show a force of rounding size.
  const double rounding = 1e-12 * r.impacts[0].peak_force_n;
  for (std::size_t j = 0; j < r.series.size(); ++j) {
    ASSERT_GE(r.series.contact_force_n[j], -rounding) << "the contact pulls at t = " << r.series.t_s[j];
    if (r.series.t_s[j] > r.impacts[0].release_s) {
      ASSERT_EQ(r.series.contact_force_n[j], 0.0);
    }
  }
  // At onset the force jumps to c v0 (delta = 0): the first row after onset shows it.
  EXPECT_TRUE(near_relative(exact.force(0.0), c * v0, 1e-15));
}

// Reference: Newton's impact law between two free bodies: momentum m1 v1 + m2 v2 is conserved
// and the relative velocity reverses with factor e, so from a frame at rest
//   v1+ = m2 (1 + e) v0 / (m1 + m2),  v2+ = (m2 - e m1) v0 / (m1 + m2),
// the impulse is mu (1 + e) v0 and the energy lost (1 - e^2) mu v0^2 / 2, mu = m1 m2/(m1+m2).
// Afterwards the frame swings on its spring: w1 = v1+ / omega sin(omega (t - t_i)).
TEST(NewtonRestitutionContact, FreeFrameImpactConservesMomentumAndReversesRelativeVelocity) {
  const double e = 0.5, v0 = 0.4, gap = 2e-3;
  Case c = quiet_machine_case(0.0);
  c.contact = NewtonRestitutionContact{e, 1e-4};
  c.duration_s = 0.3;
  c = with_given_state(c, 0.0, 0.0, -gap, v0);
  const SimulationResult r = simulate(c, tight_run_options());
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
  ASSERT_EQ(r.impacts.size(), 1u);
  const double m1 = kFrameMass, m2 = kLoadMass, mu = m1 * m2 / (m1 + m2);
  const double t_i = gap / v0;
  EXPECT_NEAR(r.impacts[0].onset_s, t_i, 1e-12);
  EXPECT_TRUE(near_relative(r.impacts[0].impulse_n_s, mu * (1.0 + e) * v0, 1e-10));
  EXPECT_TRUE(near_relative(r.impacts[0].dissipated_energy_j, 0.5 * (1.0 - e * e) * mu * v0 * v0, 1e-10));
  const double v1_after = m2 * (1.0 + e) * v0 / (m1 + m2), v2_after = (m2 - e * m1) * v0 / (m1 + m2);
  const double omega = std::sqrt(c.support.base_stiffness_n_per_m / m1);
  const double t = r.final_state.t_s, s = t - t_i;
  EXPECT_NEAR(r.final_state.x[kV2], v2_after, 1e-12);
  EXPECT_NEAR(r.final_state.x[kW2], v2_after * s, 1e-12);
  EXPECT_NEAR(r.final_state.x[kW1], v1_after / omega * std::sin(omega * s), 1e-10);
  EXPECT_NEAR(r.final_state.x[kV1], v1_after * std::cos(omega * s), 1e-9);
}
