// SPDX-License-Identifier: MIT
// The generic hybrid integrator on toy systems that have closed-form solutions: accuracy
// against exact solutions, measured convergence orders, event times of a bouncing ball, and
// grazes shorter than a step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "support/physics_helpers.hpp"
#include "vibroimpact/integration/dormand_prince.hpp"
#include "vibroimpact/integration/dormand_prince_853.hpp"
#include "vibroimpact/integration/hybrid_integrator.hpp"
#include "vibroimpact/integration/runge_kutta4.hpp"

using namespace vibroimpact;
using namespace vibroimpact::testing;

namespace {

// A lightly damped oscillator driven off resonance: omega0 = 2, zeta = 0.05, f = 1.5,
// Omega = 3. Its exact solution is ForcedOscillatorSolution (homogeneous + particular).
ForcedDampedOscillator forced_oscillator() {
  ForcedDampedOscillator s;
  s.omega0 = 2.0;
  s.zeta = 0.05;
  s.f = 1.5;
  s.forcing_omega = 3.0;
  return s;
}

ForcedOscillatorSolution forced_oscillator_exact(const ForcedDampedOscillator& s, double x0, double v0) {
  return ForcedOscillatorSolution(s.omega0, s.zeta, 0.0, s.f, s.forcing_omega, 0.0, x0, v0);
}

/// Observer comparing the dense output at each step's midpoint and end with the exact solution.
struct ExactComparison {
  const ForcedOscillatorSolution& exact;
  double max_error = 0.0;
  template <class Dense>
  ObserverAction on_step(const Dense& dense) {
    Vector<2> x;
    for (double theta : {0.5, 1.0}) {
      const double t = dense.t0 + theta * dense.h;
      dense.evaluate(t, x);
      max_error = std::max(max_error, std::abs(x[0] - exact.position(t)));
    }
    return ObserverAction::Continue;
  }
  template <class State, class Record>
  void on_event(std::size_t, double, const State&, const State&, const Record&) {}
};

/// Observer comparing the dense output at each step's midpoint with the exact solution.
struct MidStepComparison {
  const ForcedOscillatorSolution& exact;
  double max_error = 0.0;
  template <class Dense>
  ObserverAction on_step(const Dense& dense) {
    Vector<2> y;
    const double t = dense.t0 + 0.5 * dense.h;
    dense.evaluate(t, y);
    max_error = std::max(max_error, std::abs(y[0] - exact.position(t)));
    return ObserverAction::Continue;
  }
  void on_event(std::size_t, double, const Vector<2>&, const Vector<2>&, const NoEventRecord&) {}
};

/// Observer recording event times.
struct EventTimes {
  std::vector<double> times;
  template <class Dense>
  ObserverAction on_step(const Dense&) {
    return ObserverAction::Continue;
  }
  void on_event(std::size_t, double t, const Vector<2>&, const Vector<2>&, const NoEventRecord&) { times.push_back(t); }
};

template <class Stepper>
double final_error_with_uniform_steps(double h, double t_end) {
  ForcedDampedOscillator system = forced_oscillator();
  const ForcedOscillatorSolution exact = forced_oscillator_exact(system, 1.0, 0.0);
  Stepper stepper;
  Vector<2> x{1.0, 0.0};
  NullObserver observer;
  const auto result = integrate_hybrid(system, stepper, 0.0, x, t_end, uniform_step_options<2>(h), observer);
  EXPECT_EQ(result.status, RunStatus::Finished);
  EXPECT_DOUBLE_EQ(result.t, t_end);
  return std::hypot(x[0] - exact.position(t_end), x[1] - exact.velocity(t_end));
}


/// Observed convergence order at uniform steps h, h/2, h/4 over [0, 10] s: both halvings must
/// give `order` within +-`tolerance` (errors against the exact solution).
template <class Stepper>
void expect_observed_order(double h, double order, double tolerance, const char* name) {
  const double t_end = 10.0;
  const double e1 = final_error_with_uniform_steps<Stepper>(h, t_end);
  const double e2 = final_error_with_uniform_steps<Stepper>(h / 2, t_end);
  const double e3 = final_error_with_uniform_steps<Stepper>(h / 4, t_end);
  const double p12 = observed_order(e1, e2), p23 = observed_order(e2, e3);
  std::printf("[ measured ] %s errors %.3e %.3e %.3e, orders %.3f %.3f\n", name, e1, e2, e3, p12, p23);
  EXPECT_GT(p12, order - tolerance);
  EXPECT_LT(p12, order + tolerance);
  EXPECT_GT(p23, order - tolerance);
  EXPECT_LT(p23, order + tolerance);
}

}  // namespace

