// SPDX-License-Identifier: MIT
// The seam between the hybrid integrator and what it integrates, as types: the concepts
// (compile time), the earliest crossing as std::optional, the named step-size controller,
// one RunStatus with distinct reasons carried unchanged to SimulationResult, and options
// validated, never clamped.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "support/physics_helpers.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/integration/dormand_prince.hpp"
#include "vibroimpact/integration/earliest_crossing.hpp"
#include "vibroimpact/integration/hybrid_concepts.hpp"
#include "vibroimpact/integration/hybrid_integrator.hpp"
#include "vibroimpact/integration/runge_kutta4.hpp"
#include "vibroimpact/integration/step_size_controller.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/machine_system.hpp"
#include "vibroimpact/simulation/simulate.hpp"

using namespace vibroimpact;
using namespace vibroimpact::testing;

namespace {

/// A ball without a reset: not a hybrid system.
struct BallWithoutReset {
  static constexpr std::size_t kDimension = 2;
  static constexpr std::size_t kMaxGuards = 1;
  using EventRecord = NoEventRecord;
  void derivative(double, const Vector<2>& x, Vector<2>& dxdt) const { dxdt = {x[1], -9.81}; }
  std::size_t guard_count() const { return 1; }
  bool guard_is_scanned(std::size_t) const { return true; }
  double guard(std::size_t, double, const Vector<2>& x) const { return x[0]; }
  CrossingDirection guard_direction(std::size_t) const { return CrossingDirection::Falling; }
  bool state_is_valid(const Vector<2>&) const { return true; }
};

/// An observer in the old style (on_step returns bool): it cannot say stop from cancel.
struct BoolObserver {
  template <class Dense>
  bool on_step(const Dense&) {
    return true;
  }
  template <class State, class Record>
  void on_event(std::size_t, double, const State&, const State&, const Record&) {}
};

/// Returns `action` on the n-th step it sees (counting from 1), Continue before.
struct ActingObserver {
  long act_on_step = 1;
  ObserverAction action = ObserverAction::Stop;
  long steps = 0, events = 0;
  double last_step_end = 0.0;
  template <class Dense>
  ObserverAction on_step(const Dense& dense) {
    last_step_end = dense.t1();
    return ++steps == act_on_step ? action : ObserverAction::Continue;
  }
  template <class State, class Record>
  void on_event(std::size_t, double, const State&, const State&, const Record&) {
    ++events;
  }
};

/// Stops on the first step cut short by an event (its end before the full step's end).
struct StopOnACutStep {
  long events = 0;
  ObserverAction on_step(const DormandPrinceDense<2>& dense) {
    return dense.t1() < dense.t0 + dense.h ? ObserverAction::Stop : ObserverAction::Continue;
  }
  void on_event(std::size_t, double, const Vector<2>&, const Vector<2>&, const NoEventRecord&) { ++events; }
};

HybridIntegratorOptions<2> ball_options() {
  HybridIntegratorOptions<2> o;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = {1e-12, 1e-12};
  o.max_step = 10.0;  // the flight is a parabola, exact for the method
  return o;
}

}  // namespace

// The contracts hold at compile time: the toy systems, the machine, the steppers and the
// observers satisfy them; a system without a reset and a bool-returning observer do not.
static_assert(HybridSystem<ToyBouncingBall>);
static_assert(HybridSystem<ForcedDampedOscillator>);
static_assert(HybridSystem<GrazingClock>);
static_assert(HybridSystem<MachineSystem<KelvinVoigtContact>>);
static_assert(HybridSystem<MachineSystem<NewtonRestitutionContact>>);
static_assert(!HybridSystem<BallWithoutReset>);
static_assert(HybridStepper<DormandPrince54<2>, 2>);
static_assert(HybridStepper<RungeKutta4<2>, 2>);
static_assert(!HybridStepper<ToyBouncingBall, 2>);
static_assert(HybridObserver<NullObserver, ToyBouncingBall, DormandPrinceDense<2>>);
static_assert(HybridObserver<CountingObserver, MachineSystem<HertzContact>, HermiteDense<kStateSize>>);
static_assert(!HybridObserver<BoolObserver, ToyBouncingBall, DormandPrinceDense<2>>);

