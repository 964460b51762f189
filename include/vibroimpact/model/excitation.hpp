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
#include <cmath>
#include <numbers>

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
  /// theta(t) without phi, rad.
  double phase_at(double t) const {
    constexpr double two_pi = 2.0 * std::numbers::pi;
    if (!ramp.enabled) return two_pi * frequency_hz * t;
    const double te = ramp_end_s();
    const double sign = frequency_hz >= ramp.start_hz ? 1.0 : -1.0;
    const double tr = t < te ? t : te;
    const double ramp_phase = two_pi * (ramp.start_hz * tr + 0.5 * sign * ramp.rate_hz_per_s * tr * tr);
    return t < te ? ramp_phase : ramp_phase + two_pi * frequency_hz * (t - te);
  }
  /// Force of the vibrator on the frame, positive down, N (zero for prescribed motion).
  double frame_force(double t) const {
    const double s = std::sin(phase_at(t) + phase_rad);
    switch (kind) {
      case ExcitationKind::UnbalancedForce: return -force_amplitude_n * s;
      case ExcitationKind::UnbalancedMass: {
        const double w = 2.0 * std::numbers::pi * frequency_at(t);
        return -unbalance_kg_m * w * w * s;
      }
      case ExcitationKind::PrescribedMotion: return 0.0;
    }
    return 0.0;
  }
  /// Prescribed frame motion (constant frequency only): position, velocity, acceleration.
  double prescribed_position(double t) const { return motion_amplitude_m * std::sin(phase_at(t) + phase_rad); }
  double prescribed_velocity(double t) const {
    const double w = 2.0 * std::numbers::pi * frequency_hz;
    return motion_amplitude_m * w * std::cos(phase_at(t) + phase_rad);
  }
  double prescribed_acceleration(double t) const {
    const double w = 2.0 * std::numbers::pi * frequency_hz;
    return -motion_amplitude_m * w * w * std::sin(phase_at(t) + phase_rad);
  }
  double period_s() const { return 1.0 / frequency_hz; }
};

}  // namespace vibroimpact
