// SPDX-License-Identifier: MIT
#pragma once
// Event-driven integration of a hybrid (piecewise-smooth) system. Generic: it knows nothing
// of vibroimpact. The system supplies a right-hand side, guard functions with a crossing
// direction, and a reset applied at a located crossing (which may switch the system's mode);
// integration restarts cleanly at every switch, so each step integrates a smooth field.
// The contracts of the system, the stepper and the observer are the concepts HybridSystem,
// HybridStepper and HybridObserver (hybrid_concepts.hpp). A run ends with one RunStatus
// (run_status.hpp). No heap allocation happens in the loop (fixed-size arrays only).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "vibroimpact/integration/dormand_prince.hpp"
#include "vibroimpact/integration/dormand_prince_853.hpp"
#include "vibroimpact/integration/earliest_crossing.hpp"
#include "vibroimpact/integration/event_location.hpp"
#include "vibroimpact/integration/finite_difference_jacobian.hpp"
#include "vibroimpact/integration/hybrid_concepts.hpp"
#include "vibroimpact/integration/run_status.hpp"
#include "vibroimpact/integration/runge_kutta4.hpp"
#include "vibroimpact/integration/step_size_controller.hpp"

namespace vibroimpact {

namespace detail {
/// A number as written in an option's error message.
inline std::string option_value_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}
}  // namespace detail

/// Options of integrate_hybrid(). validate() checks each field's range; nothing is clamped.
template <std::size_t N>
struct HybridIntegratorOptions {
  double relative_tolerance = 1e-8;                           // 1, > 0
  Vector<N> absolute_tolerance{};                             // per component, in the component's unit, >= 0
  double initial_step = 0.0;                                  // s (time unit of the system); 0: automatic
  double max_step = std::numeric_limits<double>::infinity();  // s, > 0
  double fixed_step = 0.0;                                    // s, for fixed-step methods (RK4), > 0 there
  double min_step = 1e-14;                                    // s; a rejected step below it ends the run (underflow)
  long max_steps = 100'000'000;                               // step budget, accepted + rejected, > 0
  int guard_samples = 8;                   // interior samples of each guard per step, 1..kMaxGuardSamples
  int max_events_without_progress = 1000;  // Zeno protection: events at one instant, >= 0

  /// Throws std::invalid_argument "FIELD: must be ..., got VALUE" for the first field out
  /// of range.
  void validate() const {
    auto fail = [](const char* field, const std::string& why) {
      throw std::invalid_argument(std::string(field) + ": " + why);
    };
    using detail::option_value_text;
    if (!(relative_tolerance > 0.0) || !std::isfinite(relative_tolerance))
      fail("relative_tolerance", "must be positive and finite, got " + option_value_text(relative_tolerance));
    for (double a : absolute_tolerance)
      if (!(a >= 0.0) || !std::isfinite(a))
        fail("absolute_tolerance", "must be finite and not negative, got " + option_value_text(a));
    if (!(initial_step >= 0.0) || !std::isfinite(initial_step))
      fail("initial_step", "must be finite and not negative, got " + option_value_text(initial_step));
    if (!(max_step > 0.0)) fail("max_step", "must be positive, got " + option_value_text(max_step));
    if (!(fixed_step >= 0.0) || !std::isfinite(fixed_step))
      fail("fixed_step", "must be finite and not negative, got " + option_value_text(fixed_step));
    if (!(min_step >= 0.0) || !std::isfinite(min_step))
      fail("min_step", "must be finite and not negative, got " + option_value_text(min_step));
    if (max_steps <= 0) fail("max_steps", "must be positive, got " + std::to_string(max_steps));
    if (guard_samples < 1 || guard_samples > kMaxGuardSamples)
      fail("guard_samples",
           "must be in 1.." + std::to_string(kMaxGuardSamples) + ", got " + std::to_string(guard_samples));
    if (max_events_without_progress < 0)
      fail("max_events_without_progress", "must not be negative, got " + std::to_string(max_events_without_progress));
  }
};

struct IntegrationCounters {
  long steps = 0, rejected_steps = 0, rhs_evaluations = 0, events = 0;
};

/// How a run of integrate_hybrid() ended: why, when, and what it cost.
struct HybridIntegrationResult {
  RunStatus status = RunStatus::Finished;
  double t = 0.0;  // time reached (the state's time)
  IntegrationCounters counters;
};