// Reference: the bouncing ball's closed form. Dropped from rest at height 1 m it lands at
// t1 = sqrt(2/g) with speed v0 = g t1; it then flies 2 v0 e^n / g for n = 1, 2, ..., so the
// impacts accumulate at t_inf = t1 + 2 v0 e / (g (1 - e)) (Zeno). There the events pile up:
// the run must end with event_pile_up near t_inf, not with step-size underflow.
TEST(HybridIntegrator, BouncingBallZenoEndsAsEventPileUpAtTheAccumulationTime) {
  ToyBouncingBall ball;
  ball.g = 9.81;
  ball.e = 0.8;
  DormandPrince54<2> stepper;
  Vector<2> x{1.0, 0.0};
  CountingObserver observer;
  auto options = ball_options();
  // Events closer than 1e3 min_step count as one instant. Near t_inf the located crossings
  // (1e-10 of a step past the surface) feed the ball as much energy as e takes: the flights
  // settle at ~1.4e-9 s instead of shrinking to 0. A min_step of 1e-9 s puts them inside the
  // same-instant window; the run then ends 1000 such flights (~1.4e-6 s) after t_inf.
  options.min_step = 1e-9;
  const auto result = integrate_hybrid(ball, stepper, 0.0, x, 10.0, options, observer);
  const double t1 = std::sqrt(2.0 / ball.g), v0 = ball.g * t1;
  const double t_inf = t1 + 2.0 * v0 * ball.e / (ball.g * (1.0 - ball.e));
  std::printf("[ measured ] Zeno ball: ended %s at t = %.12f s (t_inf = %.12f s), %ld events\n",
              to_string(result.status), result.t, t_inf, result.counters.events);
  EXPECT_EQ(result.status, RunStatus::EventPileUp);
  EXPECT_STREQ(to_string(result.status), "event_pile_up");
  EXPECT_NEAR(result.t, t_inf, 1e-5);
  EXPECT_GT(result.counters.events, options.max_events_without_progress);
}

// The observer ends a run on purpose (Stop) or at the caller's request (Cancel): two
// statuses, neither mistaken for reaching the end.
TEST(HybridIntegrator, ObserverStopAndCancelAreDistinctStatuses) {
  for (const ObserverAction action : {ObserverAction::Stop, ObserverAction::Cancel}) {
    ForcedDampedOscillator system;
    DormandPrince54<2> stepper;
    Vector<2> x{1.0, 0.0};
    ActingObserver observer{5, action};
    const auto result = integrate_hybrid(system, stepper, 0.0, x, 100.0, uniform_step_options<2>(0.1), observer);
    EXPECT_EQ(result.status, action == ObserverAction::Stop ? RunStatus::StoppedByObserver : RunStatus::Cancelled);
    EXPECT_EQ(result.counters.steps, 5);
    EXPECT_DOUBLE_EQ(result.t, observer.last_step_end);
    EXPECT_NEAR(result.t, 0.5, 1e-12);
    EXPECT_FALSE(ended_as_asked(RunStatus::Cancelled));
  }
}

// A stop on an event step takes effect after the reset: the state handed back is the
// bounced ball (moving up), and the event has been reported.
TEST(HybridIntegrator, ObserverStopOnAnEventStepEndsAfterTheReset) {
  ToyBouncingBall ball;
  DormandPrince54<2> stepper;
  Vector<2> x{1.0, 0.0};
  StopOnACutStep observer;  // stops on the step cut at the first impact
  const auto result = integrate_hybrid(ball, stepper, 0.0, x, 10.0, ball_options(), observer);
  EXPECT_EQ(result.status, RunStatus::StoppedByObserver);
  EXPECT_EQ(observer.events, 1);
  EXPECT_NEAR(result.t, std::sqrt(2.0 / ball.g), 1e-9);
  EXPECT_GT(x[1], 0.0);  // reset applied: v -> -e v
}

// Reference: a parabola, which the Dormand-Prince dense output reproduces exactly. The
// ball dropped from 1 m crosses 0 at sqrt(2/g) inside a 1 s step; a 0.3 s step has none.
TEST(EarliestCrossing, ReturnsTheCrossingOrNothing) {
  ToyBouncingBall ball;
  auto one_step = [&](double h, GuardValues<1>& known) {
    DormandPrince54<2> stepper;
    Vector<2> x{1.0, 0.0}, f, x1, f1, error;
    ball.derivative(0.0, x, f);
    stepper.step(ball, 0.0, x, f, h, x1, f1, error);
    DormandPrinceDense<2> dense;
    stepper.dense(x, f, x1, f1, dense);
    return find_earliest_crossing(ball, dense, x, f, x1, f1, 4, known);
  };
  GuardValues<1> known;
  const std::optional<GuardCrossing> crossing = one_step(1.0, known);
  ASSERT_TRUE(crossing.has_value());
  EXPECT_EQ(crossing->guard, 0u);
  EXPECT_NEAR(crossing->t, std::sqrt(2.0 / ball.g), 1e-10);
  EXPECT_LE(crossing->value, 0.0);  // past the surface (falling guard)
  EXPECT_NEAR(crossing->value, 0.0, 1e-9);
  EXPECT_FALSE(known.valid);  // the step is cut: the end values do not carry over

  GuardValues<1> known_short;
  EXPECT_FALSE(one_step(0.3, known_short).has_value());
  ASSERT_TRUE(known_short.valid);
  EXPECT_NEAR(known_short.value[0], 1.0 - 0.5 * ball.g * 0.09, 1e-12);
}

