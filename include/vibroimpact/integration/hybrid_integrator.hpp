// SPDX-License-Identifier: MIT
#pragma once
// Event-driven integration of a hybrid (piecewise-smooth) system. Generic: it knows nothing
// of vibroimpact. The system supplies a right-hand side, guard functions with a crossing
// direction, and a reset applied at a located crossing (which may switch the system's mode);
// integration restarts cleanly at every switch, so each step integrates a smooth field.
//
// System concept (N = System::kDimension):
//   void derivative(double t, const Vector<N>& x, Vector<N>& dxdt) const;
//   std::size_t guard_count() const;                        // guards of the current mode
//   double guard(std::size_t i, double t, const Vector<N>& x) const;
//   CrossingDirection guard_direction(std::size_t i) const;
//   bool guard_is_scanned(std::size_t i) const;  // false: checked at step ends only (cheap,
//                                                // for guards that cross at most once a step)
//   static constexpr std::size_t kMaxGuards;
//   EventResponse on_guard(std::size_t i, double t, Vector<N>& x);  // reset, may switch mode
//   bool state_is_valid(const Vector<N>& x) const;          // false = diverged
// Observer concept:
//   bool on_step(const Dense& dense);  // accepted (possibly truncated) step; false = cancel
//   void on_event(std::size_t guard, double t, const Vector<N>& before, const Vector<N>& after);
// No heap allocation happens in the loop (fixed-size arrays only).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "vibroimpact/integration/dormand_prince.hpp"
#include "vibroimpact/integration/event_location.hpp"
#include "vibroimpact/integration/runge_kutta4.hpp"

