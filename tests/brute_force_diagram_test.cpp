// SPDX-License-Identifier: MIT
// The brute-force diagram of `continue` (analysis/brute_force_diagram.hpp) on a prescribed
// frame motion: the bouncing ball (tests/support/bouncing_ball.hpp) swept in the table
// amplitude across its stable period-1 range (fold pi/3 < Gamma < flip 1.527). Reference: the
// closed-form period-1 orbit. With the table's phase phi fixed, the impact falls where
// cos(theta) = -pi (1 - e) / (Gamma (1 + e)) (sin(theta) < 0), theta = omega t_i + phi; the
// ball leaves at -g T / 2 and flies one period, so at tau = (t - t_i) mod T
//   w2 = a sin(theta) - (g T / 2) tau + (g / 2) tau^2    (w positive down).
// Every sample at the stroboscopic phase of the start (t = T/2 mod T) must lie on it, and on
// the branch that continue_orbit follows from the same start. The frame's state carried from
// one amplitude to the next used to keep the old amplitude's velocity, and the frame, which
// integrates the prescribed acceleration, drifted (metres in w2 after 40 values). The steps of a
// bifurcation branch (`sweep --bifurcation`) carry their start the same way, and must lie on
// the same exact orbit.
#include <gtest/gtest.h>

#include <cmath>

#include "support/bouncing_ball.hpp"
#include "vibroimpact/analysis/brute_force_diagram.hpp"
#include "vibroimpact/analysis/continuation.hpp"
#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

using namespace bouncing_ball;

/// The closed-form orbit's w2 at time t for the ball case `c` (its phase) at amplitude a.
double exact_w2(const Case& c, double a, double t) {
  const double gamma = gamma_of(a), period = 1.0 / kFrequency;
  const double cos_theta = -kPi * (1.0 - kE) / (gamma * (1.0 + kE));
  const double theta = -std::acos(cos_theta);  // sin(theta) < 0: the stable, lower orbit
  const double t_impact = (theta - c.excitation.phase_rad) / kOmega;
  const double tau = std::fmod(std::fmod(t - t_impact, period) + period, period);
  return a * std::sin(theta) - 0.5 * kG * period * tau + 0.5 * kG * tau * tau;
}

SolverOptions accurate() {
  SolverOptions s;
  s.relative_tolerance = 1e-10;
  s.absolute_tolerance_m = 1e-12;
  return s;
}

TEST(BruteForceDiagram, PrescribedMotionSamplesLieOnTheExactOrbitAndTheContinuedBranch) {
  const auto [c, start] = ball(1.2);  // at t = T/2, 1e-5 m off the orbit
  BruteForceOptions o;
  o.key = "excitation.amplitude";
  o.from = amplitude_of(1.15);
  o.to = amplitude_of(1.45);
  o.values = 7;
  o.transient_periods = 100;
  o.sample_periods = 4;
  o.phase_time_s = start.t_s;
  o.coordinate = kW2;
  o.solver = accurate();
  const BruteForceDiagram d = brute_force_diagram(c, start, o);
  ASSERT_EQ(d.parameter.size(), 7u * 4u);

  ContinuationOptions co;
  co.key = o.key;
  co.from = o.from;
  co.to = o.to;
  co.shooting.solver = accurate();
  co.shooting.tolerance = 1e-9;
  co.shooting.max_iterations = 12;
  co.shooting.max_step = 1.0;
  co.max_points = 200;
  const ContinuationResult branch = continue_orbit(c, start, co);
  ASSERT_GE(branch.branch.size(), 3u) << branch.stop_reason;
  // The branch's w2 at p, linearly between its points (stable all along this range).
  auto branch_w2 = [&](double p) {
    for (std::size_t i = 1; i < branch.branch.size(); ++i) {
      const BranchPoint &a = branch.branch[i - 1], &b = branch.branch[i];
      if ((p - a.parameter) * (p - b.parameter) > 0.0) continue;
      EXPECT_TRUE(a.orbit.stable && b.orbit.stable) << gamma_of(p);
      const double s = (p - a.parameter) / (b.parameter - a.parameter);
      return a.orbit.state.x[kW2] + s * (b.orbit.state.x[kW2] - a.orbit.state.x[kW2]);
    }
    ADD_FAILURE() << "the branch does not reach Gamma " << gamma_of(p);
    return std::nan("");
  };
  for (std::size_t i = 0; i < d.parameter.size(); ++i) {
    const double p = d.parameter[i];
    SCOPED_TRACE("Gamma " + std::to_string(gamma_of(p)));
    // Settled (multipliers well inside the unit circle over 100 periods) to the solver's accuracy.
    EXPECT_NEAR(d.value[i], exact_w2(c, p, start.t_s), 1e-7);
    // The branch between its points: linear interpolation of a smooth curve, steps of ~1e-2 in Gamma.
    EXPECT_NEAR(d.value[i], branch_w2(p), 2e-6);
  }
}