TEST(EarliestCrossing, RejectsSampleCountsOutOfRange) {
  ToyBouncingBall ball;
  DormandPrinceDense<2> dense;
  dense.h = dense.t_end = 1.0;
  const Vector<2> x{1.0, 0.0}, f{0.0, -9.81};
  GuardValues<1> known;
  EXPECT_THROW(find_earliest_crossing(ball, dense, x, f, x, f, 0, known), std::invalid_argument);
  EXPECT_THROW(find_earliest_crossing(ball, dense, x, f, x, f, kMaxGuardSamples + 1, known), std::invalid_argument);
}

// Hairer & Wanner's PI controller: a fresh controller accepting err = 1 grows by
// 0.9 * 1e-4^0.04; a rejection shrinks by max(0.2, 0.9 err^-0.2); right after a rejection
// an accepted step does not grow, however small its error.
TEST(PiStepSizeController, NamedConstantsAndNoGrowthAfterARejection) {
  PiStepSizeController fresh;
  EXPECT_DOUBLE_EQ(fresh.after_acceptance(1.0, 1.0), 0.9 * std::pow(1e-4, 0.04));
  PiStepSizeController c;
  EXPECT_DOUBLE_EQ(c.after_rejection(1.0, 4.0), 0.9 * std::pow(4.0, -0.2));
  EXPECT_DOUBLE_EQ(c.after_rejection(1.0, 1e9), PiStepSizeController::kMinFactor);
  EXPECT_DOUBLE_EQ(c.after_rejection(1.0, std::nan("")), PiStepSizeController::kMinFactor);
  EXPECT_DOUBLE_EQ(c.after_acceptance(1.0, 1e-12), 1.0);  // would be 5 without the rule
  EXPECT_DOUBLE_EQ(c.after_acceptance(1.0, 1e-12), PiStepSizeController::kMaxFactor);
  EXPECT_DOUBLE_EQ(PiStepSizeController::initial_step(10.0, 1.0), 1e-2);
  EXPECT_DOUBLE_EQ(PiStepSizeController::initial_step(10.0, 1e-3), 1e-3);
}

TEST(HybridIntegratorOptions, OutOfRangeValuesAreRejectedNotClamped) {
  HybridIntegratorOptions<2> ok;
  EXPECT_NO_THROW(ok.validate());
  auto with = [](auto edit) {
    HybridIntegratorOptions<2> o;
    edit(o);
    return o;
  };
  VIBROIMPACT_EXPECT_THROW_WITH(with([](auto& o) { o.guard_samples = 0; }).validate(), std::invalid_argument,
                                "guard_samples: must be in 1..32, got 0");
  VIBROIMPACT_EXPECT_THROW_WITH(with([](auto& o) { o.guard_samples = 33; }).validate(), std::invalid_argument,
                                "guard_samples: must be in 1..32, got 33");
  VIBROIMPACT_EXPECT_THROW_WITH(with([](auto& o) { o.relative_tolerance = 0.0; }).validate(), std::invalid_argument,
                                "relative_tolerance: must be positive");
  VIBROIMPACT_EXPECT_THROW_WITH(with([](auto& o) { o.absolute_tolerance[1] = -1.0; }).validate(), std::invalid_argument,
                                "absolute_tolerance: ", "got -1");
  VIBROIMPACT_EXPECT_THROW_WITH(with([](auto& o) { o.max_step = 0.0; }).validate(), std::invalid_argument,
                                "max_step: must be positive, got 0");
  VIBROIMPACT_EXPECT_THROW_WITH(with([](auto& o) { o.min_step = -1e-3; }).validate(), std::invalid_argument,
                                "min_step: ", "got -0.001");
  VIBROIMPACT_EXPECT_THROW_WITH(with([](auto& o) { o.max_steps = 0; }).validate(), std::invalid_argument,
                                "max_steps: must be positive, got 0");
  VIBROIMPACT_EXPECT_THROW_WITH(with([](auto& o) { o.max_events_without_progress = -1; }).validate(),
                                std::invalid_argument, "max_events_without_progress: ");
  // integrate_hybrid validates before stepping; a fixed-step method needs a step.
  ToyBouncingBall ball;
  Vector<2> x{1.0, 0.0};
  NullObserver observer;
  DormandPrince54<2> dp;
  EXPECT_THROW(integrate_hybrid(ball, dp, 0.0, x, 1.0, with([](auto& o) { o.guard_samples = 0; }), observer),
               std::invalid_argument);
  RungeKutta4<2> rk4;
  VIBROIMPACT_EXPECT_THROW_WITH(integrate_hybrid(ball, rk4, 0.0, x, 1.0, HybridIntegratorOptions<2>{}, observer),
                                std::invalid_argument, "fixed_step: must be positive");
}