namespace vibroimpact {

enum class IntegrationStatus { ReachedEnd, StoppedByEvent, Cancelled, Diverged, StepSizeUnderflow,
                               MaxStepsExceeded };

template <std::size_t N>
struct HybridIntegratorOptions {
  double relative_tolerance = 1e-8;
  Vector<N> absolute_tolerance{};     // per component
  double initial_step = 0.0;          // 0: automatic
  double max_step = std::numeric_limits<double>::infinity();
  double fixed_step = 0.0;            // for fixed-step methods (RK4)
  double min_step = 1e-14;
  long max_steps = 100'000'000;
  int guard_samples = 8;              // interior samples of each guard per step
  int max_events_without_progress = 1000;  // Zeno protection
};

struct IntegrationCounters {
  long steps = 0, rejected_steps = 0, rhs_evaluations = 0, events = 0;
};

struct HybridIntegrationResult {
  IntegrationStatus status = IntegrationStatus::ReachedEnd;
  double t = 0.0;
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

}  // namespace detail

/// Guard values at a step's start when known: the previous step's end values, valid while no
/// event has changed the state or the guards in between.
template <std::size_t kMaxGuards>
struct GuardValues {
  bool valid = false;
  std::array<double, kMaxGuards> value{};
};

/// Earliest crossing of any active guard on the dense output of [dense.t0, t1], whose end
/// states and derivatives are (x0, f0) and (x1, f1).
/// Each guard is sampled at `samples` + 1 points (one interpolation per point serves all
/// guards; guards for which System::guard_is_scanned(i) is false are sampled at the ends
/// only), crossings are bracketed, grazes between samples found by maximising around the
/// sampled extremum, and the earliest root refined. `known` holds the guards at t0 when
/// valid, and on return those at t1 (valid only when no guard fired, since the step is then
/// cut and the event's reset changes the state). Returns the guard index or -1.
template <class System, class Dense>
int find_earliest_crossing(const System& system, const Dense& dense, const Vector<System::kDimension>& x0,
                           const Vector<System::kDimension>& f0, const Vector<System::kDimension>& x1,
                           const Vector<System::kDimension>& f1, int samples,
                           GuardValues<System::kMaxGuards>& known, double& t_event, double* g_event = nullptr) {
  constexpr std::size_t N = System::kDimension;
  constexpr std::size_t kMaxGuards = System::kMaxGuards;
  constexpr int kMaxSamples = 32;
  const std::size_t guards = system.guard_count();
  t_event = dense.t1();
  const bool start_known = known.valid;
  known.valid = false;
  if (guards == 0) return -1;
  const int count = std::clamp(samples, 1, kMaxSamples);
  const double t0 = dense.t0, h = dense.t1() - dense.t0;
  std::array<std::array<double, kMaxSamples + 1>, kMaxGuards> value;
  std::array<double, kMaxSamples + 1> time;
  Vector<N> x;
  for (int j = 0; j <= count; ++j) {
    time[j] = j == count ? t0 + h : t0 + h * static_cast<double>(j) / count;
    if (j == 0 && start_known) {
      for (std::size_t i = 0; i < guards; ++i) value[i][0] = known.value[i];
      continue;
    }
    const Vector<N>* at = &x;
    if (j == 0) at = &x0;
    else if (j == count) at = &x1;
    else dense.evaluate(time[j], x);
    for (std::size_t i = 0; i < guards; ++i)
      if (j == 0 || j == count || system.guard_is_scanned(i)) value[i][j] = system.guard(i, time[j], *at);
  }
  for (std::size_t i = 0; i < guards; ++i) known.value[i] = value[i][count];
  // Events are located to 1e-10 of the step (far below the integration error; the state at
  // the event then comes from a full step to it) or to rounding, whichever is larger.
  // Slopes at the step ends (one-sided differences over a tiny fraction of the step) reveal
  // an extremum inside the first or last sample interval, which the samples cannot.
  // The nudged states follow the tangents f0, f1 (exact to second order in the nudge).
  const double nudge = 1e-6 * h;
  std::array<double, kMaxGuards> start_slope_sign{}, end_slope_sign{};
  {
    Vector<N> xa, xb;
    for (std::size_t k = 0; k < N; ++k) {
      xa[k] = x0[k] + nudge * f0[k];
      xb[k] = x1[k] - nudge * f1[k];
    }
    for (std::size_t i = 0; i < guards; ++i) {
      if (!system.guard_is_scanned(i)) continue;
      start_slope_sign[i] = system.guard(i, t0 + nudge, xa) - value[i][0];
      end_slope_sign[i] = value[i][count] - system.guard(i, t0 + h - nudge, xb);
    }
  }
  const double time_tolerance =
      std::max(1e-10 * h, 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t0 + h)));
  int best = -1;
  double best_t = t0 + h;
  for (std::size_t i = 0; i < guards; ++i) {
    const CrossingDirection direction = system.guard_direction(i);
    auto g = [&](double t) {
      Vector<N> y;
      dense.evaluate(t, y);
      return system.guard(i, t, y);
    };
    const bool scanned = system.guard_is_scanned(i);
    const int stride = scanned ? 1 : count;
    bool found = false;
    double a = 0, ga = 0, b = 0, gb = 0;
    // Looks for a graze in [lo, hi]: maximises g (or -g) there and brackets the crossing from
    // lo (value glo) to the extremum when the extremum is past the surface.
    auto search_graze = [&](double lo, double glo, double hi, bool maximise) {
      auto f = [&](double t) { return maximise ? g(t) : -g(t); };
      const double tm = golden_section_maximum(f, lo, hi, 1e-3 * (hi - lo));
      const double gm = g(tm);
      if (crosses(glo, gm, direction)) { found = true; a = lo; ga = glo; b = tm; gb = gm; }
    };
    for (int j = stride; j <= count && !found; j += stride) {
      if (best >= 0 && time[j - stride] > best_t) break;  // later than a crossing already found
      const double prev = value[i][j - stride], cur = value[i][j];
      if (crosses(prev, cur, direction)) {
        found = true; a = time[j - stride]; ga = prev; b = time[j]; gb = cur;
        break;
      }
      // A graze between samples: the sampled values approach zero and recede again.
      if (!scanned || j < 2) continue;
      const double before = value[i][j - 2];
      // Strict extremum only: a guard that is constant (e.g. parked below zero) needs no search.
      if (direction != CrossingDirection::Falling && before < 0.0 && prev < 0.0 && cur < 0.0 &&
          prev > before && prev > cur)
        search_graze(time[j - 2], before, time[j], true);
      if (!found && direction != CrossingDirection::Rising && before > 0.0 && prev > 0.0 && cur > 0.0 &&
          prev < before && prev < cur)
        search_graze(time[j - 2], before, time[j], false);
    }
    // Grazes inside the first or the last sample interval.
    if (!found && scanned) {
      const double g0 = value[i][0], g1 = value[i][1], gn1 = value[i][count - 1], gn = value[i][count];
      const bool rising_ok = direction != CrossingDirection::Falling;
      const bool falling_ok = direction != CrossingDirection::Rising;
      // With at most one extremum per two sample intervals (the assumption of the interior
      // test), an extremum in the first interval that the interior test cannot see shows as:
      // moving toward zero at t0, yet farther from zero at the first sample. Likewise in the
      // last interval: moving away from zero at t1, yet closer to zero at t1 than one sample
      // earlier. (With one interval per step there is no interior test: search whenever the
      // end slope points toward zero.)
      const bool single = count < 2;
      if (rising_ok && g0 < 0.0 && g1 < 0.0 && start_slope_sign[i] > 0.0 && (single || g1 < g0))
        search_graze(t0, g0, time[1], true);
      if (!found && falling_ok && g0 > 0.0 && g1 > 0.0 && start_slope_sign[i] < 0.0 && (single || g1 > g0))
        search_graze(t0, g0, time[1], false);
      if (!found && rising_ok && gn < 0.0 && gn1 < 0.0 && end_slope_sign[i] < 0.0 && (single || gn > gn1))
        search_graze(time[count - 1], gn1, t0 + h, true);
      if (!found && falling_ok && gn > 0.0 && gn1 > 0.0 && end_slope_sign[i] > 0.0 && (single || gn < gn1))
        search_graze(time[count - 1], gn1, t0 + h, false);
    }
    if (!found) continue;
    const double tc = locate_crossing(g, a, ga, b, gb, time_tolerance);
    if (best < 0 || tc < best_t) {
      best_t = tc;
      best = static_cast<int>(i);
      if (g_event) *g_event = g(tc);
    }
  }
  t_event = best_t;
  known.valid = best < 0;
  return best;
}

