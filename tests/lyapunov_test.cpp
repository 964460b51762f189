// SPDX-License-Identifier: MIT
// Lyapunov exponents by Benettin/QR from the variational equations (analysis/lyapunov.hpp):
//  - a damped linear machine (a load pressed to the frame for good): the exponents are the
//    real parts of the eigenvalues of A, -zeta_i omega_i, each twice;
//  - the sum of the exponents against the phase-volume contraction counted independently:
//    free flight keeps phase volume (Liouville, trace 0), each rigid impact multiplies it by
//    e^2 (both position and velocity deviation reverse with factor e), so for the bouncing
//    ball sum = 2 ln(e) * impacts / time;
//  - a chaotic bouncing ball (e = 0.8, Gamma = 2.5; the period-doubling cascade of the
//    n = 1 orbit ends below Gamma = 2, Luck & Mehta 1993): largest exponent positive, the
//    same on a rerun, and stable against the averaging window.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <Eigen/Dense>

#include "support/monodromy_checks.hpp"
#include "vibroimpact/analysis/lyapunov.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Lyapunov, DampedLinearMachineHasExponentsMinusZetaOmega) {
  Case c;
  c.excitation.force_amplitude_n = 2e3;  // the load never lifts off: a linear 2-DOF oscillator
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  const Eigen::Matrix4d a = testing::linear_system_matrix(c);
  Eigen::EigenSolver<Eigen::Matrix4d> eigen(a);
  std::vector<double> expected;
  for (int i = 0; i < 4; ++i) expected.push_back(eigen.eigenvalues()[i].real());
  std::sort(expected.begin(), expected.end(), std::greater<>());
  LyapunovOptions o;
  o.transient_periods = 5;
  o.periods = 800;
  const LyapunovSpectrum s = lyapunov_exponents(c, initial_state(c), o);
  ASSERT_EQ(s.status, RunStatus::Finished) << s.message;
  ASSERT_EQ(s.exponents_per_s.size(), 4u);
  EXPECT_EQ(s.impacts, 0);
  // Finite-time exponents converge like 1/(N T) (the frame's rotation within a complex pair
  // and the start's projection): after 800 periods (50 s) each to 2 %, each pair's sum to 0.5 %;
  // the total is exact (Liouville: the trace of A).
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.exponents_per_s[i], expected[i], 0.02 * std::abs(expected[i])) << i;
  EXPECT_NEAR(s.exponents_per_s[0] + s.exponents_per_s[1], expected[0] + expected[1],
              5e-3 * std::abs(expected[0] + expected[1]));
  EXPECT_NEAR(s.volume_contraction_per_s, a.trace(), 1e-6 * std::abs(a.trace()));
}

Case bouncing_ball(double e, double gamma) {
  const double f = 10.0, w = 2.0 * kPi * f;
  Case c;
  c.load_mass = ConstantMass{1.0};
  c.contact = NewtonRestitutionContact{e, 1e-6};
  c.excitation.kind = ExcitationKind::PrescribedMotion;
  c.excitation.motion_amplitude_m = gamma * c.gravity_mps2 / (w * w);
  c.excitation.frequency_hz = f;
  return c;
}

MachineState ball_start(const Case& c) {
  MachineState s;
  s.x[kW1] = c.excitation.prescribed_position(0.0);
  s.x[kV1] = c.excitation.prescribed_velocity(0.0);
  s.x[kW2] = -0.01;  // 1 cm above the table, at rest
  s.x[kMass] = 1.0;
  return s;
}

TEST(Lyapunov, ChaoticBouncingBallHasAPositiveReproducibleExponent) {
  const Case c = bouncing_ball(0.8, 2.5);
  LyapunovOptions o;
  o.periods = 600;
  const LyapunovSpectrum s = lyapunov_exponents(c, ball_start(c), o);
  ASSERT_EQ(s.status, RunStatus::Finished) << s.message;
  EXPECT_GT(s.largest_per_s, 1.0);  // 1/s: deviations grow e-fold in less than 10 periods
  const LyapunovSpectrum again = lyapunov_exponents(c, ball_start(c), o);
  EXPECT_EQ(again.largest_per_s, s.largest_per_s);  // deterministic
  o.periods = 300;
  const LyapunovSpectrum shorter = lyapunov_exponents(c, ball_start(c), o);
  EXPECT_NEAR(shorter.largest_per_s, s.largest_per_s, 0.2 * s.largest_per_s);
  // Liouville: sum of the exponents = mean log volume change = 2 ln e per impact.
  const double time = s.periods * c.excitation.period_s();
  const double contraction = 2.0 * std::log(0.8) * s.impacts / time;
  EXPECT_NEAR(s.exponents_per_s[0] + s.exponents_per_s[1], contraction, 1e-6 * std::abs(contraction));
  EXPECT_NEAR(s.volume_contraction_per_s, contraction, 1e-6 * std::abs(contraction));
}

}  // namespace
}  // namespace vibroimpact
