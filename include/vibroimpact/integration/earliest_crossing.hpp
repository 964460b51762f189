// SPDX-License-Identifier: MIT
#pragma once
// The earliest guard crossing on one step's dense output: the event search of the hybrid
// integrator. Each active guard is sampled on the step, crossings are bracketed (sign changes
// between samples, and grazes that begin and end between two samples, found by maximising
// the guard around a sampled extremum), and the earliest root is refined.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <stdexcept>

#include "vibroimpact/integration/dormand_prince.hpp"
#include "vibroimpact/integration/event_location.hpp"

namespace vibroimpact {

/// Most interior samples of each guard per step (HybridIntegratorOptions::guard_samples).
inline constexpr int kMaxGuardSamples = 32;

/// A located guard crossing: which guard, when, and the guard's value there (on the new
/// side of the surface, a rounding error away from 0).
struct GuardCrossing {
  std::size_t guard = 0;
  double t = 0.0;      // crossing time, s (the end of the final bracket past the crossing)
  double value = 0.0;  // guard value at t on the dense output
};

/// Guard values at a step's start when known: the previous step's end values, valid while no
/// event has changed the state or the guards in between.
template <std::size_t kMaxGuards>
struct GuardValues {
  bool valid = false;
  std::array<double, kMaxGuards> value{};
};

namespace detail {

/// The guards sampled on one step: times[j], values[i][j] for j = 0..count, and the signs of
/// the guards' slopes at the step's ends (scanned guards only).
template <std::size_t kMaxGuards>
struct GuardSamples {
  int count = 0;
  // Only the first count + 1 entries are written and read: not zeroed (once per step).
  std::array<double, kMaxGuardSamples + 1> time;
  std::array<std::array<double, kMaxGuardSamples + 1>, kMaxGuards> value;
  std::array<double, kMaxGuards> start_slope_sign{}, end_slope_sign{};
};

/// Samples every guard at count + 1 points of the step (one interpolation per point serves
/// all guards; guards not scanned are sampled at the ends only; the start values come from
/// `known` when valid), and the end slopes from one-sided differences over a tiny fraction
/// of the step along the tangents f0, f1 (exact to second order in the nudge): they reveal
/// an extremum inside the first or last sample interval, which the samples cannot.
template <class System, class Dense>
void sample_guards(const System& system, const Dense& dense, const Vector<System::kDimension>& x0,
                   const Vector<System::kDimension>& f0, const Vector<System::kDimension>& x1,
                   const Vector<System::kDimension>& f1, bool start_known, const GuardValues<System::kMaxGuards>& known,
                   GuardSamples<System::kMaxGuards>& s) {
  constexpr std::size_t N = System::kDimension;
  const std::size_t guards = system.guard_count();
  const int count = s.count;
  const double t0 = dense.t0, h = dense.t1() - dense.t0;
  Vector<N> x;
  for (int j = 0; j <= count; ++j) {
    s.time[j] = j == count ? t0 + h : t0 + h * static_cast<double>(j) / count;
    if (j == 0 && start_known) {
      for (std::size_t i = 0; i < guards; ++i) s.value[i][0] = known.value[i];
      continue;
    }
    const Vector<N>* at = &x;
    if (j == 0) at = &x0;
    else if (j == count) at = &x1;
    else dense.evaluate(s.time[j], x);
    for (std::size_t i = 0; i < guards; ++i)
      if (j == 0 || j == count || system.guard_is_scanned(i)) s.value[i][j] = system.guard(i, s.time[j], *at);
  }
  const double nudge = 1e-6 * h;
  Vector<N> xa, xb;
  for (std::size_t k = 0; k < N; ++k) {
    xa[k] = x0[k] + nudge * f0[k];
    xb[k] = x1[k] - nudge * f1[k];
  }
  for (std::size_t i = 0; i < guards; ++i) {
    if (!system.guard_is_scanned(i)) continue;
    s.start_slope_sign[i] = system.guard(i, t0 + nudge, xa) - s.value[i][0];
    s.end_slope_sign[i] = s.value[i][count] - system.guard(i, t0 + h - nudge, xb);
  }
}

/// A bracket [a, b] of one guard's crossing with its values ga, gb.
struct CrossingBracket {
  double a = 0.0, ga = 0.0, b = 0.0, gb = 0.0;
};

/// Brackets the first crossing of guard i in the step from its samples, or nothing. A search
/// stops at samples later than `later_than` (a crossing of another guard already found).
/// g(t) evaluates the guard on the dense output.
template <class G, std::size_t kMaxGuards>
std::optional<CrossingBracket> bracket_crossing(G&& g, const GuardSamples<kMaxGuards>& s, std::size_t i,
                                                CrossingDirection direction, bool scanned, double later_than) {
  const int count = s.count;
  const auto& value = s.value[i];
  const auto& time = s.time;
  const int stride = scanned ? 1 : count;
  std::optional<CrossingBracket> found;
  // Looks for a graze in [lo, hi]: maximises g (or -g) there and brackets the crossing from
  // lo (value glo) to the extremum when the extremum is past the surface.
  auto search_graze = [&](double lo, double glo, double hi, bool maximise) {
    auto f = [&](double t) { return maximise ? g(t) : -g(t); };
    const double tm = golden_section_maximum(f, lo, hi, 1e-3 * (hi - lo));
    const double gm = g(tm);
    if (crosses(glo, gm, direction)) found = CrossingBracket{lo, glo, tm, gm};
  };
  for (int j = stride; j <= count && !found; j += stride) {
    if (time[j - stride] > later_than) break;
    const double prev = value[j - stride], cur = value[j];
    if (crosses(prev, cur, direction)) return CrossingBracket{time[j - stride], prev, time[j], cur};
    // A graze between samples: the sampled values approach zero and recede again.
    if (!scanned || j < 2) continue;
    const double before = value[j - 2];
    // Strict extremum only: a guard that is constant (e.g. parked below zero) needs no search.
    if (direction != CrossingDirection::Falling && before < 0.0 && prev < 0.0 && cur < 0.0 && prev > before &&
        prev > cur)
      search_graze(time[j - 2], before, time[j], true);
    if (!found && direction != CrossingDirection::Rising && before > 0.0 && prev > 0.0 && cur > 0.0 && prev < before &&
        prev < cur)
      search_graze(time[j - 2], before, time[j], false);
  }
  if (found || !scanned) return found;
  // Grazes inside the first or the last sample interval. With at most one extremum per two
  // sample intervals (the assumption of the interior test), an extremum in the first
  // interval that the interior test cannot see shows as: moving toward zero at t0, yet
  // farther from zero at the first sample. Likewise in the last interval: moving away from
  // zero at t1, yet closer to zero at t1 than one sample earlier. (With one interval per
  // step there is no interior test: search whenever the end slope points toward zero.)
  const double g0 = value[0], g1 = value[1], gn1 = value[count - 1], gn = value[count];
  const double t0 = time[0], t1 = time[count];
  const bool rising_ok = direction != CrossingDirection::Falling;
  const bool falling_ok = direction != CrossingDirection::Rising;
  const bool single = count < 2;
  const double start_slope = s.start_slope_sign[i], end_slope = s.end_slope_sign[i];
  if (rising_ok && g0 < 0.0 && g1 < 0.0 && start_slope > 0.0 && (single || g1 < g0))
    search_graze(t0, g0, time[1], true);
  if (!found && falling_ok && g0 > 0.0 && g1 > 0.0 && start_slope < 0.0 && (single || g1 > g0))
    search_graze(t0, g0, time[1], false);
  if (!found && rising_ok && gn < 0.0 && gn1 < 0.0 && end_slope < 0.0 && (single || gn > gn1))
    search_graze(time[count - 1], gn1, t1, true);
  if (!found && falling_ok && gn > 0.0 && gn1 > 0.0 && end_slope > 0.0 && (single || gn < gn1))
    search_graze(time[count - 1], gn1, t1, false);
  return found;
}

}  // namespace detail

/// Earliest crossing of any active guard on the dense output of [dense.t0, dense.t1()],
/// whose end states and derivatives are (x0, f0) and (x1, f1); nothing when no guard crosses.
/// Each guard is sampled at `samples` + 1 points (precondition: 1 <= samples <=
/// kMaxGuardSamples, else std::invalid_argument), crossings and grazes are bracketed
/// (detail::bracket_crossing) and the earliest root refined by locate_crossing to 1e-10 of
/// the step (far below the integration error; the state at the event then comes from a full
/// step to it) or to rounding, whichever is larger. `known` holds the guards at t0 when
/// valid, and on return those at t1 (valid only when no guard fired, since the step is then
/// cut and the event's reset changes the state).
template <class System, class Dense>
std::optional<GuardCrossing> find_earliest_crossing(const System& system, const Dense& dense,
                                                    const Vector<System::kDimension>& x0,
                                                    const Vector<System::kDimension>& f0,
                                                    const Vector<System::kDimension>& x1,
                                                    const Vector<System::kDimension>& f1, int samples,
                                                    GuardValues<System::kMaxGuards>& known) {
  constexpr std::size_t N = System::kDimension;
  if (samples < 1 || samples > kMaxGuardSamples)
    throw std::invalid_argument("find_earliest_crossing: samples must be in 1..32");
  const std::size_t guards = system.guard_count();
  const bool start_known = known.valid;
  known.valid = false;
  if (guards == 0) return std::nullopt;
  detail::GuardSamples<System::kMaxGuards> s;
  s.count = samples;
  detail::sample_guards(system, dense, x0, f0, x1, f1, start_known, known, s);
  for (std::size_t i = 0; i < guards; ++i) known.value[i] = s.value[i][samples];
  const double t0 = dense.t0, h = dense.t1() - dense.t0;
  const double time_tolerance =
      std::max(1e-10 * h, 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t0 + h)));
  std::optional<GuardCrossing> best;
  for (std::size_t i = 0; i < guards; ++i) {
    auto g = [&](double t) {
      Vector<N> y;
      dense.evaluate(t, y);
      return system.guard(i, t, y);
    };
    const double later_than = best ? best->t : std::numeric_limits<double>::infinity();
    const std::optional<detail::CrossingBracket> bracket =
        detail::bracket_crossing(g, s, i, system.guard_direction(i), system.guard_is_scanned(i), later_than);
    if (!bracket) continue;
    const double tc = locate_crossing(g, bracket->a, bracket->ga, bracket->b, bracket->gb, time_tolerance);
    if (!best || tc < best->t) best = GuardCrossing{i, tc, g(tc)};
  }
  known.valid = !best;
  return best;
}

}  // namespace vibroimpact
