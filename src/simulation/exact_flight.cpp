// SPDX-License-Identifier: MIT
#include "vibroimpact/simulation/exact_flight.hpp"

#include <numbers>

namespace vibroimpact {

namespace {

/// The vibrator force amplitude A of f_exc = -A sin(theta), N.
double vibrator_amplitude_n(const Excitation& e) {
  const double omega = 2.0 * std::numbers::pi * e.frequency_hz;
  return e.kind == ExcitationKind::UnbalancedMass ? e.unbalance_kg_m * omega * omega : e.force_amplitude_n;
}

/// |K - m1 omega^2 + i H omega| relative to K for the stiffness K: the particular solution
/// exists when it is not 0 (no undamped resonance).
bool has_particular_solution(const Case& c, double stiffness) {
  const double omega = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
  const double detuning = stiffness - c.frame_mass_kg * omega * omega;
  const double damping = c.support.damping_n_s_per_m * omega;
  return std::hypot(detuning, damping) > 1e-9 * stiffness;
}

}  // namespace

bool exact_flight_applies(const Case& c) {
  const Excitation& e = c.excitation;
  if (e.kind == ExcitationKind::PrescribedMotion || e.ramp.enabled) return false;
  if (!std::holds_alternative<ConstantMass>(c.load_mass) && !std::holds_alternative<EnergyDissipationMassLaw>(c.load_mass))
    return false;
  if (!(c.frame_mass_kg > 0.0) || !(c.support.base_stiffness_n_per_m > 0.0)) return false;
  // Every set of engaged stages (at most 2^8) must have its particular solution.
  const MultiStageSpring& s = c.support;
  if (s.extra_count > MultiStageSpring::kMaxStages) return false;
  for (std::uint32_t mask = 0; mask < (1u << s.extra_count); ++mask) {
    double k = s.base_stiffness_n_per_m;
    for (std::size_t i = 0; i < s.extra_count; ++i)
      if (mask & (1u << i)) k += s.extra_stages[i].stiffness_n_per_m;
    if (!(k > 0.0) || !has_particular_solution(c, k)) return false;
  }
  return true;
}

std::uint32_t engaged_stages(const MultiStageSpring& support, double w1_m, double v1_mps) {
  std::uint32_t mask = 0;
  for (std::size_t i = 0; i < support.extra_count; ++i) {
    const double d = w1_m - support.extra_stages[i].offset_m;
    if (d > 0.0 || (d == 0.0 && v1_mps > 0.0)) mask |= 1u << i;
  }
  return mask;
}

FrameFlightModel frame_flight_model(const Case& c, double w1_m, double v1_mps) {
  const MultiStageSpring& s = c.support;
  const std::uint32_t mask = engaged_stages(s, w1_m, v1_mps);
  double k = s.base_stiffness_n_per_m, preload = 0.0;
  for (std::size_t i = 0; i < s.extra_count; ++i) {
    if (!(mask & (1u << i))) continue;
    k += s.extra_stages[i].stiffness_n_per_m;
    preload += s.extra_stages[i].stiffness_n_per_m * s.extra_stages[i].offset_m;
  }
  const double m1 = c.frame_mass_kg, h = s.damping_n_s_per_m;
  FrameFlightModel f;
  f.omega_rad_per_s = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
  f.frequency_hz = c.excitation.frequency_hz;
  f.phase_turns = c.excitation.phase_offset_turns();
  f.gravity_mps2 = c.gravity_mps2;
  f.alpha_per_s = h / (2.0 * m1);
  f.omega0_sq_per_s2 = k / m1;
  f.beta_sq_per_s2 = f.omega0_sq_per_s2 - f.alpha_per_s * f.alpha_per_s;
  f.beta_per_s = std::sqrt(std::abs(f.beta_sq_per_s2));
  f.w_eq_m = (m1 * c.gravity_mps2 + preload) / k;
  // Z = i A / (D + i H omega), D = K - m1 omega^2: Re Z = A H omega / |.|^2, Im Z = A D / |.|^2.
  const double a = vibrator_amplitude_n(c.excitation);
  const double detuning = k - m1 * f.omega_rad_per_s * f.omega_rad_per_s;
  const double damping = h * f.omega_rad_per_s;
  const double norm = detuning * detuning + damping * damping;
  f.p_m = a * damping / norm;
  f.q_m = a * detuning / norm;
  return f;
}

}  // namespace vibroimpact