// Reference: exact solution of the forced damped linear oscillator (homogeneous + particular).
TEST(DormandPrince54, ForcedDampedOscillatorMatchesExactSolution) {
  ForcedDampedOscillator system = forced_oscillator();
  const ForcedOscillatorSolution exact = forced_oscillator_exact(system, 1.0, 0.0);
  DormandPrince54<2> stepper;
  HybridIntegratorOptions<2> options;
  options.relative_tolerance = 1e-11;
  options.absolute_tolerance = {1e-13, 1e-13};
  Vector<2> x{1.0, 0.0};
  ExactComparison observer{exact};
  const double t_end = 30.0;  // ~10 forced periods, the transient decays to e^-3
  const auto result = integrate_hybrid(system, stepper, 0.0, x, t_end, options, observer);
  ASSERT_EQ(result.status, RunStatus::Finished);
  EXPECT_NEAR(x[0], exact.position(t_end), 1e-9);
  EXPECT_NEAR(x[1], exact.velocity(t_end), 1e-9);
  // The dense output (4th-order interpolant) is as good as the steps themselves.
  EXPECT_LT(observer.max_error, 1e-9);
  std::printf("[ measured ] DP54 rtol 1e-11: final error %.2e, dense-output max error %.2e, %ld steps\n",
              std::abs(x[0] - exact.position(t_end)), observer.max_error, result.counters.steps);
}

// Reference: measured convergence order. RK4's global error is O(h^4): halving the step
// divides it by 16, i.e. an observed order of 4.
TEST(RungeKutta4, ObservedOrderIsFour) {
  expect_observed_order<RungeKutta4<2>>(0.1, 4, 0.3, "RK4");
}

// Reference: measured convergence order. Dormand-Prince's propagated (5th-order) solution
// has global error O(h^5): halving a uniform step divides it by 32.
TEST(DormandPrince54, ObservedOrderIsFiveAtUniformSteps) {
  expect_observed_order<DormandPrince54<2>>(0.1, 5, 0.3, "DP54");
}

// Reference: measured convergence order. Dormand-Prince 8(5,3)'s propagated solution has
// global error O(h^8): halving a uniform step divides it by 256. (Steps omega h = 1.2 down
// to 0.3 on the forcing, 0.8 to 0.2 on the oscillator, so the error stays far above rounding.)
TEST(DormandPrince853, ObservedOrderIsEightAtUniformSteps) {
  expect_observed_order<DormandPrince853<2>>(0.4, 8, 0.5, "DOP853");
}

// Reference: exact solution of the forced damped oscillator, at the adaptive method's
// tolerances: the final state and the 7th-order dense output (mid-step and step ends) within
// a small multiple of the tolerance, in far fewer steps than dopri5 needs for the same.
TEST(DormandPrince853, ForcedDampedOscillatorMatchesExactSolution) {
  ForcedDampedOscillator system = forced_oscillator();
  const ForcedOscillatorSolution exact = forced_oscillator_exact(system, 1.0, 0.0);
  auto run = [&](auto stepper, double& dense_error) {
    HybridIntegratorOptions<2> options;
    options.relative_tolerance = 1e-11;
    options.absolute_tolerance = {1e-13, 1e-13};
    Vector<2> x{1.0, 0.0};
    ExactComparison observer{exact};
    const auto result = integrate_hybrid(system, stepper, 0.0, x, 30.0, options, observer);
    EXPECT_EQ(result.status, RunStatus::Finished);
    EXPECT_NEAR(x[0], exact.position(30.0), 1e-9);
    EXPECT_NEAR(x[1], exact.velocity(30.0), 1e-9);
    dense_error = observer.max_error;
    return result.counters.steps;
  };
  double dense853 = 0.0, dense54 = 0.0;
  const long steps853 = run(DormandPrince853<2>{}, dense853);
  const long steps54 = run(DormandPrince54<2>{}, dense54);
  std::printf("[ measured ] rtol 1e-11: DOP853 %ld steps (dense error %.2e), DP54 %ld steps\n", steps853, dense853,
              steps54);
  EXPECT_LT(dense853, 1e-9);
  EXPECT_LT(3 * steps853, steps54);
}