/// Integrates from (t0, x) to t_end. x is updated in place to the state at the returned time.
template <class Stepper, class System, class Observer>
HybridIntegrationResult integrate_hybrid(System& system, Stepper& stepper, double t0,
                                         Vector<System::kDimension>& x, double t_end,
                                         const HybridIntegratorOptions<System::kDimension>& options,
                                         Observer& observer) {
  constexpr std::size_t N = System::kDimension;
  using Dense = typename Stepper::Dense;
  HybridIntegrationResult result;
  detail::CountingSystem<System> counted{system};
  double t = t0;
  Vector<N> f, x_new, f_new, error;
  Dense dense;
  counted.derivative(t, x, f);

  const double span = t_end - t0;
  double h;
  if constexpr (Stepper::kAdaptive) {
    h = options.initial_step > 0.0 ? options.initial_step
                                   : std::min(options.max_step, 1e-3 * std::max(span, 1e-12));
  } else {
    h = options.fixed_step;
  }
  double log_previous_error = std::log(1e-4);
  GuardValues<System::kMaxGuards> guards_at_start;
  bool just_rejected = false;
  int events_without_progress = 0;
  double last_event_t = -std::numeric_limits<double>::infinity();

  while (t < t_end) {
    if (result.counters.steps + result.counters.rejected_steps >= options.max_steps) {
      result.status = IntegrationStatus::MaxStepsExceeded;
      break;
    }
    double h_try = std::min(h, options.max_step);
    bool last = false;
    if (t + h_try >= t_end || t + 1.01 * h_try >= t_end) { h_try = t_end - t; last = true; }

    stepper.step(counted, t, x, f, h_try, x_new, f_new, error);
    if constexpr (Stepper::kAdaptive) {
      const double err = detail::error_norm(error, x, x_new, options.relative_tolerance,
                                            options.absolute_tolerance);
      if (!(err <= 1.0)) {
        ++result.counters.rejected_steps;
        const double factor = std::isfinite(err) ? std::max(0.2, 0.9 * std::pow(err, -0.2)) : 0.2;
        h = h_try * factor;
        just_rejected = true;
        if (h < options.min_step) {
          result.status = IntegrationStatus::StepSizeUnderflow;
          break;
        }
        continue;
      }
      // PI step-size control (Hairer & Wanner's dopri5, beta = 0.04): smoother step
      // sequences and fewer rejections than the plain controller.
      const double log_e = std::log(std::max(err, 1e-10));
      const double factor = std::clamp(0.9 * std::exp(-0.17 * log_e + 0.04 * log_previous_error), 0.2, 5.0);
      log_previous_error = std::max(log_e, std::log(1e-4));
      // No growth right after a rejection (Hairer & Wanner): the step that just failed is
      // the evidence, and growing again invites the next rejection.
      h = h_try * (just_rejected ? std::min(factor, 1.0) : factor);
      just_rejected = false;
    }
    ++result.counters.steps;
    stepper.dense(x, f, x_new, f_new, dense);

    double t_event = 0.0;
    double g_event = 0.0;
    const int guard =
        find_earliest_crossing(system, dense, x, f, x_new, f_new, options.guard_samples, guards_at_start, t_event, &g_event);
    if (guard < 0) {
      if (!system.state_is_valid(x_new)) {
        t = dense.t1(); x = x_new;
        result.status = IntegrationStatus::Diverged;
        break;
      }
      if (!observer.on_step(dense)) { t = dense.t1(); x = x_new; result.status = IntegrationStatus::Cancelled; break; }
      t = last ? t_end : dense.t1();
      x = x_new;
      f = f_new;
      continue;
    }

    // Truncate the step at the crossing, report it, apply the reset and restart there.
    // The state at the crossing comes from a full step to it (the method's own order), not
    // from the lower-order interpolant: events then cost no accuracy.
    Vector<N> before, f_event, error_event;
    if (t_event > t) {
      stepper.step(counted, t, x, f, t_event - t, before, f_event, error_event);
      // The full step and the interpolant differ by the local error: if that puts the fired
      // guard back on its old side, take the interpolant's state, which is past the crossing
      // by construction. Otherwise a guard of the new mode that starts on the same surface
      // (e.g. the contact force after a release) would begin on the wrong side and miss
      // its own crossing.
      const double g_step = system.guard(static_cast<std::size_t>(guard), t_event, before);
      if (g_step == 0.0 || (g_step > 0.0) != (g_event > 0.0)) dense.evaluate(t_event, before);
    } else {
      before = x;
    }
    Dense truncated = dense;
    truncated.truncate(t_event);
    // A cancel requested by the observer on this step takes effect after the reset, so the
    // state handed back is consistent with the mode (a run resumed from it misses nothing).
    const bool keep_going = observer.on_step(truncated);
    Vector<N> after = before;
    const EventResponse response = system.on_guard(static_cast<std::size_t>(guard), t_event, after);
    ++result.counters.events;
    observer.on_event(static_cast<std::size_t>(guard), t_event, before, after);
    t = t_event;
    x = after;
    if (t - last_event_t <= 1e3 * options.min_step * std::max(1.0, std::abs(t))) {
      if (++events_without_progress > options.max_events_without_progress) {
        result.status = IntegrationStatus::StepSizeUnderflow;  // Zeno: events pile up at one instant
        break;
      }
    } else {
      events_without_progress = 0;
    }
    last_event_t = t;
    if (!keep_going) { result.status = IntegrationStatus::Cancelled; break; }
    if (response == EventResponse::Stop) { result.status = IntegrationStatus::StoppedByEvent; break; }
    counted.derivative(t, x, f);
    if constexpr (!Stepper::kAdaptive) {
      // keep the fixed grid: the next step ends on the next grid point
    }
  }
  result.t = t;
  result.counters.rhs_evaluations = counted.evaluations;
  return result;
}

}  // namespace vibroimpact
