// SPDX-License-Identifier: MIT
// solver.method = "exact_flight" (simulation/exact_flight.hpp): the closed-form free flight
// against a textbook forced oscillator written another way and against dop853 on the ODE,
// the whole energy-law run against dopri5 at rtol 1e-12, and the fall-back of cases without
// the closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdio>

#include "support/physics_helpers.hpp"
#include "vibroimpact/integration/hybrid_integrator.hpp"
#include "vibroimpact/simulation/exact_flight.hpp"
#include "vibroimpact/simulation/machine_system.hpp"
#include "vibroimpact/simulation/simulate.hpp"

using namespace vibroimpact;
using namespace vibroimpact::testing;

namespace {

/// The paper's machine with the energy law (bench/simulation_bench.cpp's case).
Case energy_law_case(double duration_s) {
  Case c;
  c.duration_s = duration_s;
  c.load_mass = EnergyDissipationMassLaw{5000.0, 2500.0, 4.9e-3};
  return c;
}

SimulateOptions options_for(IntegrationMethod method, double rtol) {
  SimulateOptions o;
  o.solver.method = method;
  o.solver.relative_tolerance = rtol;
  o.solver.absolute_tolerance_m = rtol * 1e-2;
  o.output.timeseries = false;
  return o;
}

/// A state in the air: the load 1 m above the frame, moving up.
ContinuousState airborne_state() { return {0.004, -0.3, -1.0, -2.0, 5000.0, 12.0}; }

}  // namespace

// Reference: the undamped forced oscillator m w'' + K w = m g - A sin(omega t), whose
// solution is w = m g / K + a cos(w0 t) + b sin(w0 t) + A / (m (omega^2 - w0^2)) sin(omega t)
// (a and b from w(0), w'(0)); the load falls freely, w2 = w2(0) + v2(0) t + g t^2 / 2.
TEST(ExactFlight, UndampedFlightIsTheTextbookForcedOscillator) {
  Case c;
  c.support = linear_spring(5.28e6, 0.0);
  const double m = c.frame_mass_kg, k = c.support.base_stiffness_n_per_m, g = c.gravity_mps2;
  const double a_force = c.excitation.force_amplitude_n, omega = kTwoPi * c.excitation.frequency_hz;
  const double w0 = std::sqrt(k / m);
  const ContinuousState x0 = airborne_state();
  const double forced = a_force / (m * (omega * omega - w0 * w0));
  const double a = x0[kW1] - m * g / k, b = (x0[kV1] - forced * omega) / w0;
  FlightSegment segment;
  segment.start(frame_flight_model(c, x0[kW1], x0[kV1]), 0.0, x0);
  for (double t : {0.0, 0.01, 0.0625, 0.3, 1.7}) {
    ContinuousState x;
    segment.evaluate(t, x);
    const double w1 = m * g / k + a * std::cos(w0 * t) + b * std::sin(w0 * t) + forced * std::sin(omega * t);
    const double v1 = -a * w0 * std::sin(w0 * t) + b * w0 * std::cos(w0 * t) + forced * omega * std::cos(omega * t);
    EXPECT_NEAR(x[kW1], w1, 1e-14) << t;
    EXPECT_NEAR(x[kV1], v1, 1e-12) << t;
    EXPECT_NEAR(x[kW2], x0[kW2] + x0[kV2] * t + 0.5 * g * t * t, 1e-14) << t;
    EXPECT_NEAR(x[kV2], x0[kV2] + g * t, 1e-14) << t;
    EXPECT_EQ(x[kMass], x0[kMass]);
    EXPECT_EQ(x[kEnergy], x0[kEnergy]);
  }
}

// Reference: dop853 at rtol 1e-13 on the machine's own right-hand side in flight
// (MachineSystem::derivative, Separated), for an underdamped, an overdamped and a critically
// damped frame, with a phase and an engaged second spring stage.
TEST(ExactFlight, DampedFlightAgreesWithTheIntegratedEquations) {
  const double critical = 2.0 * std::sqrt((5.28e6 + 3.0e6) * 15960.0);  // of C1 + C2, the engaged stiffness
  for (double damping : {127680.0, 3.0 * critical, critical}) {
    Case c;
    c.support = dual_spring(5.28e6, 3.0e6, -0.01, damping);  // stage engaged from w1 = -10 mm
    c.excitation.phase_rad = 0.7;
    ContinuousState x0 = airborne_state();
    x0[kV1] = 0.1;  // moving down, away from the offset
    MachineState start;
    start.x = x0;
    MachineSystem<KelvinVoigtContact> system(c, std::get<KelvinVoigtContact>(c.contact), start, 1e3);
    ASSERT_EQ(system.mode(), ContactMode::Separated);
    FlightSegment segment;
    segment.start(frame_flight_model(c, x0[kW1], x0[kV1]), 0.0, x0);
    // Integrate 0.05 s with small uniform dop853 steps (no events: the frame stays past the offset).
    DormandPrince853<kStateSize> dop;
    ContinuousState x = x0, f, x_new, f_new, err;
    system.derivative(0.0, x, f);
    constexpr int kSteps = 200;
    const double h = 0.05 / kSteps;
    for (int i = 0; i < kSteps; ++i) {
      dop.step(system, i * h, x, f, h, x_new, f_new, err);
      x = x_new;
      f = f_new;
      ASSERT_GT(x[kW1], -0.01);
    }
    ContinuousState exact;
    segment.evaluate(0.05, exact);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(exact[i], x[i], 1e-12 * std::max(1.0, std::abs(x[i]))) << damping << " " << i;
  }
}