namespace detail {

/// Counts right-hand-side evaluations without touching the system.
template <class System>
struct CountingSystem {
  static constexpr std::size_t N = System::kDimension;
  const System& system;
  mutable long evaluations = 0;
  void derivative(double t, const Vector<N>& x, Vector<N>& dxdt) const {
    ++evaluations;
    system.derivative(t, x, dxdt);
  }
  /// The system's own Jacobian, when it has one (linearly implicit steppers use it).
  void jacobian(double t, const Vector<N>& x, Eigen::Matrix<double, static_cast<int>(N), static_cast<int>(N)>& j,
                Vector<N>& ft) const requires AnalyticJacobian<System, N> {
    system.jacobian(t, x, j, ft);
  }
};

template <std::size_t N>
double error_norm(const Vector<N>& error, const Vector<N>& x0, const Vector<N>& x1, double rtol,
                  const Vector<N>& atol) {
  double sum = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    const double scale = atol[i] + rtol * std::max(std::abs(x0[i]), std::abs(x1[i]));
    const double r = error[i] / scale;
    sum += r * r;
  }
  return std::sqrt(sum / static_cast<double>(N));
}

/// The step's scaled error: the stepper's own norm when it has one (dop853 combines two
/// estimates), else the RMS norm of the error vector.
template <class Stepper, std::size_t N>
double scaled_error(const Stepper& stepper, const Vector<N>& error, const Vector<N>& x0, const Vector<N>& x1,
                    const HybridIntegratorOptions<N>& o) {
  if constexpr (requires { stepper.scaled_error_norm(error, x0, x1, o.relative_tolerance, o.absolute_tolerance); })
    return stepper.scaled_error_norm(error, x0, x1, o.relative_tolerance, o.absolute_tolerance);
  else return error_norm(error, x0, x1, o.relative_tolerance, o.absolute_tolerance);
}

/// The step-size controller for a stepper: its own exponents when it declares them (an
/// error estimate of order other than 4), else dopri5's.
template <class Stepper>
PiStepSizeController step_size_controller() {
  if constexpr (requires { Stepper::kStepErrorExponent; Stepper::kStepRejectionExponent; })
    return PiStepSizeController(Stepper::kStepErrorExponent, Stepper::kStepRejectionExponent);
  else return PiStepSizeController();
}

}  // namespace detail

namespace detail {

/// Zeno protection: counts events that come without time advancing (closer together than
/// kSameInstantFactor times the larger of the minimum step and the time's rounding unit,
/// relative to max(1, |t|); the rounding floor keeps the watch alive when min_step is 0).
class EventPileUpWatch {
 public:
  static constexpr double kSameInstantFactor = 1e3;

  /// Notes an event at t; true when more than `limit` events came in a row at one instant.
  bool piles_up(double t, double min_step, int limit) {
    const double resolution = std::max(min_step, std::numeric_limits<double>::epsilon());
    if (t - last_event_t_ <= kSameInstantFactor * resolution * std::max(1.0, std::abs(t))) {
      if (++events_at_one_instant_ > limit) return true;
    } else {
      events_at_one_instant_ = 0;
    }
    last_event_t_ = t;
    return false;
  }

 private:
  int events_at_one_instant_ = 0;
  double last_event_t_ = -std::numeric_limits<double>::infinity();
};

/// The run's end for an observer's request other than Continue.
constexpr RunStatus observer_end(ObserverAction action) {
  return action == ObserverAction::Cancel ? RunStatus::Cancelled : RunStatus::StoppedByObserver;
}

/// The event part of a step cut at `crossing`: the state at the crossing from a full step
/// of the method to it (the method's own order, not the lower-order interpolant: events then
/// cost no accuracy), the truncated step shown to the observer, the system's reset, the
/// event shown to the observer, and the restart. Updates (t, x, f) to the state after the
/// reset; returns the run's end if it ends here.
template <class System, class Stepper, class Counted, class Observer>
std::optional<RunStatus> take_event(System& system, Stepper& stepper, Counted& counted, const GuardCrossing& crossing,
                                    const typename Stepper::Dense& dense, double& t, Vector<System::kDimension>& x,
                                    Vector<System::kDimension>& f,
                                    const HybridIntegratorOptions<System::kDimension>& options, Observer& observer,
                                    EventPileUpWatch& pile_up, IntegrationCounters& counters) {
  constexpr std::size_t N = System::kDimension;
  Vector<N> before, f_event, error_event;
  if (crossing.t > t) {
    stepper.step(counted, t, x, f, crossing.t - t, before, f_event, error_event);
    // The full step and the interpolant differ by the local error: if that puts the fired
    // guard back on its old side, take the interpolant's state, which is past the crossing
    // by construction. Otherwise a guard of the new mode that starts on the same surface
    // (e.g. the contact force after a release) would begin on the wrong side and miss
    // its own crossing.
    const double g_step = system.guard(crossing.guard, crossing.t, before);
    if (g_step == 0.0 || (g_step > 0.0) != (crossing.value > 0.0)) dense.evaluate(crossing.t, before);
  } else {
    before = x;
  }
  typename Stepper::Dense truncated = dense;
  truncated.truncate(crossing.t);
  // A stop requested by the observer on this step takes effect after the reset, so the
  // state handed back is consistent with the mode (a run resumed from it misses nothing).
  const ObserverAction action = observer.on_step(truncated);
  Vector<N> after = before;
  typename System::EventRecord record{};
  const EventResponse response = system.on_guard(crossing.guard, crossing.t, after, record);
  ++counters.events;
  observer.on_event(crossing.guard, crossing.t, before, after, record);
  t = crossing.t;
  x = after;
  if (pile_up.piles_up(t, options.min_step, options.max_events_without_progress)) return RunStatus::EventPileUp;
  if (action != ObserverAction::Continue) return observer_end(action);
  if (response == EventResponse::Stop) return RunStatus::StoppedByEvent;
  counted.derivative(t, x, f);
  return std::nullopt;
}

}  // namespace detail

