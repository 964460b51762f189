// SPDX-License-Identifier: MIT
// Physics of the machine model through simulate(): each test compares a run against an
// independent reference named in its comment (exact solution, conservation law, closed form,
// measured convergence order).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "support/physics_helpers.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/simulate.hpp"

using namespace vibroimpact;
using namespace vibroimpact::testing;

namespace {

constexpr double kFrameMass = 15960.0;        // m1, kg (paper)
constexpr double kLoadMass = 5000.0;          // m2, kg (paper)
constexpr double kSupportStiffness = 5.28e6;  // C, N/m (paper)
constexpr double kDamping = 127680.0;         // H, N s/m (paper)
constexpr double kForce = 293e3;              // A, N (paper)
constexpr double kFrequency = 16.0;           // nu, Hz (paper)

/// The frame alone: the load is parked far above the grid (w2 = w1 - parking) and never
/// reaches it within the run. With gravity the load falls freely; `parking` must exceed
/// g t^2 / 2 plus the frame's travel.
Case frame_alone_case(double gravity, double parking, double duration) {
  Case c = quiet_machine_case(gravity);
  c.duration_s = duration;
  c.initial.kind = InitialConditionKind::Given;
  c.initial.w2_m = -parking;
  return c;
}

/// Frame displacement of the forced, damped frame alone:
///   m1 w1'' + H w1' + C w1 = m1 g - A sin(omega t + phi)
ForcedOscillatorSolution frame_alone_exact(const Case& c) {
  const double m1 = c.frame_mass_kg, k = c.support.base_stiffness_n_per_m, h = c.support.damping_n_s_per_m;
  const double omega0 = std::sqrt(k / m1);
  return ForcedOscillatorSolution(omega0, h / (2.0 * std::sqrt(k * m1)), c.gravity_mps2,
                                  -c.excitation.force_amplitude_n / m1, kTwoPi * c.excitation.frequency_hz,
                                  c.excitation.phase_rad, c.initial.w1_m, c.initial.v1_mps);
}

Case forced_frame_case(double gravity) {
  Case c = frame_alone_case(gravity, gravity > 0.0 ? 60.0 : 1.0, 2.0);
  c.support.damping_n_s_per_m = kDamping;
  c.excitation.force_amplitude_n = kForce;
  c.excitation.frequency_hz = kFrequency;
  c.excitation.phase_rad = 0.3;
  return c;
}

/// The frame-alone runs: tight tolerances; the parked load is far away (divergence bound 1 km).
SimulateOptions frame_alone_options(double sample_rate_hz = 1000.0) {
  SimulateOptions o = tight_run_options(sample_rate_hz);
  o.solver.divergence_bound_m = 1e3;
  return o;
}

double max_abs_difference(const std::vector<double>& t, const std::vector<double>& y,
                          const ForcedOscillatorSolution& exact) {
  double worst = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) worst = std::max(worst, std::abs(y[i] - exact.position(t[i])));
  return worst;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// 1. Forced linear oscillator without contact.

// Reference: exact solution (homogeneous + particular) of the forced damped oscillator
// m1 w1'' + H w1' + C w1 = m1 g - A sin(omega t + phi); the load never touches the grid.
TEST(MachineWithoutContact, ForcedFrameMatchesExactSolution) {
  for (double gravity : {0.0, 9.81}) {
    SCOPED_TRACE(gravity == 0.0 ? "without gravity" : "with gravity");
    const Case c = forced_frame_case(gravity);
    const SimulationResult r = simulate(c, frame_alone_options());
    ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
    EXPECT_TRUE(r.impacts.empty());
    const ForcedOscillatorSolution exact = frame_alone_exact(c);
    const double amplitude = *std::max_element(r.series.w1_m.begin(), r.series.w1_m.end()) -
                             *std::min_element(r.series.w1_m.begin(), r.series.w1_m.end());
    const double series_error = max_abs_difference(r.series.t_s, r.series.w1_m, exact);
    const double t_end = r.final_state.t_s;
    const double final_error = std::abs(r.final_state.x[kW1] - exact.position(t_end));
    const double velocity_error = std::abs(r.final_state.x[kV1] - exact.velocity(t_end));
    std::printf(
        "[ measured ] forced frame (g = %.2f): range %.3e m, max series error %.2e m, final %.2e m, "
        "%.2e m/s\n",
        gravity, amplitude, series_error, final_error, velocity_error);
    // 1e-8 of the motion's range, at rtol 1e-10.
    EXPECT_LT(series_error, 1e-8 * amplitude);
    EXPECT_LT(final_error, 1e-8 * amplitude);
    EXPECT_LT(velocity_error, 1e-8 * amplitude * kTwoPi * kFrequency);
    // The load flies freely: w2 = w2(0) + g t^2 / 2.
    EXPECT_NEAR(r.final_state.x[kW2], c.initial.w2_m + 0.5 * gravity * t_end * t_end, 1e-9);
  }
}

// Reference: measured convergence order of RK4 (the paper's method) on the machine: halving
// the fixed step divides the error against the exact solution by ~16.
TEST(MachineWithoutContact, RungeKutta4ConvergesAtFourthOrder) {
  Case c = forced_frame_case(0.0);
  c.duration_s = 1.0;
  SimulateOptions so = frame_alone_options();
  so.solver.method = IntegrationMethod::RungeKutta4;
  so.output.timeseries = false;
  const ForcedOscillatorSolution exact = frame_alone_exact(c);
  std::vector<double> errors;
  for (int per_period : {40, 80, 160}) {
    so.solver.rk4_step_s = 1.0 / (kFrequency * per_period);
    const SimulationResult r = simulate(c, so);
    ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
    ASSERT_DOUBLE_EQ(r.final_state.t_s, c.duration_s);
    errors.push_back(std::abs(r.final_state.x[kW1] - exact.position(c.duration_s)));
  }
  const double p1 = observed_order(errors[0], errors[1]), p2 = observed_order(errors[1], errors[2]);
  std::printf("[ measured ] machine RK4 errors %.3e %.3e %.3e m, orders %.3f %.3f\n", errors[0], errors[1], errors[2],
              p1, p2);
  EXPECT_GT(p1, 3.7);
  EXPECT_LT(p1, 4.3);
  EXPECT_GT(p2, 3.7);
  EXPECT_LT(p2, 4.3);
}

// Reference: measured convergence order of Dormand-Prince on the machine. A loose
// tolerance accepts every step, so max_step alone sets a uniform step; halving it divides
// the error by ~32 (order 5).
TEST(MachineWithoutContact, DormandPrinceConvergesAtFifthOrder) {
  Case c = forced_frame_case(0.0);
  c.duration_s = 1.0;
  SimulateOptions so = frame_alone_options();
  so.output.timeseries = false;
  so.solver.relative_tolerance = 0.5;
  so.solver.absolute_tolerance_m = 1.0;
  const ForcedOscillatorSolution exact = frame_alone_exact(c);
  std::vector<double> errors;
  for (int per_period : {10, 20, 40}) {
    so.solver.max_step_s = 1.0 / (kFrequency * per_period);
    const SimulationResult r = simulate(c, so);
    ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
    EXPECT_EQ(r.stats.rejected_steps, 0);
    errors.push_back(std::abs(r.final_state.x[kW1] - exact.position(c.duration_s)));
  }
  const double p1 = observed_order(errors[0], errors[1]), p2 = observed_order(errors[1], errors[2]);
  std::printf("[ measured ] machine DP54 errors %.3e %.3e %.3e m, orders %.3f %.3f\n", errors[0], errors[1], errors[2],
              p1, p2);
  EXPECT_GT(p1, 4.6);
  EXPECT_LT(p1, 5.4);
  EXPECT_GT(p2, 4.6);
  EXPECT_LT(p2, 5.4);
}

// ---------------------------------------------------------------------------------------
// 2. Energy conservation with a purely elastic contact.

namespace {

/// Load dropped from 50 mm onto the undamped, undriven frame resting at its own
/// equilibrium: an elastic contact keeps it bouncing, the frame ringing on its springs.
Case elastic_bouncing_case(const ContactLaw& law) {
  Case c = quiet_machine_case(9.81);
  c.contact = law;
  c.duration_s = 4.0;
  const double w1 = kFrameMass * c.gravity_mps2 / kSupportStiffness;
  return with_given_state(c, w1, 0.0, w1 - 0.05, 0.0);
}

/// Largest |E(t) - E(0)| over the time series and the final state, J.
template <class Law>
double energy_drift(const Case& c, const Law& law, const SimulationResult& r) {
  const TimeSeries& s = r.series;
  const double e0 = machine_mechanical_energy(c, law, kLoadMass, s.w1_m[0], s.v1_mps[0], s.w2_m[0], s.v2_mps[0]);
  double drift = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    drift = std::max(
        drift,
        std::abs(machine_mechanical_energy(c, law, kLoadMass, s.w1_m[i], s.v1_mps[i], s.w2_m[i], s.v2_mps[i]) - e0));
  const MachineState& f = r.final_state;
  return std::max(drift,
                  std::abs(machine_mechanical_energy(c, law, kLoadMass, f.x[kW1], f.x[kV1], f.x[kW2], f.x[kV2]) - e0));
}

template <class Law>
void expect_energy_conserved(const Law& law, const char* name) {
  const Case c = elastic_bouncing_case(law);
  const SimulateOptions so = tight_run_options(2000.0);
  const SimulationResult r = simulate(c, so);
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
  const TimeSeries& s = r.series;
  const double e0 = machine_mechanical_energy(c, law, kLoadMass, s.w1_m[0], s.v1_mps[0], s.w2_m[0], s.v2_mps[0]);
  // Energy scale: the load's drop energy m2 g h (what is exchanged between the bodies).
  const double scale = kLoadMass * c.gravity_mps2 * 0.05;
  double drift = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    drift = std::max(
        drift,
        std::abs(machine_mechanical_energy(c, law, kLoadMass, s.w1_m[i], s.v1_mps[i], s.w2_m[i], s.v2_mps[i]) - e0));
  const MachineState& f = r.final_state;
  const double final_drift =
      std::abs(machine_mechanical_energy(c, law, kLoadMass, f.x[kW1], f.x[kV1], f.x[kW2], f.x[kV2]) - e0);
  std::printf(
      "[ measured ] %s: %zu impacts, max energy drift %.2e of m2 g h (series), %.2e (final), "
      "recorded dissipation %.2e J\n",
      name, r.impacts.size(), drift / scale, final_drift / scale, r.dissipated_energy_j);
  EXPECT_GE(r.impacts.size(), 10u);
  // Tied to the tolerance: rtol = 1e-10; allow 1e3 rtol over the whole run (the drift of a
  // non-symplectic method grows with the number of steps and impacts).
  EXPECT_LT(drift, 1e3 * so.solver.relative_tolerance * scale);
  EXPECT_LT(final_drift, 1e3 * so.solver.relative_tolerance * scale);
  EXPECT_LT(std::abs(r.dissipated_energy_j), 1e3 * so.solver.relative_tolerance * scale);
  // Tolerance proportionality: 100 times the tolerance, ~100 times the drift.
  SimulateOptions loose = so;
  loose.solver.relative_tolerance *= 100.0;
  loose.solver.absolute_tolerance_m *= 100.0;
  const SimulationResult r_loose = simulate(c, loose);
  ASSERT_EQ(r_loose.status, RunStatus::Finished) << r_loose.status_message;
  const double ratio = energy_drift(c, law, r_loose) / std::max(drift, final_drift);
  std::printf("[ measured ] %s: drift ratio for 100x rtol: %.1f\n", name, ratio);
  EXPECT_GT(ratio, 20.0);
  EXPECT_LT(ratio, 500.0);
}

}  // namespace

// Reference: conservation of mechanical energy (kinetic + spring + gravity + contact
// elastic energy) when nothing dissipates: Hertz contact, no damping, no drive.
TEST(ElasticContact, HertzConservesEnergyOverManyImpacts) { expect_energy_conserved(HertzContact{1e9}, "Hertz"); }

// Reference: the same conservation law with a Kelvin-Voigt contact without damping (c = 0).
TEST(ElasticContact, UndampedKelvinVoigtConservesEnergyOverManyImpacts) {
  expect_energy_conserved(KelvinVoigtContact{2e7, 0.0}, "Kelvin-Voigt c = 0");
}

// ---------------------------------------------------------------------------------------
// 3. Static equilibrium.

namespace {

void expect_stays_at_rest(const Case& c, double w1_expected, double w2_expected) {
  const MachineState start = initial_state(c);
  EXPECT_NEAR(start.x[kW1], w1_expected, 1e-12);
  EXPECT_NEAR(start.x[kW2], w2_expected, 1e-12);
  SimulateOptions so;
  so.output.sample_rate_hz = 200.0;
  const SimulationResult r = simulate(c, so);
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
  double worst = 0.0;
  for (std::size_t i = 0; i < r.series.size(); ++i)
    worst = std::max({worst, std::abs(r.series.w1_m[i] - w1_expected), std::abs(r.series.w2_m[i] - w2_expected)});
  EXPECT_LT(worst, 1e-12) << "the machine left its static equilibrium";
  EXPECT_NEAR(r.final_state.x[kV1], 0.0, 1e-12);
  EXPECT_NEAR(r.final_state.x[kV2], 0.0, 1e-12);
  // The contact carries the load's weight throughout.
  for (std::size_t i = 0; i < r.series.size(); ++i)
    ASSERT_NEAR(r.series.contact_force_n[i], kLoadMass * c.gravity_mps2, 1e-6) << "t = " << r.series.t_s[i];
}

Case static_case(const MultiStageSpring& support, const ContactLaw& law) {
  Case c;
  c.support = support;
  c.contact = law;
  c.excitation.force_amplitude_n = 0.0;
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  c.duration_s = 2.0;
  return c;
}

}  // namespace

// Reference: hand-computed equilibrium of the linear support, w1 = (m1 + m2) g / C, and the
// load sitting at w2 = w1 + m2 g / k on the Kelvin-Voigt contact.
TEST(StaticEquilibrium, LinearSupportStaysPut) {
  const double g = 9.81, k = 2e7;
  const Case c = static_case(linear_spring(kSupportStiffness, kDamping), KelvinVoigtContact{k, kDamping});
  const double w1 = (kFrameMass + kLoadMass) * g / kSupportStiffness;
  EXPECT_NEAR(w1, 0.0389427, 1e-7);  // docs/model.md: 38.9 mm
  expect_stays_at_rest(c, w1, w1 + kLoadMass * g / k);
}

// Reference: the same with the rigid law: the load rests exactly on the grid (sticking).
TEST(StaticEquilibrium, RigidContactRestsOnTheGrid) {
  const double g = 9.81;
  const Case c = static_case(linear_spring(kSupportStiffness, kDamping), NewtonRestitutionContact{0.5, 1e-4});
  const double w1 = (kFrameMass + kLoadMass) * g / kSupportStiffness;
  EXPECT_EQ(initial_state(c).mode, ContactMode::Sticking);
  expect_stays_at_rest(c, w1, w1);
}

// Reference: dual-spring equilibrium in closed form. With the offset Delta below the static
// deflection both coils carry the weight: C1 w1 + C2 (w1 - Delta) = (m1 + m2) g, so
// w1 = ((m1 + m2) g + C2 Delta) / (C1 + C2). Above it only C1 does: w1 = (m1 + m2) g / C1.
TEST(StaticEquilibrium, DualSpringStaysPutOnEitherSideOfTheOffset) {
  const double g = 9.81, k = 2e7, c2 = 3.0e6;
  const double weight = (kFrameMass + kLoadMass) * g;
  {
    SCOPED_TRACE("offset 20 mm, below the static deflection");
    const double offset = 0.020;
    const Case c = static_case(dual_spring(kSupportStiffness, c2, offset, kDamping), KelvinVoigtContact{k, kDamping});
    const double w1 = (weight + c2 * offset) / (kSupportStiffness + c2);
    ASSERT_GT(w1, offset);
    expect_stays_at_rest(c, w1, w1 + kLoadMass * g / k);
  }
  {
    SCOPED_TRACE("offset 60 mm, above the static deflection");
    const double offset = 0.060;
    const Case c = static_case(dual_spring(kSupportStiffness, c2, offset, kDamping), KelvinVoigtContact{k, kDamping});
    const double w1 = weight / kSupportStiffness;
    ASSERT_LT(w1, offset);
    expect_stays_at_rest(c, w1, w1 + kLoadMass * g / k);
  }
  {
    SCOPED_TRACE("three stages, two engaged");
    MultiStageSpring s = linear_spring(kSupportStiffness, kDamping);
    s.extra_stages[0] = {2.0e6, 0.010};
    s.extra_stages[1] = {1.5e6, 0.015};
    s.extra_stages[2] = {4.0e6, 0.500};
    s.extra_count = 3;
    const Case c = static_case(s, KelvinVoigtContact{k, kDamping});
    const double w1 = (weight + 2.0e6 * 0.010 + 1.5e6 * 0.015) / (kSupportStiffness + 2.0e6 + 1.5e6);
    ASSERT_GT(w1, 0.015);
    expect_stays_at_rest(c, w1, w1 + kLoadMass * g / k);
  }
}

// ---------------------------------------------------------------------------------------
// 4. Free period of a dual-spring oscillator.

namespace {

void expect_bilinear_period(double gravity) {
  const double c1 = kSupportStiffness, c2 = 8.0e6, offset = 0.045;
  Case c = frame_alone_case(gravity, gravity > 0.0 ? 60.0 : 1.0, 2.5);
  c.support = dual_spring(c1, c2, offset, 0.0);
  // Start at the soft region's centre m1 g / C1 with a speed that carries the frame well
  // beyond the offset (amplitude in the soft law: 0.7 m/s / 18.2 rad/s = 38 mm).
  const double centre = kFrameMass * gravity / c1, speed = 0.7;
  c.initial.w1_m = centre;
  c.initial.v1_mps = speed;
  c.initial.w2_m = centre - (gravity > 0.0 ? 60.0 : 1.0);
  if (gravity == 0.0) c.support.extra_stages[0].offset_m = 0.015;  // same geometry about w1 = 0
  const double delta = c.support.extra_stages[0].offset_m;
  const double omega1 = std::sqrt(c1 / kFrameMass);
  const double u = std::sqrt(speed * speed - omega1 * omega1 * (delta - centre) * (delta - centre));
  const double expected = bilinear_oscillator_period(kFrameMass, gravity, c1, c2, delta, u);

  const SimulationResult r = simulate(c, frame_alone_options(20000.0));
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
  // The maxima of w1 are the downward zero crossings of v1.
  const std::vector<double> maxima = downward_zero_crossings(r.series.t_s, r.series.v1_mps);
  ASSERT_GE(maxima.size(), 4u);
  double worst = 0.0;
  for (std::size_t i = 1; i < maxima.size(); ++i)
    worst = std::max(worst, std::abs(maxima[i] - maxima[i - 1] - expected));
  const double mean = (maxima.back() - maxima.front()) / static_cast<double>(maxima.size() - 1);
  // The linear-law period would be 2 pi / omega1; the stiff coil must shorten it visibly.
  const double linear_period = kTwoPi / omega1;
  std::printf(
      "[ measured ] dual spring (g = %.2f): closed-form period %.9f s (linear %.6f s), mean measured "
      "%.9f s, worst single period error %.2e s\n",
      gravity, expected, linear_period, mean, worst);
  EXPECT_LT(expected, 0.95 * linear_period);
  EXPECT_LT(std::abs(mean - expected), 1e-8 * expected);
  EXPECT_LT(worst, 1e-7 * expected);
  // The amplitude reaches beyond the offset each period.
  EXPECT_GT(*std::max_element(r.series.w1_m.begin(), r.series.w1_m.end()), delta + 0.005);
}

}  // namespace

// Reference: closed-form period of the bilinear oscillator, the sum of the times spent in
// the soft and in the stiff region, each an arcsin expression of harmonic motion about that
// region's own centre (see bilinear_oscillator_period). Zero crossings of v1 give the
// measured period.
TEST(DualSpring, FreePeriodMatchesBilinearClosedFormWithoutGravity) { expect_bilinear_period(0.0); }
TEST(DualSpring, FreePeriodMatchesBilinearClosedFormWithGravity) { expect_bilinear_period(9.81); }

// ---------------------------------------------------------------------------------------
// 5. One Kelvin-Voigt impact.

// Reference: closed form of the damped linear oscillator m2 d'' + c d' + k d = 0 from d = 0,
// d' = v0, released when the force k d + c d' returns to zero (KelvinVoigtImpact: release
// time by bisection on the analytic force and by the arctan closed form, restitution
// -d'(t_r) / v0, dissipated energy m2 (v0^2 - d'(t_r)^2) / 2 by the work-energy theorem).
// The frame is a fixed wall (prescribed motion of zero amplitude), gravity is off.
TEST(KelvinVoigtContact, OneImpactMatchesClosedForm) {
  const double k = 2e7, cd = kDamping, v0 = 0.5, gap = 1e-3;
  Case c = fixed_wall_case(0.0);
  c.contact = KelvinVoigtContact{k, cd};
  c.duration_s = 0.2;
  c = with_given_state(c, 0.0, 0.0, -gap, v0);
  const SimulationResult r = simulate(c, tight_run_options());
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
  ASSERT_EQ(r.impacts.size(), 1u);
  const ImpactRecord& impact = r.impacts[0];

  const KelvinVoigtImpact exact(kLoadMass, k, cd, v0);
  const double t_release = exact.release_time();
  ASSERT_NEAR(t_release, exact.release_time_closed_form(), 1e-13);
  const double onset = gap / v0;
  const double restitution = -r.final_state.x[kV2] / v0;
  std::printf(
      "[ measured ] KV impact: contact time %.12f s (exact %.12f), e = %.10f (exact %.10f), "
      "dissipated %.6f J (exact %.6f), peak %.4f N (exact %.4f)\n",
      impact.duration_s, t_release, restitution, exact.restitution(), impact.dissipated_energy_j,
      exact.dissipated_energy(), impact.peak_force_n, exact.peak_force());
  EXPECT_NEAR(impact.onset_s, onset, 1e-11);
  EXPECT_NEAR(impact.impact_velocity_mps, v0, 1e-9);
  EXPECT_NEAR(impact.duration_s, t_release, 1e-9);
  EXPECT_NEAR(impact.release_s, onset + t_release, 1e-9);
  EXPECT_NEAR(restitution, exact.restitution(), 1e-8);
  EXPECT_TRUE(near_relative(impact.dissipated_energy_j, exact.dissipated_energy(), 1e-7));
  EXPECT_TRUE(near_relative(r.dissipated_energy_j, exact.dissipated_energy(), 1e-7));
  EXPECT_TRUE(near_relative(impact.peak_force_n, exact.peak_force(), 1e-7));
  // The impulse is the momentum change m2 (v0 + v_r).
  EXPECT_TRUE(near_relative(impact.impulse_n_s, kLoadMass * v0 * (1.0 + exact.restitution()), 1e-6));
  // After release the load flies off at constant speed and never comes back.
  EXPECT_LT(r.final_state.x[kW2], 0.0);
  EXPECT_EQ(r.final_state.mode, ContactMode::Separated);
}

// ---------------------------------------------------------------------------------------
// 6. Energy mass law.

namespace {

Case energy_law_case(double ke, double duration) {
  Case c;  // the paper's machine, Kelvin-Voigt contact, support damping H
  c.load_mass = EnergyDissipationMassLaw{kLoadMass, 2500.0, ke};
  c.duration_s = duration;
  return c;
}

SimulateOptions energy_law_options() {
  SimulateOptions o;
  o.output.sample_rate_hz = 500.0;
  return o;
}

}  // namespace

// Reference: the mass law itself, eqs. (6)-(7): dm/dt = -Ke N integrates to
// m2(0) - m2(t) = Ke E(t), E the dissipated energy; per impact and overall.
TEST(EnergyMassLaw, MassLostEqualsKeTimesDissipatedEnergy) {
  const double ke = 0.03;  // kg/J: ~15 kJ dissipated in 3 s, ~450 kg of mold lost
  const Case c = energy_law_case(ke, 3.0);
  const SimulationResult r = simulate(c, energy_law_options());
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
  ASSERT_GE(r.impacts.size(), 20u);
  const double lost = kLoadMass - r.final_mass_kg;
  std::printf("[ measured ] energy law: %zu impacts, dissipated %.1f J, mass lost %.3f kg\n", r.impacts.size(),
              r.dissipated_energy_j, lost);
  EXPECT_GT(lost, 100.0);                       // measurable...
  EXPECT_GT(r.final_mass_kg, 2500.0 + 1000.0);  // ...but far from the floor
  EXPECT_FALSE(r.final_state.mass_at_floor);
  EXPECT_TRUE(near_relative(lost, ke * r.dissipated_energy_j, 1e-10));
  double impact_loss = 0.0, impact_energy = 0.0;
  for (const ImpactRecord& i : r.impacts) {
    EXPECT_GT(i.dissipated_energy_j, 0.0);
    EXPECT_TRUE(near_relative(i.mass_lost_kg, ke * i.dissipated_energy_j, 1e-9, 1e-12)) << "impact at " << i.onset_s;
    impact_loss += i.mass_lost_kg;
    impact_energy += i.dissipated_energy_j;
  }
  EXPECT_TRUE(near_relative(impact_loss, ke * impact_energy, 1e-10));
  // Impacts account for (almost) all of the loss; the rest is the initial resting episode
  // and an episode still open at the end.
  EXPECT_LE(impact_loss, lost * (1.0 + 1e-12));
  // Along the time series, m2(t) = m2(0) - Ke E(t).
  for (std::size_t i = 0; i < r.series.size(); ++i)
    ASSERT_TRUE(near_relative(r.series.m2_kg[i], kLoadMass - ke * r.series.dissipated_energy_j[i], 1e-11))
        << "t = " << r.series.t_s[i];
}

// Reference: the floor of eq. (7): the mass never goes below the final mass m2_k, and once
// reached it stays there while the contact keeps dissipating.
TEST(EnergyMassLaw, MassStopsAtTheFinalMass) {
  const double ke = 1.0;  // kg/J: the floor is reached within the run
  const Case c = energy_law_case(ke, 3.0);
  const SimulationResult r = simulate(c, energy_law_options());
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
  EXPECT_TRUE(r.final_state.mass_at_floor);
  EXPECT_DOUBLE_EQ(r.final_mass_kg, 2500.0);
  EXPECT_GE(r.final_state.x[kMass], 2500.0);
  EXPECT_GT(ke * r.dissipated_energy_j, 2.0 * (kLoadMass - 2500.0));  // dissipation went on
  for (std::size_t i = 0; i < r.series.size(); ++i) ASSERT_GE(r.series.m2_kg[i], 2500.0) << "t = " << r.series.t_s[i];
  double impact_loss = 0.0;
  for (const ImpactRecord& i : r.impacts) {
    EXPECT_GE(i.mass_lost_kg, 0.0);
    impact_loss += i.mass_lost_kg;
  }
  EXPECT_LE(impact_loss, kLoadMass - 2500.0 + 1e-9);
  // The series reaches the floor and stays there.
  const auto first_floor = std::find(r.series.m2_kg.begin(), r.series.m2_kg.end(), 2500.0);
  ASSERT_NE(first_floor, r.series.m2_kg.end());
  EXPECT_TRUE(std::all_of(first_floor, r.series.m2_kg.end(), [](double m) { return m == 2500.0; }));
}

// ---------------------------------------------------------------------------------------
// 8. Bouncing ball (rigid Newton law) on a still table.

// Reference: the bouncing ball's closed form. Dropped from h, the load hits at
// t1 = sqrt(2h/g) with v0 = g t1; the n-th rebound flies 2 v0 e^n / g; the flights sum to
// t_rest = t1 + 2 v0 e / (g (1 - e)). The sticking threshold v_s stops the sequence at the
// first impact slower than v_s, which shortens it by at most 2 v_s e / (g (1 - e)).
TEST(RigidContact, BouncingBallOnStillTableComesToRestAtPredictedTime) {
  const double g = 9.81, h = 0.1, e = 0.8, v_stick = 1e-4;
  Case c = fixed_wall_case(g);
  c.contact = NewtonRestitutionContact{e, v_stick};
  c.duration_s = 2.0;
  c = with_given_state(c, 0.0, 0.0, -h, 0.0);
  const SimulationResult r = simulate(c, tight_run_options(200.0));
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;

  const double t1 = std::sqrt(2.0 * h / g), v0 = g * t1;
  const double t_rest = t1 + 2.0 * v0 * e / (g * (1.0 - e));
  // Exact impact sequence with the threshold.
  std::vector<double> times, speeds;
  for (double t = t1, v = v0;; t += 2.0 * v * e / g, v *= e) {
    times.push_back(t);
    speeds.push_back(v);
    if (v < v_stick) break;
  }
  ASSERT_GT(std::abs(speeds.back() - v_stick), 1e-3 * v_stick);  // no ambiguity at the threshold
  ASSERT_EQ(r.impacts.size(), times.size());
  for (std::size_t n = 0; n < times.size(); ++n) {
    EXPECT_NEAR(r.impacts[n].onset_s, times[n], 1e-9) << "impact " << n;
    EXPECT_TRUE(near_relative(r.impacts[n].impact_velocity_mps, speeds[n], 1e-7, 1e-12)) << "impact " << n;
  }
  const double t_stick = r.impacts.back().onset_s;
  std::printf("[ measured ] bouncing ball: %zu impacts, sticks at %.9f s, t_rest = %.9f s, bound %.2e s\n",
              r.impacts.size(), t_stick, t_rest, 2.0 * v_stick * e / (g * (1.0 - e)));
  EXPECT_LE(t_stick, t_rest + 1e-9);
  EXPECT_GE(t_stick, t_rest - 2.0 * v_stick * e / (g * (1.0 - e)) - 1e-9);
  // It then rests on the table for the rest of the run.
  EXPECT_EQ(r.final_state.mode, ContactMode::Sticking);
  EXPECT_NEAR(r.final_state.x[kW2], 0.0, 1e-12);
  EXPECT_NEAR(r.final_state.x[kV2], 0.0, 1e-12);
  for (std::size_t i = 0; i < r.series.size(); ++i)
    if (r.series.t_s[i] > t_stick) {
      ASSERT_NEAR(r.series.w2_m[i], 0.0, 1e-12) << "t = " << r.series.t_s[i];
    }
  // The energy dissipated is the drop energy m2 g h (kinetic energy of the last sub-threshold
  // impact included).
  EXPECT_TRUE(near_relative(r.dissipated_energy_j, kLoadMass * g * h, 1e-8));
}

// ---------------------------------------------------------------------------------------
// 9. Graze: a contact that opens and closes within one step.

namespace {

struct GrazeOutcome {
  bool caught = false;
  double onset = 0.0, expected_onset = 0.0, max_penetration = 0.0;
  double contact_over_step = 0.0;
};

/// A light load (10 kg) in free flight reaches its apex exactly when a table vibrating with
/// acceleration amplitude 3 g is at its top, missing it by `overlap` metres: the penetration
///   delta(s) = overlap + g s^2 / 2 - a (1 - cos(omega s)),   s = t - t_apex,
/// is positive only for |s| < sqrt(2 overlap / (a omega^2 - g)), a tiny fraction of a step.
/// The flight is computed backwards from the apex to the initial state.
GrazeOutcome run_graze(double t_apex, double overlap, const ContactLaw& law, double max_step) {
  const double g = 9.81, frequency = 16.0, omega = kTwoPi * frequency;
  const double a = 3.0 * g / (omega * omega);
  Case c = fixed_wall_case(g);
  c.contact = law;
  c.load_mass = ConstantMass{10.0};
  c.excitation.motion_amplitude_m = a;
  c.excitation.frequency_hz = frequency;
  c.excitation.phase_rad = 1.5 * std::numbers::pi - omega * t_apex;  // table top at t_apex
  SimulateOptions so;
  so.solver.max_step_s = max_step;
  so.solver.relative_tolerance = 1e-8;
  so.solver.absolute_tolerance_m = 1e-10;
  c.duration_s = t_apex + 0.02;
  so.output.sample_rate_hz = 0.0;  // every step
  const double w2_apex = -a + overlap;
  c = with_given_state(c, 0.0, 0.0, w2_apex + 0.5 * g * t_apex * t_apex, -g * t_apex);
  // Precondition: before the apex the load is strictly above the table except near the graze.
  const double half_width = std::sqrt(2.0 * overlap / (a * omega * omega - g));
  for (int i = 0; i <= 1000; ++i) {
    const double s = -t_apex + t_apex * i / 1000.0;
    const double delta = overlap + 0.5 * g * s * s - a * (1.0 - std::cos(omega * s));
    if (s < -1.5 * half_width) {
      EXPECT_LT(delta, 0.0) << "the load would touch the table earlier";
    }
  }
  const SimulationResult r = simulate(c, so);
  EXPECT_EQ(r.status, RunStatus::Finished) << r.status_message;
  GrazeOutcome out;
  out.expected_onset = t_apex - half_width;
  for (const ImpactRecord& i : r.impacts)
    if (std::abs(i.onset_s - out.expected_onset) < 0.5 * half_width) out.caught = true;
  for (std::size_t i = 0; i < r.series.size(); ++i)
    out.max_penetration = std::max(out.max_penetration, r.series.w2_m[i] - r.series.w1_m[i]);
  out.max_penetration = std::max(out.max_penetration, r.final_state.x[kW2] - r.final_state.x[kW1]);
  out.contact_over_step = 2.0 * half_width / (c.duration_s / static_cast<double>(r.stats.steps));
  return out;
}

}  // namespace

// Reference: geometry of the graze (closed-form penetration above) and the physical bound
// on the penetration: a missed contact lets the load fall through the grid. The contact lasts
// ~6e-5 s, far less than one step (the flight is a parabola, the table a sinusoid: steps of
// several ms at rtol 1e-8, max_step 10 periods). The apex time is varied over 24 values so
// that the graze falls at different places within the steps.
TEST(Graze, ContactShorterThanAStepIsCaughtAndTheLoadNeverFallsThrough) {
  const double period = 1.0 / 16.0;
  for (const ContactLaw& law :
       {ContactLaw{KelvinVoigtContact{2e7, 1000.0}}, ContactLaw{NewtonRestitutionContact{0.5, 1e-5}}}) {
    const char* name = std::holds_alternative<KelvinVoigtContact>(law) ? "Kelvin-Voigt" : "Newton";
    int missed = 0;
    double worst_contact_over_step = 0.0;
    for (int k = 0; k < 24; ++k) {
      const double t_apex = period * (0.30 + 0.2 * k / 24.0);
      const GrazeOutcome o = run_graze(t_apex, 1e-8, law, 10.0 * period);
      worst_contact_over_step = std::max(worst_contact_over_step, o.contact_over_step);
      if (!o.caught) ++missed;
      EXPECT_TRUE(o.caught) << name << ": graze at t = " << o.expected_onset << " s was missed";
      // Bound: the graze penetrates by at most 1e-8 m; a later real impact of this light load
      // (approach < 1 m/s) at k = 2e7 N/m penetrates < v sqrt(m / k) = 0.7 mm.
      EXPECT_LT(o.max_penetration, 1e-3) << name << ": the load fell through the grid (t_apex = " << t_apex << ")";
    }
    std::printf("[ measured ] graze (%s): %d of 24 missed; contact duration / mean step <= %.3f\n", name, missed,
                worst_contact_over_step);
    EXPECT_LT(worst_contact_over_step, 0.2);  // the contact is much shorter than a step
  }
}

// ---------------------------------------------------------------------------------------
// 11. Bouncing ball on a vibrating table: the period-1 solution.

namespace {

/// Rigid load on a table moving as w1 = a sin(omega t + theta*), started on the table at
/// phase theta* with the upward speed U = g T / 2 of a flight lasting exactly one period T.
Case period_one_case(double gamma, double e, double upward_speed_factor, double periods) {
  const double g = 9.81, frequency = 16.0, omega = kTwoPi * frequency, period = 1.0 / frequency;
  const double a = gamma * g / (omega * omega);
  const double table_speed = g * period * (1.0 - e) / (2.0 * (1.0 + e));
  const double theta = -std::acos(-table_speed / (a * omega));  // table above its mean, decelerating
  Case c = fixed_wall_case(g);
  c.contact = NewtonRestitutionContact{e, 1e-5};
  c.excitation.motion_amplitude_m = a;
  c.excitation.frequency_hz = frequency;
  c.excitation.phase_rad = theta;
  c.duration_s = (periods + 0.5) * period;
  const double w1 = a * std::sin(theta), v1 = a * omega * std::cos(theta);
  return with_given_state(c, w1, v1, w1, -upward_speed_factor * 0.5 * g * period);
}

}  // namespace

// Reference: closed form of the period-1 bouncing solution (one impact per table period T,
// e.g. Tufillaro, Abbott & Reilly, "An Experimental Approach to Nonlinear Dynamics", ch. 3;
// Holmes, J. Sound Vib. 84 (1982) 173). A flight of exactly T returning to the same table
// position needs the upward take-off speed U = g T / 2; Newton's law
// U - V = e (U + V) then fixes the table's upward speed at impact,
// V = g T (1 - e) / (2 (1 + e)), and the impact phase from a omega cos(theta) = -V. The
// relative impact speed is U + V. For Gamma = a omega^2 / g = 1.2, well inside the
// stability interval of the orbit with the table decelerating (Holmes' map:
// pi (1-e)/(1+e) = 1.05 < Gamma < sqrt(1 + (pi (1-e)/(1+e))^2) = 1.45), the orbit is also
// reached from a perturbed start.
TEST(RigidContact, PeriodOneBouncingOnVibratingTableAtClosedFormVelocity) {
  const double g = 9.81, e = 0.5, period = 1.0 / 16.0;
  const double relative_speed = 0.5 * g * period + g * period * (1.0 - e) / (2.0 * (1.0 + e));
  {
    SCOPED_TRACE("started on the orbit");
    const SimulationResult r = simulate(period_one_case(1.2, e, 1.0, 40.0), tight_run_options(100.0));
    ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
    ASSERT_EQ(r.impacts.size(), 40u);
    for (std::size_t n = 0; n < r.impacts.size(); ++n) {
      EXPECT_NEAR(r.impacts[n].onset_s, static_cast<double>(n + 1) * period, 1e-9) << "impact " << n;
      EXPECT_NEAR(r.impacts[n].impact_velocity_mps, relative_speed, 1e-9) << "impact " << n;
    }
  }
  {
    SCOPED_TRACE("started 3% off the orbit");
    const SimulationResult r = simulate(period_one_case(1.2, e, 1.03, 60.0), tight_run_options(100.0));
    ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
    ASSERT_GE(r.impacts.size(), 10u);
    const std::size_t n = r.impacts.size();
    for (std::size_t i = n - 5; i < n; ++i) {
      EXPECT_NEAR(r.impacts[i].onset_s - r.impacts[i - 1].onset_s, period, 1e-8) << "impact " << i;
      EXPECT_NEAR(r.impacts[i].impact_velocity_mps, relative_speed, 1e-8) << "impact " << i;
    }
  }
}
