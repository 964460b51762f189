// SPDX-License-Identifier: MIT
// The Jacobian of the flow map from the variational equations and saltation matrices
// (analysis/monodromy.hpp) against three independent references:
//  - the exact monodromy matrix of the bouncing ball's period-1 orbit, composed by hand from
//    free flight and the impact's saltation matrix (derivation in the test), whose
//    determinant is e^2 (Liouville's formula: free flight keeps phase volume, each impact
//    multiplies it by det S = e^2);
//  - Liouville's formula det Phi(T) = exp(trace(A) T) of the linear two-body machine, and its
//    multipliers, the eigenvalues of exp(A T) (Eigen's matrix exponential);
//  - central differences of the flow map over impacting periods, for every contact law, the
//    rigid law with and without sticking, and a dual spring whose stage engages.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "vibroimpact/analysis/monodromy.hpp"
#include "vibroimpact/analysis/periodic_orbit.hpp"
#include "vibroimpact/simulation/simulate.hpp"
#include "support/monodromy_checks.hpp"

namespace vibroimpact {
namespace {

using testing::linear_system_matrix;
using testing::scaled_difference;
using testing::steady_state_of;
using testing::with_contact;

constexpr double kPi = std::numbers::pi;

SolverOptions tight_solver() {
  SolverOptions s;
  s.relative_tolerance = 1e-11;
  s.absolute_tolerance_m = 1e-13;
  return s;
}

// ---------------------------------------------------------------------------------------
// Bouncing ball on a table w1 = a sin(w t + phi) (w positive down, the ball on top).
// Period-1 orbit with one impact per period at table phase theta: from periodicity of the
// flight (v+ = -g T / 2, approach u = v- - v1 = g T / (1 + e)) the table velocity at impact
// is a w cos(theta) = -g T (1 - e) / (2 (1 + e)), i.e. Gamma cos(theta) = -pi (1 - e)/(1 + e),
// Gamma = a w^2 / g. Started at mid-flight (t = T/2 after the impact, the apex: v2 = 0).
// Monodromy = F(T/2) S F(T/2), F(tau) = [[1, tau], [0, 1]] the free flight and
//   S = [[-e, 0], [(1 + e)^2 (1 + Gamma sin theta) / T, -e]]
// the saltation matrix of the impact (guard w2 - w1(t), reset v2+ = (1+e) v1(t) - e v2-).

struct BallOrbit {
  Case c;
  MachineState apex;  // on the orbit, at t = T/2
  Eigen::Matrix2d monodromy;
};

BallOrbit ball_orbit(double gamma, double e, bool upper_root) {
  const double f = 10.0, w = 2.0 * kPi * f, g = 9.81, period = 1.0 / f;
  const double a = gamma * g / (w * w);
  const double cos_theta = -kPi * (1.0 - e) / (gamma * (1.0 + e));
  const double sin_theta = (upper_root ? 1.0 : -1.0) * std::sqrt(1.0 - cos_theta * cos_theta);
  const double theta = std::atan2(sin_theta, cos_theta);
  BallOrbit b;
  b.c.gravity_mps2 = g;
  b.c.load_mass = ConstantMass{1.0};
  b.c.contact = NewtonRestitutionContact{e, 1e-6};
  b.c.excitation.kind = ExcitationKind::PrescribedMotion;
  b.c.excitation.motion_amplitude_m = a;
  b.c.excitation.frequency_hz = f;
  b.c.excitation.phase_rad = theta;  // impact at t = 0 (mod T)
  const double t = 0.5 * period;
  b.apex.t_s = t;
  b.apex.x[kW1] = b.c.excitation.prescribed_position(t);
  b.apex.x[kV1] = b.c.excitation.prescribed_velocity(t);
  b.apex.x[kW2] = a * sin_theta - g * period * period / 8.0;
  b.apex.x[kV2] = 0.0;
  b.apex.x[kMass] = 1.0;
  b.apex.mode = ContactMode::Separated;
  Eigen::Matrix2d flight, jump;
  flight << 1.0, 0.5 * period, 0.0, 1.0;
  jump << -e, 0.0, (1.0 + e) * (1.0 + e) * (1.0 + gamma * sin_theta) / period, -e;
  b.monodromy = flight * jump * flight;
  return b;
}

TEST(Monodromy, BouncingBallMatchesTheExactMonodromyAndLiouville) {
  const double e = 0.5;
  for (bool upper : {false, true}) {
    const BallOrbit b = ball_orbit(1.3, e, upper);
    const FlowSensitivity run = flow_sensitivity(b.c, b.apex, 1, tight_solver());
    ASSERT_EQ(run.status, RunStatus::Finished);
    EXPECT_EQ(run.events.impacts, 1);
    EXPECT_NEAR(run.final_state.x[kW2], b.apex.x[kW2], 1e-9);  // on the orbit
    EXPECT_NEAR(run.final_state.x[kV2], 0.0, 1e-8);
    ASSERT_EQ(run.jacobian.rows(), 2);
    for (int r = 0; r < 2; ++r)
      for (int col = 0; col < 2; ++col)
        EXPECT_NEAR(run.jacobian(r, col), b.monodromy(r, col), 1e-6 * (1.0 + std::abs(b.monodromy(r, col))))
            << "upper " << upper << " entry " << r << col;
    // Liouville: one impact per period, free flight is volume preserving.
    EXPECT_NEAR(run.jacobian.determinant(), e * e, 1e-7);
    // Over three periods three impacts: e^6.
    const FlowSensitivity three = flow_sensitivity(b.c, b.apex, 3, tight_solver());
    EXPECT_NEAR(three.jacobian.determinant(), std::pow(e, 6), 1e-8);
    EXPECT_NEAR(three.log_volume_change, 6.0 * std::log(e), 1e-6);
  }
}

TEST(Monodromy, NewtonConvergesToTheStableAndTheUnstableBallOrbit) {
  // Between the fold (Gamma = pi/3 for e = 0.5) and the period doubling (Gamma = 1.527) the
  // lower root (sin theta < 0) is stable, the upper one a saddle (trace of the exact
  // monodromy -2e + (1+e)^2 (1 + Gamma sin theta) > 1 + e^2).
  for (bool upper : {false, true}) {
    const BallOrbit b = ball_orbit(1.3, 0.5, upper);
    MachineState guess = b.apex;
    guess.x[kW2] += 2e-4;
    guess.x[kV2] += 0.01;
    ShootingOptions o;
    o.solver = tight_solver();
    o.tolerance = 1e-9;
    o.max_iterations = 12;
    o.max_step = 1.0;
    const PeriodicOrbit orbit = find_periodic_orbit(b.c, guess, 1, PointScale{1e-3, 0.1}, o);
    ASSERT_TRUE(orbit.converged) << orbit.message;
    EXPECT_NEAR(orbit.state.x[kW2], b.apex.x[kW2], 1e-8);
    EXPECT_NEAR(orbit.state.x[kV2], 0.0, 1e-7);
    EXPECT_EQ(orbit.stable, !upper) << orbit.message;
    const double trace = b.monodromy.trace();
    EXPECT_NEAR((orbit.floquet_multipliers[0] + orbit.floquet_multipliers[1]).real(), trace, 1e-5);
    if (upper) {
      EXPECT_EQ(stability_verdict(orbit), "unstable (saddle: a multiplier beyond +1)");
    }
    // The difference Jacobian (the cross-check option) finds the same orbit.
    o.jacobian = JacobianMethod::FiniteDifference;
    o.relative_perturbation = 1e-5;
    const PeriodicOrbit by_differences = find_periodic_orbit(b.c, guess, 1, PointScale{1e-3, 0.1}, o);
    ASSERT_TRUE(by_differences.converged) << by_differences.message;
    EXPECT_NEAR(by_differences.state.x[kW2], orbit.state.x[kW2], 1e-8);
  }
}

// ---------------------------------------------------------------------------------------
// Linear two-body machine: a load that never lifts off (permanently pressing Kelvin-Voigt
// contact) is x' = A x + b(t): Phi(T) = exp(A T).

Case linear_two_body() {
  Case c;
  c.excitation.force_amplitude_n = 2e3;
  c.support = linear_spring(5.28e6, 127680.0);
  c.contact = KelvinVoigtContact{2e7, 127680.0};
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  return c;
}

TEST(Monodromy, LinearMachineIsExpATAndObeysLiouville) {
  const Case c = linear_two_body();
  const MachineState start = initial_state(c);
  ASSERT_EQ(start.mode, ContactMode::Pressing);
  const FlowSensitivity run = flow_sensitivity(c, start, 1, tight_solver());
  ASSERT_EQ(run.status, RunStatus::Finished);
  const Eigen::Matrix4d a = linear_system_matrix(c);
  const double period = c.excitation.period_s();
  const Eigen::Matrix4d exact = (a * period).exp();
  // Entries in the units of dx_i/dx_j: compare scaled by a velocity/length ratio omega.
  const double omega = 2.0 * kPi * c.excitation.frequency_hz;
  const Eigen::Vector4d unit(1.0, omega, 1.0, omega);
  for (int r = 0; r < 4; ++r)
    for (int col = 0; col < 4; ++col)
      EXPECT_NEAR(run.jacobian(r, col) * unit[col] / unit[r], exact(r, col) * unit[col] / unit[r], 1e-7)
          << r << col;
  EXPECT_NEAR(run.jacobian.determinant() / std::exp(a.trace() * period), 1.0, 1e-7);
  EXPECT_NEAR(run.log_volume_change, a.trace() * period, 1e-7);
}

// ---------------------------------------------------------------------------------------
// Variational against central differences of the flow map, one impacting period.

Eigen::MatrixXd central_difference_jacobian(const Case& c, const MachineState& x0, int periods) {
  const std::vector<std::size_t> coords = orbit_coordinates(c);
  const auto n = static_cast<Eigen::Index>(coords.size());
  const double omega = 2.0 * kPi * c.excitation.frequency_hz;
  Eigen::MatrixXd j(n, n);
  for (Eigen::Index col = 0; col < n; ++col) {
    const std::size_t k = coords[static_cast<std::size_t>(col)];
    // Steps where the difference is converged: smaller ones meet the noise of event location.
    const double h = (k == kW1 || k == kW2) ? 1e-6 : 1e-6 * omega;
    MachineState plus = x0, minus = x0;
    plus.x[k] += h;
    minus.x[k] -= h;
    plus.mode = consistent_contact_mode(c, plus.x);
    minus.mode = consistent_contact_mode(c, minus.x);
    const auto fp = flow_map(c, plus, periods, nullptr, tight_solver());
    const auto fm = flow_map(c, minus, periods, nullptr, tight_solver());
    for (Eigen::Index r = 0; r < n; ++r) {
      const std::size_t i = coords[static_cast<std::size_t>(r)];
      j(r, col) = (fp->x[i] - fm->x[i]) / (2.0 * h);
    }
  }
  return j;
}

struct LawCase {
  const char* name;
  Case c;
  bool needs_stage = false;
};

std::vector<LawCase> impacting_cases() {
  TaylorSeriesContact taylor;
  taylor.alpha[1][0] = 2e7;
  taylor.alpha[0][1] = 1.2768e5;
  taylor.alpha[1][1] = 2e8;  // a velocity-dependent stiffness term: a truly nonlinear law
  std::vector<LawCase> cases{
      {"kelvin_voigt", with_contact(KelvinVoigtContact{2e7, 127680.0})},
      {"hunt_crossley", with_contact(HuntCrossleyContact{5e9, 1.5, 0.2})},
      {"hertz", with_contact(HertzContact{5e9})},
      {"taylor", with_contact(taylor)},
      {"rigid", with_contact(NewtonRestitutionContact{0.5, 1e-4})},
  };
  LawCase dual{"kelvin_voigt_dual_spring", with_contact(KelvinVoigtContact{2e7, 127680.0}), true};
  dual.c.support = dual_spring(5.28e6, 12 * 5.28e6, 0.012, 127680.0);
  cases.push_back(dual);
  return cases;
}

TEST(Monodromy, VariationalJacobianMatchesCentralDifferencesForEveryLaw) {
  // Two periods: some laws impact only every other period here.
  for (const LawCase& lc : impacting_cases()) {
    const MachineState x0 = steady_state_of(lc.c, tight_solver());
    const FlowSensitivity run = flow_sensitivity(lc.c, x0, 2, tight_solver());
    ASSERT_EQ(run.status, RunStatus::Finished) << lc.name;
    EXPECT_GE(run.events.impacts, 1) << lc.name;
    if (lc.needs_stage) {
      EXPECT_GE(run.events.stage_switches, 1) << lc.name;
    }
    const Eigen::MatrixXd fd = central_difference_jacobian(lc.c, x0, 2);
    EXPECT_LT(scaled_difference(lc.c, run.jacobian, fd), 2e-5)
        << lc.name << "\nvariational\n" << run.jacobian << "\ndifferences\n" << fd;
  }
}

TEST(Monodromy, StickingCollapsesTheRelativeMotion) {
  // A rigid load with e = 0 lands and sticks (momentum conserved, relative velocity lost):
  // the saltation matrix of the landing has rank 2 in the relative coordinates, so the
  // period Jacobian has two zero multipliers whatever the rest of the machine does. Started
  // in flight, where central differences of the flow map are defined on both sides.
  const Case c = with_contact(NewtonRestitutionContact{0.0, 1e-4});
  MachineState x0 = steady_state_of(c, tight_solver());
  SimulateOptions so;
  so.solver = tight_solver();
  so.output.timeseries = false;
  for (int i = 0; i < 16 && x0.mode != ContactMode::Separated; ++i)
    x0 = simulate_from(c, x0, x0.t_s + c.excitation.period_s() / 16.0, so).final_state;
  ASSERT_EQ(x0.mode, ContactMode::Separated);
  const FlowSensitivity run = flow_sensitivity(c, x0, 1, tight_solver());
  ASSERT_EQ(run.status, RunStatus::Finished);
  ASSERT_GE(run.events.impacts, 1);
  const std::vector<std::complex<double>> mu = multipliers_of(run.jacobian);
  EXPECT_LT(std::abs(mu[2]), 1e-6);
  EXPECT_LT(std::abs(mu[3]), 1e-6);
  const Eigen::MatrixXd fd = central_difference_jacobian(c, x0, 1);
  EXPECT_LT(scaled_difference(c, run.jacobian, fd), 2e-5) << run.jacobian << "\n" << fd;
}

TEST(Monodromy, AStuckStartIsProjectedOntoTheConstraint) {
  // A load stuck to the frame for the whole period (small excitation): the frame and load
  // move as one body of mass m1 + m2, a linear oscillator, whose period map the 2 x 2 block
  // of (w1, v1) must equal: exp(A T) with A = [[0, 1], [-C/(m1+m2), -H/(m1+m2)]].
  Case c = with_contact(NewtonRestitutionContact{0.0, 1e-4});
  c.excitation.force_amplitude_n = 20e3;
  const MachineState x0 = steady_state_of(c, tight_solver());
  ASSERT_EQ(x0.mode, ContactMode::Sticking);
  const FlowSensitivity run = flow_sensitivity(c, x0, 1, tight_solver());
  ASSERT_EQ(run.events.impacts, 0);
  const double m = c.frame_mass_kg + initial_mass(c.load_mass);
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -c.support.base_stiffness_n_per_m / m, -c.support.damping_n_s_per_m / m;
  const Eigen::Matrix2d exact = (a * c.excitation.period_s()).exp();
  const std::vector<std::complex<double>> mu = multipliers_of(run.jacobian);
  Eigen::EigenSolver<Eigen::Matrix2d> exact_mu(exact);
  EXPECT_NEAR(std::abs(mu[0]), std::abs(exact_mu.eigenvalues()[0]), 1e-7);
  EXPECT_NEAR(std::abs(mu[1]), std::abs(exact_mu.eigenvalues()[1]), 1e-7);
  EXPECT_LT(std::abs(mu[2]), 1e-9);
  EXPECT_LT(std::abs(mu[3]), 1e-9);
}

}  // namespace
}  // namespace vibroimpact