/// Integrates from (t0, x) to t_end. x is updated in place to the state at the returned
/// time. Throws std::invalid_argument when the options are out of range (validate(), and a
/// positive fixed_step for a fixed-step method); never on numerical trouble, which ends the
/// run with a status.
template <class Stepper, HybridSystem System, class Observer>
requires HybridStepper<Stepper, System::kDimension> && HybridObserver<Observer, System, typename Stepper::Dense>
    HybridIntegrationResult integrate_hybrid(System& system, Stepper& stepper, double t0, Vector<System::kDimension>& x,
                                             double t_end, const HybridIntegratorOptions<System::kDimension>& options,
                                             Observer& observer) {
  constexpr std::size_t N = System::kDimension;
  // A step that would leave less than this fraction of itself before t_end is stretched to
  // end there (no sliver of a last step).
  constexpr double kLastStepStretch = 1.01;
  options.validate();
  if constexpr (!Stepper::kAdaptive) {
    if (!(options.fixed_step > 0.0))
      throw std::invalid_argument("fixed_step: must be positive for a fixed-step method, got " +
                                  detail::option_value_text(options.fixed_step));
  }
  using Dense = typename Stepper::Dense;
  HybridIntegrationResult result;
  detail::CountingSystem<System> counted{system};
  double t = t0;
  Vector<N> f, x_new, f_new, error;
  Dense dense;
  counted.derivative(t, x, f);

  double h;
  if constexpr (Stepper::kAdaptive) {
    h = options.initial_step > 0.0 ? options.initial_step
                                   : PiStepSizeController::initial_step(t_end - t0, options.max_step);
  } else {
    h = options.fixed_step;  // the next step ends on the next grid point
  }
  PiStepSizeController controller = detail::step_size_controller<Stepper>();
  GuardValues<System::kMaxGuards> guards_at_start;
  detail::EventPileUpWatch pile_up;

  while (t < t_end) {
    if (result.counters.steps + result.counters.rejected_steps >= options.max_steps) {
      result.status = RunStatus::MaxStepsExceeded;
      break;
    }
    double h_try = std::min(h, options.max_step);
    bool last = false;
    if (t + h_try >= t_end || t + kLastStepStretch * h_try >= t_end) {
      h_try = t_end - t;
      last = true;
    }

    stepper.step(counted, t, x, f, h_try, x_new, f_new, error);
    if constexpr (Stepper::kAdaptive) {
      const double err = detail::scaled_error(stepper, error, x, x_new, options);
      if (!(err <= 1.0)) {
        ++result.counters.rejected_steps;
        h = controller.after_rejection(h_try, err);
        if (h < options.min_step) {
          result.status = RunStatus::StepSizeUnderflow;
          break;
        }
        continue;
      }
      h = controller.after_acceptance(h_try, err);
    }
    ++result.counters.steps;
    if constexpr (requires { stepper.complete_dense(counted); }) stepper.complete_dense(counted);
    stepper.dense(x, f, x_new, f_new, dense);

    const std::optional<GuardCrossing> crossing =
        find_earliest_crossing(system, dense, x, f, x_new, f_new, options.guard_samples, guards_at_start);
    if (crossing) {
      // Truncate the step at the crossing, report it, apply the reset and restart there.
      if (const auto end = detail::take_event(system, stepper, counted, *crossing, dense, t, x, f, options, observer,
                                              pile_up, result.counters)) {
        result.status = *end;
        break;
      }
      continue;
    }
    if (!system.state_is_valid(x_new)) {
      t = dense.t1();
      x = x_new;
      result.status = RunStatus::Diverged;
      break;
    }
    if (const ObserverAction action = observer.on_step(dense); action != ObserverAction::Continue) {
      t = dense.t1();
      x = x_new;
      result.status = detail::observer_end(action);
      break;
    }
    t = last ? t_end : dense.t1();
    x = x_new;
    f = f_new;
  }
  result.t = t;
  result.counters.rhs_evaluations = counted.evaluations;
  return result;
}
}  // namespace vibroimpact
