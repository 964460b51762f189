// SPDX-License-Identifier: MIT
#pragma once
// Locating guard crossings on a step's dense output. A guard g(t, x) crosses when its sign
// changes in the requested direction. Beside sign changes between the sampled points, a
// crossing that begins and ends between two samples (a graze: g rises above zero and falls
// back within one step) is found by maximising g around the sampled extremum, so no
// contact is missed however large the step.
#include <cmath>
#include <cstddef>
#include <optional>

namespace vibroimpact {

enum class CrossingDirection { Rising, Falling, Either };

/// What the integration does after a guard's reset has been applied.
enum class EventResponse { Continue, Stop };

/// True when g passes from a to b in the given direction (a on or before the surface).
inline bool crosses(double a, double b, CrossingDirection d) {
  const bool rising = a <= 0.0 && b > 0.0;
  const bool falling = a >= 0.0 && b < 0.0;
  switch (d) {
    case CrossingDirection::Rising: return rising;
    case CrossingDirection::Falling: return falling;
    case CrossingDirection::Either: return rising || falling;
  }
  return false;
}

/// Root of g on [a, b] with g(a), g(b) of opposite signs, by the Illinois variant of
/// regula falsi (superlinear, never leaves the bracket). Returns the end of the final
/// bracket that lies past the crossing, so the state there is on the new side.
template <class G>
double locate_crossing(G&& g, double a, double ga, double b, double gb, double time_tolerance) {
  int side = 0;
  for (int iteration = 0; iteration < 200 && (b - a) > time_tolerance; ++iteration) {
    double c = (a * gb - b * ga) / (gb - ga);
    // Keep the estimate strictly inside; fall back to bisection when it touches an end.
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    const double gc = g(c);
    if ((gc > 0.0) == (gb > 0.0) && gc != 0.0) {
      b = c;
      gb = gc;
      if (side == -1) ga *= 0.5;
      side = -1;
    } else if (gc == 0.0) {
      // Exactly on the surface: the crossing is complete just past c.
      a = c;
      ga = gc;
      b = std::min(b, c + time_tolerance);
      break;
    } else {
      a = c;
      ga = gc;
      if (side == +1) gb *= 0.5;
      side = +1;
    }
  }
  return b;
}

/// Golden-section search for the maximum of f on [a, b]; returns the abscissa.
template <class F>
double golden_section_maximum(F&& f, double a, double b, double tolerance) {
  constexpr double inv_phi = 0.6180339887498949;
  double x1 = b - inv_phi * (b - a), x2 = a + inv_phi * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 200 && (b - a) > tolerance; ++i) {
    if (f1 < f2) {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + inv_phi * (b - a);
      f2 = f(x2);
    } else {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - inv_phi * (b - a);
      f1 = f(x1);
    }
  }
  return f1 > f2 ? x1 : x2;
}

}  // namespace vibroimpact
