// SPDX-License-Identifier: MIT
// Shooting on the flow map (analysis/periodic_orbit.hpp) against exact linear theory: a frame
// carrying a load that never lifts off (a soft, permanently closed Kelvin-Voigt contact) is a
// linear 2-DOF oscillator x' = A x + b(t). Its period map is affine, P(x) = exp(A T) x + p,
// so the Floquet multipliers are the eigenvalues of exp(A T) and the periodic orbit is the
// steady forced response, whose amplitude the frequency response gives.
#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <numbers>
#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "support/monodromy_checks.hpp"
#include "vibroimpact/analysis/periodic_orbit.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

Case linear_two_body() {
  Case c;
  c.excitation.force_amplitude_n = 2e3;  // small: the static contact force m2 g = 49 kN never reaches 0
  c.support = linear_spring(5.28e6, 127680.0);
  c.contact = KelvinVoigtContact{2e7, 127680.0};
  return c;
}

/// The difference Jacobian is as good as the flow map: tight tolerances.
ShootingOptions tight_shooting() {
  ShootingOptions o;
  o.solver.relative_tolerance = 1e-11;
  o.solver.absolute_tolerance_m = 1e-13;
  return o;
}

TEST(PeriodicOrbit, FloquetMultipliersOfALinearMachineAreTheEigenvaluesOfExpAT) {
  Case c = linear_two_body();
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  const MachineState guess = initial_state(c);  // the static state: off the orbit by the response
  ASSERT_EQ(guess.mode, ContactMode::Pressing);
  const PointScale scale{1e-3, 1e-3 * 2.0 * std::numbers::pi * 16.0};
  const PeriodicOrbit orbit = find_periodic_orbit(c, guess, 1, scale, tight_shooting());
  ASSERT_TRUE(orbit.converged) << orbit.message;
  EXPECT_TRUE(orbit.stable);
  EXPECT_LE(orbit.iterations, 3);  // an affine map: Newton is exact up to the difference Jacobian

  const double period = c.excitation.period_s();
  const Eigen::Matrix4d propagator = (testing::linear_system_matrix(c) * period).exp();
  Eigen::EigenSolver<Eigen::Matrix4d> exact(propagator);
  std::vector<std::complex<double>> expected(exact.eigenvalues().data(), exact.eigenvalues().data() + 4);
  auto by_value = [](std::complex<double> a, std::complex<double> b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  };
  std::vector<std::complex<double>> found = orbit.floquet_multipliers;
  ASSERT_EQ(found.size(), 4u);
  std::sort(expected.begin(), expected.end(), by_value);
  std::sort(found.begin(), found.end(), by_value);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_LT(std::abs(found[i] - expected[i]), 1e-5) << i;
  double largest = 0.0;
  for (const auto& mu : expected) largest = std::max(largest, std::abs(mu));
  EXPECT_NEAR(orbit.max_multiplier_modulus, largest, 1e-5);

  // On the orbit the period map returns the state: the residual is at the tolerance, and one
  // more period from the orbit's state lands on it again.
  const std::optional<MachineState> again_or = flow_map(c, orbit.state, 1, nullptr, tight_shooting().solver);
  ASSERT_TRUE(again_or.has_value());
  const MachineState& again = *again_or;
  EXPECT_NEAR(again.x[kW1], orbit.state.x[kW1], 1e-5 * scale.length_m);
  EXPECT_NEAR(again.x[kV2], orbit.state.x[kV2], 1e-5 * scale.velocity_mps);
}

TEST(PeriodicOrbit, OrbitAmplitudeIsTheForcedResponse) {
  // Steady amplitude of w1 from the frequency response |(K - omega^2 M + i omega D)^-1 f|.
  Case c = linear_two_body();
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  const PointScale scale{1e-3, 1e-3 * 2.0 * std::numbers::pi * 16.0};
  const PeriodicOrbit orbit = find_periodic_orbit(c, initial_state(c), 1, scale, tight_shooting());
  ASSERT_TRUE(orbit.converged) << orbit.message;
  SimulateOptions so;
  so.solver = tight_shooting().solver;
  so.output.timeseries = false;
  so.steady_fraction = 1.0;
  const SimulationResult one_period = simulate_from(c, orbit.state, orbit.state.t_s + c.excitation.period_s(), so);

  const auto& kv = std::get<KelvinVoigtContact>(c.contact);
  const double omega = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
  const double m1 = c.frame_mass_kg, m2 = initial_mass(c.load_mass), k = kv.stiffness_n_per_m;
  using C = std::complex<double>;
  const C i(0.0, 1.0);
  Eigen::Matrix2cd dynamic;
  dynamic << c.support.base_stiffness_n_per_m + k + i * omega * (c.support.damping_n_s_per_m + kv.damping_n_s_per_m) -
                 omega * omega * m1,
      -(k + i * omega * kv.damping_n_s_per_m), -(k + i * omega * kv.damping_n_s_per_m),
      k + i * omega * kv.damping_n_s_per_m - omega * omega * m2;
  const Eigen::Vector2cd response = dynamic.inverse() * Eigen::Vector2cd(c.excitation.force_amplitude_n, 0.0);
  const double exact = std::abs(response[0]);
  EXPECT_NEAR(one_period.frame_amplitude_m, exact, 2e-3 * exact);
}

}  // namespace
}  // namespace vibroimpact
