// SPDX-License-Identifier: MIT
#pragma once
// sin(2 pi u) and cos(2 pi u) of a phase u given in turns, with the whole turns removed
// exactly first:
//   r = u - round(u) in [-1/2, 1/2]        (exact in floating point),
//   q = round(4 r) in {-2, ..., 2}          (the quadrant),
//   x = 2 pi (r - q/4) in [-pi/4, pi/4]     (r - q/4 exact; one rounding in the product),
//   sin(2 pi u) = sin(x + q pi/2), cos(2 pi u) = cos(x + q pi/2),
// with sin x and cos x on [-pi/4, pi/4] by the minimax polynomials of Cephes (S. L. Moshier,
// sin.c: relative error below 2.2e-16 there). Rounding to an integer adds and subtracts
// 1.5 * 2^52 (round-half-even in the default rounding mode, |u| < 2^51), so there is no
// library call; larger |u| (never a machine's phase) goes through std::nearbyint.
// Why: the excitation's phase in turns, f t, carries the same rounding as 2 pi f t (one
// product), but glibc's sin of up to 12 000 rad (a 120 s run) spends more on the argument
// reduction and on saving the rounding mode than on the polynomial. Within 4.5e-16 of the C
// library's sin of the reduced angle (tests/sin_of_turns_test.cpp). Used by every method
// through Excitation (model/excitation.hpp) and by the exact flight's steps
// (simulation/exact_flight.hpp).
#include <cmath>
#include <numbers>

namespace vibroimpact {

namespace detail {
constexpr double kRoundingShift = 6755399441055744.0;  // 1.5 * 2^52: (x + it) - it rounds x
/// Reduces u to x in [-pi/4, pi/4] and its quadrant q in {-2, ..., 2} (file comment).
inline double reduce_turns(double turns, double& quadrant) {
  // Whole turns: by the shift below 2^51 turns (NaN fails the test and passes through).
  const double whole = std::abs(turns) < 2251799813685248.0 ? (turns + kRoundingShift) - kRoundingShift
                                                            : std::nearbyint(turns);
  const double r = turns - whole;                           // [-1/2, 1/2]
  quadrant = (4.0 * r + kRoundingShift) - kRoundingShift;   // |4 r| <= 2
  return 2.0 * std::numbers::pi * (r - 0.25 * quadrant);
}
/// sin x for |x| <= pi/4, z = x^2 (Cephes sin.c, sincof).
inline double sin_kernel(double x, double z) {
  return x + x * z *
                 (-1.66666666666666307295e-1 +
                  z * (8.33333333332211858878e-3 +
                       z * (-1.98412698295895385996e-4 +
                            z * (2.75573136213857245213e-6 +
                                 z * (-2.50507477628578072866e-8 + z * 1.58962301576546568060e-10)))));
}
/// cos x for |x| <= pi/4, z = x^2 (Cephes sin.c, coscof).
inline double cos_kernel(double z) {
  return 1.0 - 0.5 * z +
         z * z *
             (4.16666666666665929218e-2 +
              z * (-1.38888888888730564116e-3 +
                   z * (2.48015872888517045348e-5 +
                        z * (-2.75573141792967388112e-7 +
                             z * (2.08757008419747316778e-9 + z * -1.13585365213876817300e-11)))));
}
}  // namespace detail

/// sin(2 pi u), u in turns.
inline double sin_of_turns(double turns) {
  double q;
  const double x = detail::reduce_turns(turns, q);
  const double z = x * x;
  if (q == 1.0) return detail::cos_kernel(z);
  if (q == -1.0) return -detail::cos_kernel(z);
  const double s = detail::sin_kernel(x, z);
  return q == 0.0 ? s : -s;
}

/// cos(2 pi u), u in turns.
inline double cos_of_turns(double turns) {
  double q;
  const double x = detail::reduce_turns(turns, q);
  const double z = x * x;
  if (q == 1.0) return -detail::sin_kernel(x, z);
  if (q == -1.0) return detail::sin_kernel(x, z);
  const double c = detail::cos_kernel(z);
  return q == 0.0 ? c : -c;
}

namespace detail {
/// sin and cos of 2 pi u from the reduced x = 2 pi (u - q/4) and the quadrant q.
inline void sincos_of_quadrant(double x, double q, double& sin_out, double& cos_out) {
  const double z = x * x;
  const double s = detail::sin_kernel(x, z), c = detail::cos_kernel(z);
  if (q == 0.0) {
    sin_out = s;
    cos_out = c;
  } else if (q == 1.0) {
    sin_out = c;
    cos_out = -s;
  } else if (q == -1.0) {
    sin_out = -c;
    cos_out = s;
  } else {
    sin_out = -s;
    cos_out = -c;
  }
}
}  // namespace detail

/// sin(2 pi u) and cos(2 pi u) together, u in turns.
inline void sincos_of_turns(double turns, double& sin_out, double& cos_out) {
  double q;
  const double x = detail::reduce_turns(turns, q);
  detail::sincos_of_quadrant(x, q, sin_out, cos_out);
}

}  // namespace vibroimpact
