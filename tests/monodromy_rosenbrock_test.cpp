// SPDX-License-Identifier: MIT
// The variational equations (monodromy with saltation, analysis/monodromy.hpp) integrated by
// Rodas4 under solver.method = "rosenbrock" (and "auto" where it resolves to rosenbrock),
// against independent references:
//  - the exact monodromy of the bouncing ball's period-1 orbit (free flight, the impact's
//    saltation matrix: derivation in monodromy_test.cpp), det = e^2;
//  - the Dormand-Prince variational Jacobian over impacting periods for every contact law
//    (two methods of different kind must agree to their tolerance), and the Floquet
//    multipliers of a shooting orbit found with each method;
//  - the stiff machine (support damping 1.3e13 N s/m, where the explicit method needs about
//    1e8 steps a period and is refused): its load presses on the grid all period, so the
//    machine is linear and the period map's Jacobian is exp(A T) (Eigen's matrix
//    exponential), with the Floquet multipliers its eigenvalues.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "vibroimpact/analysis/monodromy.hpp"
#include "vibroimpact/analysis/periodic_orbit.hpp"
#include "vibroimpact/simulation/run_cost.hpp"
#include "vibroimpact/simulation/simulate.hpp"
#include "support/bouncing_ball.hpp"
#include "support/monodromy_checks.hpp"

