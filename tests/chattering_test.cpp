// SPDX-License-Identifier: MIT
// Accumulation of impacts (complete chattering) of the rigid (Newton) contact law: the
// infinitely many rebounds of a load settling on the grid are summed to their accumulation
// point, where sticking begins, whatever contact.sticking_velocity is (0 included). Each test
// names its independent reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "support/physics_helpers.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/simulate.hpp"

using namespace vibroimpact;
using namespace vibroimpact::testing;

namespace {

constexpr double kG = 9.81;  // m/s^2

/// The summed sequence ends in one StickStart record: onset at the accumulation point, the
/// load already at rest on the grid (impact velocity 0).
const ImpactRecord& accumulation_record(const SimulationResult& r) { return r.impacts.back(); }

/// Independent impact-by-impact solution of a ball on a table moving as
/// w1(t) = a sin(omega t + theta) (down positive), from an impact at t with the load's
/// velocity v2 just before it. Each flight w2(s) = w2 + v2+ s + g s^2 / 2 is intersected
/// with the table by a fine scan and bisection; the rebound is Newton's v2+ - v1 = -e (v2- - v1).
/// Once the remaining flights sum to less than 1e-13 s (relative acceleration then constant
/// to 1e-12 of itself) their geometric tail 2u / (a (1 - e)) is added.
double table_accumulation_time(double t, double v2, double a, double omega, double theta, double e) {
  auto v1 = [&](double s) { return a * omega * std::cos(omega * s + theta); };
  auto a1 = [&](double s) { return -a * omega * omega * std::sin(omega * s + theta); };
  // x - sin x without cancellation for small x.
  auto x_minus_sin = [](double x) {
    if (std::abs(x) > 1e-2) return x - std::sin(x);
    const double x2 = x * x;
    return x * x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0)));
  };
  for (int impact = 0; impact < 100000; ++impact) {
    const double vt = v1(t), u = e * (v2 - vt);  // relative separation speed after the impact
    const double phase = omega * t + theta;
    const double rel_acc = kG - a1(t);
    const double predicted = 2.0 * u / rel_acc;
    if (predicted / (1.0 - e) < 1e-13) return t + predicted / (1.0 - e);
    // Gap w2 - w1 after s, relative to the impact point, written without cancellation:
    // w1(t+s) - w1(t) = v1 s - v1 (omega s - sin omega s) / omega - 2 a sin(phase) sin^2(omega s / 2).
    auto gap = [&](double s) {
      const double half = std::sin(0.5 * omega * s);
      return -u * s + 0.5 * kG * s * s + vt * x_minus_sin(omega * s) / omega + 2.0 * a * std::sin(phase) * half * half;
    };
    const double ds = predicted / 256.0;
    double s0 = ds * 1e-3, s1 = s0;
    while (gap(s1) < 0.0) {
      s0 = s1;
      s1 += ds;
    }
    for (int i = 0; i < 200 && s1 - s0 > 1e-17; ++i) {
      const double mid = 0.5 * (s0 + s1);
      (gap(mid) < 0.0 ? s0 : s1) = mid;
    }
    t += s1;
    v2 = vt - u + kG * s1;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

// Reference: closed form of the bouncing ball. Dropped from h onto a still table it hits at
// t0 = sqrt(2 h / g) with v0 = g t0; the n-th rebound leaves at e^n v0 and flies 2 e^n v0 / g,
// so the flights sum to a geometric series and the impacts accumulate at
//   t_inf = t0 + (2 v0 / g) (e + e^2 + ...) = t0 + 2 v0 e / (g (1 - e)).
// With contact.sticking_velocity = 0 the sequence never ends by the threshold: only the
// accumulation ends it. All the drop energy m g h is dissipated by t_inf.
TEST(Chattering, BallOnStillTableSticksAtTheAccumulationPointWithoutAThreshold) {
  for (double e : {0.5, 0.8, 0.95}) {
    SCOPED_TRACE(e);
    const double h = 0.1, mass = 10.0;
    Case c = fixed_wall_case(kG);
    c.contact = NewtonRestitutionContact{e, 0.0};
    c.load_mass = ConstantMass{mass};
    const double t0 = std::sqrt(2.0 * h / kG), v0 = kG * t0;
    const double t_inf = t0 + 2.0 * v0 * e / (kG * (1.0 - e));
    c.duration_s = t_inf + 0.5;
    c = with_given_state(c, 0.0, 0.0, -h, 0.0);
    SimulateOptions so = tight_run_options(100.0);
    so.solver.absolute_tolerance_m = 1e-10;
    const SimulationResult r = simulate(c, so);
    ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
    ASSERT_GE(r.impacts.size(), 2u);
    const ImpactRecord& last = accumulation_record(r);
    std::printf("[ measured ] still table, e = %.2f: %zu impacts, sticks at %.12f s, t_inf = %.12f s\n", e,
                r.impacts.size(), last.onset_s, t_inf);
    EXPECT_NEAR(last.onset_s, t_inf, 1e-9 * t_inf);
    EXPECT_NEAR(last.impact_velocity_mps, 0.0, 1e-12);
    // Bounded work: impacts until the rebound apex is below the 1e-10 m tolerance,
    // e^(2n) v0^2 / (2 g) < 1e-10, i.e. n < ln(2 g 1e-10 / v0^2) / (2 ln e) + 2.
    const double n_max = std::log(2.0 * kG * 1e-10 / (v0 * v0)) / (2.0 * std::log(e)) + 2.0;
    EXPECT_LE(static_cast<double>(r.impacts.size()), n_max);
    EXPECT_EQ(r.final_state.mode, ContactMode::Sticking);
    EXPECT_NEAR(r.final_state.x[kW2], 0.0, 1e-12);
    EXPECT_NEAR(r.final_state.x[kV2], 0.0, 1e-12);
    // Conservation of energy: the drop energy is dissipated (impacts and the summed tail).
    EXPECT_TRUE(near_relative(r.dissipated_energy_j, mass * kG * h, 1e-8));
  }
}

// Reference: the impact-by-impact solution above (table_accumulation_time: exact flights
// against the sinusoidal table, bisection to 1e-17 s), continued until the remaining flights
// are below 1e-13 s. The table accelerates at most Gamma = 0.5 g, so the load is always pressed
// towards it (relative acceleration >= g / 2 > 0): dropped from 1 mm, the rebounds shrink and
// accumulate within the first periods, while the table moves by a sizeable fraction of their
// height (the sequence is geometric only in its tail).
TEST(Chattering, BallOnVibratingTableSticksAtTheAccumulationPoint) {
  const double e = 0.6, frequency = 16.0, omega = 2.0 * std::numbers::pi * frequency, gamma = 0.5;
  const double a = gamma * kG / (omega * omega), theta = 0.7, h = 1e-3;
  Case c = fixed_wall_case(kG);
  c.contact = NewtonRestitutionContact{e, 0.0};
  c.load_mass = ConstantMass{10.0};
  c.excitation.motion_amplitude_m = a;
  c.excitation.frequency_hz = frequency;
  c.excitation.phase_rad = theta;
  // Released at rest h above the table's start position; the first impact located by the
  // same scan as the rebounds (the load starts above the table: the gap is negative).
  const double w1_0 = a * std::sin(theta);
  auto gap = [&](double s) { return w1_0 - h + 0.5 * kG * s * s - a * std::sin(omega * s + theta); };
  double s0 = 0.0, s1 = 0.0;
  while (gap(s1) < 0.0) {
    s0 = s1;
    s1 += 1e-5;
  }
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (s0 + s1);
    (gap(mid) < 0.0 ? s0 : s1) = mid;
  }
  const double t_inf = table_accumulation_time(s1, kG * s1, a, omega, theta, e);
  ASSERT_TRUE(std::isfinite(t_inf));
  c.duration_s = t_inf + 0.2;
  c = with_given_state(c, w1_0, a * omega * std::cos(theta), w1_0 - h, 0.0);
  // Tight tolerances (atol 1e-13 m): the last resolved rebounds are a few 1e-13 m high.
  const SimulationResult r = simulate(c, tight_run_options(100.0));
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
  const ImpactRecord& last = accumulation_record(r);
  std::printf("[ measured ] vibrating table: %zu impacts, sticks at %.12f s, reference t_inf = %.12f s\n",
              r.impacts.size(), last.onset_s, t_inf);
  EXPECT_NEAR(last.onset_s, t_inf, 1e-8);
  EXPECT_NEAR(last.impact_velocity_mps, 0.0, 1e-12);
  // Gamma < 1: once stuck the load rides the table to the end.
  EXPECT_EQ(r.final_state.mode, ContactMode::Sticking);
  EXPECT_NEAR(r.final_state.x[kW2] - r.final_state.x[kW1], 0.0, 1e-12);
}

// Reference: the Zeno bound. With a position tolerance far below the rounding of positions
// the summation never applies: the rebounds shrink below the time resolution and events come
// at one instant. The run must then end with the distinct event_pile_up status after a bounded
// number of events (max_events_without_progress), never hang or grow memory.
TEST(Chattering, UnresolvableSequenceEndsWithEventPileUpNotAHang) {
  Case c = fixed_wall_case(kG);
  c.contact = NewtonRestitutionContact{0.5, 0.0};
  c.load_mass = ConstantMass{10.0};
  c.duration_s = 2.0;
  c = with_given_state(c, 0.0, 0.0, -0.1, 0.0);
  SimulateOptions so = tight_run_options(100.0);
  so.solver.absolute_tolerance_m = 1e-300;  // no rebound is ever below it
  const SimulationResult r = simulate(c, so);
  EXPECT_EQ(r.status, RunStatus::EventPileUp) << r.status_message;
  EXPECT_LT(r.stats.events, 5000);
}
