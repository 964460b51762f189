// SPDX-License-Identifier: MIT
#pragma once
// sin(2 pi u) for a phase u given in turns, with the whole turns removed exactly first:
//   r = u - round(u) in [-1/2, 1/2] (exact in floating point), quadrant q = round(4 r),
//   x = 2 pi (r - q/4) in [-pi/4, pi/4], then sin or cos of x by the minimax polynomials of
//   Cephes (S. L. Moshier, sin.c: relative error below 2.2e-16 on [-pi/4, pi/4]).
// Why: the excitation's sin takes 17 % of a 120 s run in glibc, whose argument grows to
// 12 000 rad (its reduction and its rounding-mode save cost more than the polynomial). The
// phase in turns, f t, carries the same rounding as 2 pi f t (one product), so the forcing is
// as accurate as before: within 4e-16 of std::sin of the reduced angle (tests/
// harmonic_excitation_test.cpp). Used by solver.method = "exact_flight" (MachineSystem::
// reduce_excitation_phase_to_turns, simulation/exact_flight.hpp); the other methods keep
// std::sin, so their results do not move.
#include <cmath>
#include <numbers>

namespace vibroimpact {

inline double sin_of_turns(double turns) {
  const double r = turns - std::nearbyint(turns);  // [-1/2, 1/2]
  const double q = std::nearbyint(4.0 * r);        // -2..2
  const double x = 2.0 * std::numbers::pi * (r - 0.25 * q);
  const double z = x * x;
  const int quadrant = static_cast<int>(q) & 3;
  if (quadrant == 0 || quadrant == 2) {
    const double s = x + x * z *
                             (-1.66666666666666307295e-1 +
                              z * (8.33333333332211858878e-3 +
                                   z * (-1.98412698295895385996e-4 +
                                        z * (2.75573136213857245213e-6 +
                                             z * (-2.50507477628578072866e-8 + z * 1.58962301576546568060e-10)))));
    return quadrant == 0 ? s : -s;
  }
  const double c = 1.0 - 0.5 * z +
                   z * z *
                       (4.16666666666665929218e-2 +
                        z * (-1.38888888888730564116e-3 +
                             z * (2.48015872888517045348e-5 +
                                  z * (-2.75573141792967388112e-7 +
                                       z * (2.08757008419747316778e-9 + z * -1.13585365213876817300e-11)))));
  return quadrant == 1 ? c : -c;
}

}  // namespace vibroimpact