// Reference: with error-per-step control the global error of an adaptive method is
// proportional to the tolerance (Hairer-Norsett-Wanner I, II.4 "tolerance proportionality"):
// the log-log slope of error against tolerance is close to 1, and the error stays within a
// modest factor of the tolerance on this well-conditioned problem.
TEST(DormandPrince54, GlobalErrorIsProportionalToTolerance) {
  ForcedDampedOscillator system = forced_oscillator();
  const ForcedOscillatorSolution exact = forced_oscillator_exact(system, 1.0, 0.0);
  const double t_end = 20.0;
  std::vector<double> errors;
  const std::vector<double> tolerances{1e-6, 1e-8, 1e-10};
  for (double tol : tolerances) {
    DormandPrince54<2> stepper;
    HybridIntegratorOptions<2> options;
    options.relative_tolerance = tol;
    options.absolute_tolerance = {tol, tol};
    Vector<2> x{1.0, 0.0};
    NullObserver observer;
    const auto result = integrate_hybrid(system, stepper, 0.0, x, t_end, options, observer);
    ASSERT_EQ(result.status, RunStatus::Finished);
    errors.push_back(std::hypot(x[0] - exact.position(t_end), x[1] - exact.velocity(t_end)));
    EXPECT_LT(errors.back(), 1000.0 * tol) << "tolerance " << tol;
  }
  const double slope1 = std::log(errors[0] / errors[1]) / std::log(100.0);
  const double slope2 = std::log(errors[1] / errors[2]) / std::log(100.0);
  std::printf("[ measured ] DP54 error vs tolerance: %.2e %.2e %.2e, slopes %.3f %.3f\n", errors[0], errors[1],
              errors[2], slope1, slope2);
  EXPECT_GT(slope1, 0.7);
  EXPECT_LT(slope1, 1.3);
  EXPECT_GT(slope2, 0.7);
  EXPECT_LT(slope2, 1.3);
}

// Reference: measured convergence order of the dense output. Dormand-Prince's continuous
// extension is 4th order: its local error at mid-step is O(h^5), as is the step's own
// global error, so the mid-step error falls by ~32 when h halves (order >= 4.5 measured
// against the exact solution). RK4's cubic Hermite interpolant has O(h^4) error.
TEST(DenseOutput, InterpolantErrorsConvergeAtTheirOrders) {
  auto mid_step_error = [](auto stepper, double h) {
    ForcedDampedOscillator system = forced_oscillator();
    const ForcedOscillatorSolution exact = forced_oscillator_exact(system, 1.0, 0.0);
    Vector<2> x{1.0, 0.0};
    MidStepComparison observer{exact};
    integrate_hybrid(system, stepper, 0.0, x, 10.0, uniform_step_options<2>(h), observer);
    return observer.max_error;
  };
  const double dp1 = mid_step_error(DormandPrince54<2>{}, 0.2), dp2 = mid_step_error(DormandPrince54<2>{}, 0.1);
  const double rk1 = mid_step_error(RungeKutta4<2>{}, 0.1), rk2 = mid_step_error(RungeKutta4<2>{}, 0.05);
  std::printf("[ measured ] dense output orders: DP54 %.3f, RK4 Hermite %.3f\n", observed_order(dp1, dp2),
              observed_order(rk1, rk2));
  EXPECT_GT(observed_order(dp1, dp2), 4.5);
  EXPECT_GT(observed_order(rk1, rk2), 3.7);
}

// Reference: measured convergence order of dop853's continuous extension: 7th order, local
// error O(h^8) at mid-step, so the mid-step error against the exact solution falls by about
// 256 when h halves (order >= 7.3 measured).
TEST(DenseOutput, Dop853InterpolantConvergesAtOrderEight) {
  auto mid_step_error = [](double h) {
    ForcedDampedOscillator system = forced_oscillator();
    const ForcedOscillatorSolution exact = forced_oscillator_exact(system, 1.0, 0.0);
    Vector<2> x{1.0, 0.0};
    MidStepComparison observer{exact};
    DormandPrince853<2> stepper;
    integrate_hybrid(system, stepper, 0.0, x, 10.0, uniform_step_options<2>(h), observer);
    return observer.max_error;
  };
  const double e1 = mid_step_error(0.4), e2 = mid_step_error(0.2);
  std::printf("[ measured ] dense output order: DOP853 %.3f (%.3e, %.3e)\n", observed_order(e1, e2), e1, e2);
  EXPECT_GT(observed_order(e1, e2), 7.3);
}