TEST(CaseValidation, GuardSamplesOutOfRangeIsRejectedWithTheKey) {
  SolverOptions c;
  for (int bad : {0, -3, SolverOptions::kMaxGuardSamples + 1}) {
    c.guard_samples_per_step = bad;
    const std::string why = "must be in 1..32, got " + std::to_string(bad);
    VIBROIMPACT_EXPECT_THROW_WITH(validate(c), vibroimpact::InvalidCase, std::string_view("solver.guard_samples"),
                                  std::string_view(why));
  }
  for (int good : {1, 4, SolverOptions::kMaxGuardSamples}) {
    c.guard_samples_per_step = good;
    EXPECT_NO_THROW(validate(c));
  }
}

// The status travels unchanged from the integrator to SimulationResult: the stroboscope
// callback's stop is stopped_by_observer, the progress callback's cancel is cancelled, and
// a full run is finished (the strings of summary.json).
TEST(SimulationStatus, ObserverStopAndCancelReachTheResultUnchanged) {
  Case c;  // the paper's machine
  c.duration_s = 2.0;
  SimulateOptions stop;
  stop.output.timeseries = false;
  stop.stroboscope_period_s = c.excitation.period_s();
  int samples = 0;
  stop.on_stroboscope = [&](const MachineState&) { return ++samples < 3; };
  const SimulationResult stopped = simulate(c, stop);
  EXPECT_EQ(stopped.status, RunStatus::StoppedByObserver);
  EXPECT_TRUE(ended_as_asked(stopped.status));
  EXPECT_STREQ(to_string(stopped.status), "stopped_by_observer");
  EXPECT_NEAR(stopped.final_state.t_s, 2.0 * c.excitation.period_s(), c.excitation.period_s());
  EXPECT_EQ(stopped.status_message, "stopped early at the caller's request");

  SimulateOptions cancel;
  cancel.output.timeseries = false;
  cancel.progress = [](double) { return false; };
  const SimulationResult cancelled = simulate(c, cancel);
  EXPECT_EQ(cancelled.status, RunStatus::Cancelled);
  EXPECT_STREQ(to_string(cancelled.status), "cancelled");
  EXPECT_LT(cancelled.final_state.t_s, c.duration_s);

  const SimulationResult full = simulate(c, SimulateOptions{});
  EXPECT_EQ(full.status, RunStatus::Finished);
  EXPECT_STREQ(to_string(full.status), "finished");
  EXPECT_EQ(full.status_message, "reached the end time");
}

// The strings of the statuses that existed before the single enum are unchanged (they are
// in summary.json); the new reasons have their own.
TEST(RunStatus, NamesAreStable) {
  EXPECT_STREQ(to_string(RunStatus::Finished), "finished");
  EXPECT_STREQ(to_string(RunStatus::Diverged), "diverged");
  EXPECT_STREQ(to_string(RunStatus::StepSizeUnderflow), "step_size_underflow");
  EXPECT_STREQ(to_string(RunStatus::MaxStepsExceeded), "max_steps_exceeded");
  EXPECT_STREQ(to_string(RunStatus::Cancelled), "cancelled");
  EXPECT_STREQ(to_string(RunStatus::StoppedByObserver), "stopped_by_observer");
  EXPECT_STREQ(to_string(RunStatus::StoppedByEvent), "stopped_by_event");
  EXPECT_STREQ(to_string(RunStatus::EventPileUp), "event_pile_up");
}