// Reference: dopri5 at rtol 1e-12 (an independent integrator at a 1e6 times tighter
// tolerance) on 20 s of the energy-law case: the same impacts, onset times within 1e-7 s,
// peak forces within 1e-6 relative (the accuracy) at rtol 1e-6, with fewer steps
// right-hand sides than dop853 at that tolerance.
TEST(ExactFlight, EnergyLawImpactsAgreeWithDopri5AtRtol1e12) {
  const Case c = energy_law_case(20.0);
  const SimulationResult reference = simulate(c, options_for(IntegrationMethod::DormandPrince54, 1e-12));
  const SimulationResult exact = simulate(c, options_for(IntegrationMethod::ExactFlight, 1e-6));
  const SimulationResult dop853 = simulate(c, options_for(IntegrationMethod::DormandPrince853, 1e-6));
  ASSERT_EQ(exact.status, RunStatus::Finished);
  ASSERT_GT(reference.impacts.size(), 300u);
  ASSERT_EQ(exact.impacts.size(), reference.impacts.size());
  double worst_peak = 0.0, worst_onset = 0.0;
  for (std::size_t i = 0; i < exact.impacts.size(); ++i) {
    const ImpactRecord &e = exact.impacts[i], &r = reference.impacts[i];
    worst_peak = std::max(worst_peak, std::abs(e.peak_force_n - r.peak_force_n) / r.peak_force_n);
    worst_onset = std::max(worst_onset, std::abs(e.onset_s - r.onset_s));
  }
  RecordProperty("impacts", static_cast<int>(exact.impacts.size()));
  char text[64];
  std::snprintf(text, sizeof text, "peak force %.3g, onset %.3g s", worst_peak, worst_onset);
  RecordProperty("worst_errors", text);
  EXPECT_LT(worst_peak, 1e-6);
  EXPECT_LT(worst_onset, 1e-7);
  EXPECT_NEAR(exact.final_mass_kg, reference.final_mass_kg, 1e-6 * reference.final_mass_kg);
  EXPECT_LT(exact.stats.rhs_evaluations, 0.7 * static_cast<double>(dop853.stats.rhs_evaluations));
}

// Cases without the closed form fall back to dop853 in every mode: the run is dop853's,
// number for number.
TEST(ExactFlight, CasesWithoutTheClosedFormFallBackToDop853) {
  Case ramp = energy_law_case(2.0);
  ramp.excitation.ramp = {true, 10.0, 5.0};
  Case motion = energy_law_case(2.0);
  motion.excitation.kind = ExcitationKind::PrescribedMotion;
  motion.excitation.motion_amplitude_m = 0.003;
  Case linear_mass = energy_law_case(2.0);
  linear_mass.load_mass = LinearMassLoss{};
  Case resonant = energy_law_case(2.0);
  resonant.support = linear_spring(resonant.frame_mass_kg * std::pow(kTwoPi * 16.0, 2), 0.0);
  EXPECT_TRUE(exact_flight_applies(energy_law_case(2.0)));
  for (const Case& c : {ramp, motion, linear_mass, resonant}) {
    EXPECT_FALSE(exact_flight_applies(c));
    const SimulationResult a = simulate(c, options_for(IntegrationMethod::ExactFlight, 1e-7));
    const SimulationResult b = simulate(c, options_for(IntegrationMethod::DormandPrince853, 1e-7));
    ASSERT_EQ(a.impacts.size(), b.impacts.size());
    EXPECT_EQ(a.stats.steps, b.stats.steps);
    EXPECT_EQ(a.final_state.x, b.final_state.x);
    for (std::size_t i = 0; i < a.impacts.size(); ++i) EXPECT_EQ(a.impacts[i].peak_force_n, b.impacts[i].peak_force_n);
  }
}

// A rigid (Newton) contact: the flight between rebounds is exact, sticking is dop853's.
// Reference: dopri5 at rtol 1e-12 with the same absolute tolerance (it sets the chattering
// height that is summed), the first 20 impacts within 1e-7 s.
TEST(ExactFlight, RigidContactImpactsAgreeWithDopri5) {
  Case c;
  c.duration_s = 1.0;
  c.contact = NewtonRestitutionContact{0.5, 1e-4};
  SimulateOptions fine = options_for(IntegrationMethod::DormandPrince54, 1e-12), exact_options = fine;
  exact_options.solver.method = IntegrationMethod::ExactFlight;
  exact_options.solver.relative_tolerance = 1e-8;
  const SimulationResult reference = simulate(c, fine);
  const SimulationResult exact = simulate(c, exact_options);
  ASSERT_EQ(exact.status, RunStatus::Finished);
  ASSERT_GT(reference.impacts.size(), 20u);
  ASSERT_GT(exact.impacts.size(), 20u);
  for (std::size_t i = 0; i < 20; ++i) EXPECT_NEAR(exact.impacts[i].onset_s, reference.impacts[i].onset_s, 1e-7) << i;
}

// Reference: libm's sin, cos and exp over the ranges the flight steps use.
TEST(ExactFlight, StepSinesAndExponentialsMatchLibm) {
  for (double x = -1.6; x <= 1.6; x += 1e-3) {
    double s, c;
    detail::step_sincos(x, s, c);
    EXPECT_NEAR(s, std::sin(x), 4e-16) << x;
    EXPECT_NEAR(c, std::cos(x), 4e-16) << x;
  }
  for (double x = -0.1; x <= 0.1; x += 1e-4) EXPECT_NEAR(detail::step_exp(x), std::exp(x), 4e-16 * std::exp(x)) << x;
}