// Reference: the bouncing ball's closed form. Dropped from height h at rest, the ball hits
// at t1 = sqrt(2h/g) with speed v0 = g t1, then after flights of 2 v0 e^n / g.
TEST(HybridIntegrator, BouncingBallImpactTimesMatchClosedForm) {
  ToyBouncingBall ball;
  ball.g = 9.81;
  ball.e = 0.8;
  const double h = 1.0;
  EventTimes observer;
  observer.times.reserve(64);
  DormandPrince54<2> stepper;
  HybridIntegratorOptions<2> options;
  options.relative_tolerance = 1e-10;
  options.absolute_tolerance = {1e-12, 1e-12};
  options.max_step = 10.0;  // the flight is a parabola, exact for the method: steps are huge
  Vector<2> x{h, 0.0};
  const double t_end = 3.0;  // before the accumulation point t1 + 2 v0 e / (g (1 - e)) = 4.06 s
  const auto result = integrate_hybrid(ball, stepper, 0.0, x, t_end, options, observer);
  ASSERT_EQ(result.status, RunStatus::Finished);
  const double t1 = std::sqrt(2.0 * h / ball.g), v0 = ball.g * t1;
  std::vector<double> expected;
  for (double t = t1, speed = v0; t < t_end; speed *= ball.e, t += 2.0 * speed / ball.g) expected.push_back(t);
  ASSERT_EQ(observer.times.size(), expected.size());
  // Tolerance tied to rtol: a relative state error of rtol at an event is a time error of
  // rtol h / v0 (height scale over speed); allow 10 of those per event, accumulated over
  // the impacts so far (a late event delays every later one).
  const double per_event = 10.0 * options.relative_tolerance * h / v0;
  for (std::size_t n = 0; n < expected.size(); ++n)
    EXPECT_NEAR(observer.times[n], expected[n], per_event * static_cast<double>(n + 1)) << "impact " << n;
  std::printf("[ measured ] toy bouncing ball: last impact time error %.2e s (allowed %.2e s)\n",
              std::abs(observer.times.back() - expected.back()), per_event * static_cast<double>(expected.size()));
  // Between impacts the parabola is integrated exactly: a handful of steps per flight.
  EXPECT_LT(result.counters.steps, 20 * static_cast<long>(expected.size()));
}

// Reference: a guard positive only on an interval far shorter than the step (a graze)
// must still be detected, wherever the graze falls inside the step. The clock x' = 1 is
// integrated exactly, so the steps are exactly 1 s long and every graze position is tried:
// at the start of a step, in the middle, next to an interior sample, at the end.
TEST(HybridIntegrator, GrazeShorterThanAStepIsFoundAnywhereInTheStep) {
  const double step = 1.0;
  int missed = 0;
  for (int k = 0; k < 64; ++k) {
    GrazingClock clock;
    clock.centre = 1.0 + (k + 0.5) / 64.0;  // inside the second step [1, 2]
    clock.depth = 1e-6;                     // positive on |t - centre| < 1e-3: 1/500 of the step
    DormandPrince54<1> stepper;
    Vector<1> x{0.0};
    NullObserver observer;
    const auto result = integrate_hybrid(clock, stepper, 0.0, x, 3.0, uniform_step_options<1>(step), observer);
    EXPECT_EQ(result.status, RunStatus::Finished);
    if (clock.hits != 1) {
      ++missed;
      ADD_FAILURE() << "graze centred at t = " << clock.centre << " (offset " << clock.centre - 1.0
                    << " into the step) was missed";
      continue;
    }
    EXPECT_NEAR(clock.hit_time, clock.centre - 1e-3, 1e-9) << "graze centred at t = " << clock.centre;
  }
  std::printf("[ measured ] grazes missed: %d of 64 positions in a step\n", missed);
}

// Reference: the same graze straddling a step boundary (half of it in each step).
TEST(HybridIntegrator, GrazeStraddlingAStepBoundaryIsFound) {
  for (double offset : {-5e-4, 0.0, 5e-4}) {
    GrazingClock clock;
    clock.centre = 2.0 + offset;
    clock.depth = 1e-6;
    DormandPrince54<1> stepper;
    Vector<1> x{0.0};
    NullObserver observer;
    integrate_hybrid(clock, stepper, 0.0, x, 3.0, uniform_step_options<1>(1.0), observer);
    EXPECT_EQ(clock.hits, 1) << "graze centred at t = " << clock.centre;
  }
}
