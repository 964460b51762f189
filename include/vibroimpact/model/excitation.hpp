// SPDX-License-Identifier: MIT
#pragma once
// Excitation of the frame.
//  - UnbalancedForce:   the vibrator force of eq. (3): it enters the frame equation as
//                       m1 w1'' = ... - A sin(theta(t) + phi)   (paper's sign, w positive down)
//  - UnbalancedMass:    the same with the physical amplitude A(t) = m_e e omega(t)^2
//  - PrescribedMotion:  the frame is driven kinematically, w1(t) = a sin(theta(t) + phi)
//                       (impact oscillator / bouncing ball on a vibrating table).
// theta(t) = 2 pi integral_0^t f(s) ds, with f(t) the excitation frequency: constant, or a
// linear ramp from ramp_start_hz at rate ramp_rate_hz_per_s until it reaches frequency_hz
// (start-up when ramp_start_hz < frequency_hz, run-down when above).
// The phase is kept in turns, theta / (2 pi) + phi / (2 pi), and every sine is taken of it
// with the whole turns removed exactly (sin_of_turns, util/sin_of_turns.hpp), for every
// solver method:
//  - constant frequency: turns(t) = f t + phi / (2 pi), two roundings (the product, the sum)
//    of half an ulp of the turn count each: at most 1.4e-12 rad after 1920 turns (120 s at
//    16 Hz), as with 2 pi f t + phi in radians; the sine adds < 4.5e-16 (instead of glibc's
//    sin of up to 12 000 rad). Measured: the force of a 120 s run within 1.4e-12 of A and
//    6-9 % fewer instructions for dopri5 and dop853 (tests/sin_of_turns_test.cpp, README
//    "Speed of the whole command");
//  - a ramp: turns(t) = f0 t' + s r t'^2 / 2 (+ f (t - te) after its end te), t' = min(t, te),
//    the exact integral of the piecewise-linear frequency (no quadrature), rounded in a few
//    products of the same size: a few ulp of the turn count, as before in radians.
// What is not exact at any method: t itself is a double, so the phase is that of the time
// the integrator evaluates at; the integration error (rtol) is many orders above these.
#include <cmath>
#include <numbers>

#include "vibroimpact/util/sin_of_turns.hpp"

namespace vibroimpact {

enum class ExcitationKind { UnbalancedForce, UnbalancedMass, PrescribedMotion };

struct FrequencyRamp {
  bool enabled = false;
  double start_hz = 0.0;
  double rate_hz_per_s = 1.0;  // magnitude, > 0
};

struct Excitation {
  ExcitationKind kind = ExcitationKind::UnbalancedForce;
  double force_amplitude_n = 293e3;  // A, for UnbalancedForce
  double unbalance_kg_m = 0.0;       // m_e * e, for UnbalancedMass
  double motion_amplitude_m = 0.0;   // a, for PrescribedMotion
  double frequency_hz = 16.0;        // nu (working frequency)
  double phase_rad = 0.0;            // phi
  FrequencyRamp ramp{};

  /// Time at which the ramp reaches the working frequency (0 without a ramp).
  double ramp_end_s() const { return ramp.enabled ? std::abs(frequency_hz - ramp.start_hz) / ramp.rate_hz_per_s : 0.0; }
  double frequency_at(double t) const {
    if (!ramp.enabled || t >= ramp_end_s()) return frequency_hz;
    const double sign = frequency_hz >= ramp.start_hz ? 1.0 : -1.0;
    return ramp.start_hz + sign * ramp.rate_hz_per_s * t;
  }
  /// theta(t) / (2 pi) without phi, turns (file comment).
  double phase_turns_at(double t) const {
    if (!ramp.enabled) return frequency_hz * t;
    const double te = ramp_end_s();
    const double sign = frequency_hz >= ramp.start_hz ? 1.0 : -1.0;
    const double tr = t < te ? t : te;
    const double ramp_turns = ramp.start_hz * tr + 0.5 * sign * ramp.rate_hz_per_s * tr * tr;
    return t < te ? ramp_turns : ramp_turns + frequency_hz * (t - te);
  }
  /// phi / (2 pi), turns.
  double phase_offset_turns() const { return phase_rad * (0.5 * std::numbers::inv_pi); }
  /// theta(t) + phi over 2 pi: the argument of every sine below, turns.
  double total_phase_turns(double t) const { return phase_turns_at(t) + phase_offset_turns(); }
  /// theta(t) without phi, rad.
  double phase_at(double t) const { return 2.0 * std::numbers::pi * phase_turns_at(t); }
  /// Force of the vibrator on the frame, positive down, N (zero for prescribed motion):
  /// -A sin(theta + phi), or -m_e e omega(t)^2 sin(theta + phi) for an unbalanced mass.
  double frame_force(double t) const {
    switch (kind) {
      case ExcitationKind::UnbalancedForce: return -force_amplitude_n * sin_of_turns(total_phase_turns(t));
      case ExcitationKind::UnbalancedMass: {
        const double w = 2.0 * std::numbers::pi * frequency_at(t);
        return -unbalance_kg_m * w * w * sin_of_turns(total_phase_turns(t));
      }
      case ExcitationKind::PrescribedMotion: return 0.0;
    }
    return 0.0;
  }
  /// Prescribed frame motion (constant frequency only): position a sin(theta + phi),
  /// velocity a omega cos(theta + phi), acceleration -a omega^2 sin(theta + phi).
  double prescribed_position(double t) const { return motion_amplitude_m * sin_of_turns(total_phase_turns(t)); }
  double prescribed_velocity(double t) const {
    const double w = 2.0 * std::numbers::pi * frequency_hz;
    return motion_amplitude_m * w * cos_of_turns(total_phase_turns(t));
  }
  double prescribed_acceleration(double t) const {
    const double w = 2.0 * std::numbers::pi * frequency_hz;
    return -motion_amplitude_m * w * w * sin_of_turns(total_phase_turns(t));
  }
  double period_s() const { return 1.0 / frequency_hz; }
};

}  // namespace vibroimpact