namespace vibroimpact {
namespace {

using testing::linear_system_matrix;
using testing::scaled_difference;
using testing::steady_state_of;
using testing::with_contact;

constexpr double kPi = std::numbers::pi;

SolverOptions tight_solver(IntegrationMethod method) {
  SolverOptions s;
  s.method = method;
  s.relative_tolerance = 1e-10;
  s.absolute_tolerance_m = 1e-12;
  return s;
}

std::vector<std::complex<double>> sorted(std::vector<std::complex<double>> mu) {
  std::sort(mu.begin(), mu.end(), [](std::complex<double> a, std::complex<double> b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return mu;
}

// Bouncing ball on a table w1 = a sin(w t + theta) with one impact per period at t = 0 (mod T),
// started at the apex t = T/2 (monodromy_test.cpp derives it): monodromy F(T/2) S F(T/2).
TEST(MonodromyRosenbrock, BouncingBallMatchesTheExactMonodromy) {
  const double gamma = 1.3, e = bouncing_ball::kE, period = 1.0 / bouncing_ball::kFrequency;
  auto [c, apex] = bouncing_ball::ball(gamma);
  apex.x[kW2] -= 1e-5;  // ball() starts 1e-5 m off the orbit: on it here
  apex.mode = ContactMode::Separated;
  const double sin_theta = std::sin(c.excitation.phase_rad);
  Eigen::Matrix2d flight, jump;
  flight << 1.0, 0.5 * period, 0.0, 1.0;
  jump << -e, 0.0, (1.0 + e) * (1.0 + e) * (1.0 + gamma * sin_theta) / period, -e;
  const Eigen::Matrix2d exact = flight * jump * flight;

  const FlowSensitivity run = flow_sensitivity(c, apex, 1, tight_solver(IntegrationMethod::Rosenbrock));
  ASSERT_EQ(run.status, RunStatus::Finished);
  EXPECT_EQ(run.events.impacts, 1);
  for (int r = 0; r < 2; ++r)
    for (int col = 0; col < 2; ++col)
      EXPECT_NEAR(run.jacobian(r, col), exact(r, col), 1e-6 * (1.0 + std::abs(exact(r, col)))) << r << col;
  EXPECT_NEAR(run.jacobian.determinant(), e * e, 1e-7);  // Liouville: det S = e^2
}

TEST(MonodromyRosenbrock, AgreesWithDormandPrinceForEveryLaw) {
  TaylorSeriesContact taylor;
  taylor.alpha[1][0] = 2e7;
  taylor.alpha[0][1] = 1.2768e5;
  taylor.alpha[1][1] = 2e8;  // velocity-dependent stiffness: D_x A != 0 inside the contact
  const std::vector<std::pair<const char*, Case>> cases{
      {"kelvin_voigt", with_contact(KelvinVoigtContact{2e7, 127680.0})},
      {"hunt_crossley", with_contact(HuntCrossleyContact{5e9, 1.5, 0.2})},
      {"hertz", with_contact(HertzContact{5e9})},
      {"taylor", with_contact(taylor)},
      {"rigid", with_contact(NewtonRestitutionContact{0.5, 1e-4})},
  };
  for (const auto& [name, c] : cases) {
    const MachineState x0 = steady_state_of(c, tight_solver(IntegrationMethod::DormandPrince54));
    const FlowSensitivity explicit_run = flow_sensitivity(c, x0, 2, tight_solver(IntegrationMethod::DormandPrince54));
    const FlowSensitivity implicit_run = flow_sensitivity(c, x0, 2, tight_solver(IntegrationMethod::Rosenbrock));
    ASSERT_EQ(implicit_run.status, RunStatus::Finished) << name;
    EXPECT_GE(implicit_run.events.impacts, 1) << name;
    // The rigid law's chattering micro-impacts (summed to their accumulation point) are
    // counted as the step sequence meets them; soft contacts have one count.
    if (!std::holds_alternative<NewtonRestitutionContact>(c.contact)) {
      EXPECT_EQ(implicit_run.events.impacts, explicit_run.events.impacts) << name;
    }
    EXPECT_LT(scaled_difference(c, implicit_run.jacobian, explicit_run.jacobian), 2e-5)
        << name << "\nrosenbrock\n" << implicit_run.jacobian << "\ndopri5\n" << explicit_run.jacobian;
  }
}

TEST(MonodromyRosenbrock, FloquetMultipliersOfAnImpactingOrbitAgreeWithDormandPrince) {
  const Case c = with_contact(KelvinVoigtContact{2e7, 127680.0});
  const MachineState guess = steady_state_of(c, tight_solver(IntegrationMethod::DormandPrince54));
  const PointScale scale{1e-3, 1e-3 * 2.0 * kPi * c.excitation.frequency_hz};
  std::vector<std::vector<std::complex<double>>> mu;
  for (IntegrationMethod m : {IntegrationMethod::DormandPrince54, IntegrationMethod::Rosenbrock}) {
    ShootingOptions o;
    o.solver = tight_solver(m);
    const PeriodicOrbit orbit = find_periodic_orbit(c, guess, 1, scale, o);
    ASSERT_TRUE(orbit.converged) << orbit.message;
    ASSERT_EQ(orbit.floquet_multipliers.size(), 4u);
    mu.push_back(sorted(orbit.floquet_multipliers));
  }
  for (std::size_t i = 0; i < 4; ++i) EXPECT_LT(std::abs(mu[0][i] - mu[1][i]), 1e-6) << i;
}

/// The stiff machine of stiff_machine_test.cpp: the paper machine on a support damping of
/// 1.3e13 N s/m (frame mode rate c / m1 = 8.1e8 1/s), from its static equilibrium, where the
/// load presses on the grid for the whole period (the frame hardly moves).
Case stiff_machine() {
  Case c;
  c.support.damping_n_s_per_m = 1.3e13;
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  return c;
}

TEST(MonodromyRosenbrock, StiffMachineIsExpATUnderRosenbrockAndAuto) {
  const Case c = stiff_machine();
  const double period = c.excitation.period_s();
  SolverOptions automatic = tight_solver(IntegrationMethod::Auto);
  ASSERT_EQ(resolved_method(c, automatic, period), IntegrationMethod::Rosenbrock);  // dopri5 is stiff-limited here
  const MachineState start = initial_state(c);
  ASSERT_EQ(start.mode, ContactMode::Pressing);
  const Eigen::Matrix4d exact = (linear_system_matrix(c) * period).exp();
  const std::vector<std::complex<double>> exact_mu = sorted(multipliers_of(exact));
  for (IntegrationMethod m : {IntegrationMethod::Rosenbrock, IntegrationMethod::Auto}) {
    const FlowSensitivity run = flow_sensitivity(c, start, 1, tight_solver(m));
    ASSERT_EQ(run.status, RunStatus::Finished);
    EXPECT_EQ(run.events.impacts, 0);  // the load stays on the grid: one linear mode all period
    EXPECT_LT(scaled_difference(c, run.jacobian, exact), 1e-6) << "rosenbrock\n" << run.jacobian << "\nexact\n" << exact;
    const std::vector<std::complex<double>> mu = sorted(multipliers_of(run.jacobian));
    for (std::size_t i = 0; i < 4; ++i) EXPECT_LT(std::abs(mu[i] - exact_mu[i]), 1e-6) << i;
  }
}

}  // namespace
}  // namespace vibroimpact