// Each step of a bifurcation branch starts from the previous step's end state carried into its
// case (carried_over). Reference: the closed-form orbit above, and the prescribed motion itself
// (the frame at every stroboscopic instant is where the step's motion puts it). Before the
// carry put the frame on the new amplitude's motion, it kept the old velocity and drifted.
TEST(BifurcationBranch, PrescribedMotionStepsLieOnTheExactOrbit) {
  const auto [c, start] = ball(1.2);
  CaseFile base;
  base.machine = c;
  base.solver = accurate();
  SweepDefinition def;
  def.axes.push_back(SweepAxis{"excitation.amplitude", {}, "excitation.amplitude (test)"});
  for (int i = 0; i < 7; ++i) def.axes[0].values.push_back(amplitude_of(1.15 + 0.05 * i));
  def.bifurcation.sample_periods = 4;
  std::optional<MachineState> from = start;  // a state of Gamma 1.2, carried into the first step
  for (std::size_t step = 0; step < def.axes[0].values.size(); ++step) {
    const BifurcationStep r = compute_bifurcation_step(base, def, BranchDirection::Up, step, from);
    const double a = r.value;
    SCOPED_TRACE("Gamma " + std::to_string(gamma_of(a)));
    ASSERT_EQ(r.regime, RegimeClass::Periodic);
    EXPECT_EQ(r.multiplicity, 1);
    Case cs = c;
    cs.excitation.motion_amplitude_m = a;
    // The stroboscopic instants are whole periods apart: the frame is at one place at all of
    // them. It integrates the prescribed acceleration, so it drifts by the solver's error only
    // (5e-9 m after some hundred periods at rtol 1e-10); a frame carried off its motion by the
    // 4 % amplitude step drifts by about 1e-4 m per period.
    ASSERT_EQ(r.stroboscope_w1_m.size(), 4u);
    for (const double w1 : r.stroboscope_w1_m) EXPECT_NEAR(w1, cs.excitation.prescribed_position(r.end_state.t_s), 1e-7);
    EXPECT_NEAR(r.end_state.x[kV1], cs.excitation.prescribed_velocity(r.end_state.t_s), 1e-7);
    EXPECT_NEAR(r.end_state.x[kW2], exact_w2(cs, a, r.end_state.t_s), 1e-7);
    from = r.end_state;
  }
}

TEST(CarriedInto, PutsAPrescribedFrameOnItsMotionAndKeepsTheGap) {
  const auto [c, start] = ball(1.2);
  Case other = c;
  other.excitation.motion_amplitude_m *= 1.1;
  MachineState s = start;
  s.x[kW2] = s.x[kW1] - 2e-3;  // 2 mm above the table, rising at 0.1 m/s relative to it
  s.x[kV2] = s.x[kV1] - 0.1;
  const MachineState t = carried_into(other, s);
  EXPECT_DOUBLE_EQ(t.x[kW1], other.excitation.prescribed_position(s.t_s));
  EXPECT_DOUBLE_EQ(t.x[kV1], other.excitation.prescribed_velocity(s.t_s));
  EXPECT_NEAR(t.x[kW2] - t.x[kW1], -2e-3, 1e-15);
  EXPECT_NEAR(t.x[kV2] - t.x[kV1], -0.1, 1e-15);
  EXPECT_EQ(t.mode, ContactMode::Separated);
  // A frame driven by a force is not prescribed: its state is kept as it is.
  Case forced = c;
  forced.excitation.kind = ExcitationKind::UnbalancedForce;
  const MachineState u = carried_into(forced, s);
  for (std::size_t i = 0; i < s.x.size(); ++i) EXPECT_EQ(u.x[i], s.x[i]) << i;
}

}  // namespace
}  // namespace vibroimpact
