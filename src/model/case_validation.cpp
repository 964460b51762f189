// SPDX-License-Identifier: MIT
// validate(): every check names the dotted case-file key (docs/case-file-schema.md) of the
// offending value, so the case-file reader can point at its line.
#include <cmath>
#include <string>
#include <variant>

#include <fmt/format.h>

#include "value_checks.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/model/case.hpp"

namespace vibroimpact {
namespace {

using detail::finite;
using detail::non_negative;
using detail::positive;

/// Both masses positive and the final one (the cast alone) not above the initial one.
void initial_and_final_mass(double initial_kg, double final_kg) {
  positive("load.initial_mass", initial_kg);
  positive("load.final_mass", final_kg);
  if (final_kg > initial_kg)
    throw InvalidCase("load.final_mass",
                      fmt::format("final mass {} kg is above the initial mass {} kg", final_kg, initial_kg));
}

void validate_mass_law(const MassLaw& law) {
  if (const auto* constant = std::get_if<ConstantMass>(&law)) {
    positive("load.initial_mass", constant->mass_kg);
  }
  if (const auto* l = std::get_if<LinearMassLoss>(&law)) {
    initial_and_final_mass(l->initial_mass_kg, l->final_mass_kg);
    positive("load.duration", l->duration_s);
  }
  if (const auto* l = std::get_if<PiecewiseLinearMassLoss>(&law)) {
    initial_and_final_mass(l->initial_mass_kg, l->final_mass_kg);
    positive("load.duration", l->duration_s);
    finite("load.break_time", l->break_time_s);
    if (!(l->break_time_s > 0.0 && l->break_time_s < l->duration_s))
      throw InvalidCase("load.break_time", fmt::format("break time {} s must lie inside (0, load.duration = {} s)",
                                                       l->break_time_s, l->duration_s));
    finite("load.break_mass", l->break_mass_kg);
    if (l->break_mass_kg < l->final_mass_kg || l->break_mass_kg > l->initial_mass_kg)
      throw InvalidCase("load.break_mass",
                        fmt::format("break mass {} kg must lie in [final mass {} kg, initial mass {} kg]",
                                    l->break_mass_kg, l->final_mass_kg, l->initial_mass_kg));
  }
  if (const auto* l = std::get_if<EnergyDissipationMassLaw>(&law)) {
    initial_and_final_mass(l->initial_mass_kg, l->final_mass_kg);
    non_negative("load.ke", l->ke_kg_per_j);
  }
  if (const auto* l = std::get_if<TabulatedMass>(&law)) {
    if (l->time_s.size() != l->mass_kg.size())
      throw InvalidCase("load.table", fmt::format("{} times but {} masses", l->time_s.size(), l->mass_kg.size()));
    if (l->time_s.size() < 2)
      throw InvalidCase("load.table", fmt::format("needs at least 2 rows, has {}", l->time_s.size()));
    for (std::size_t i = 0; i < l->time_s.size(); ++i) {
      if (!std::isfinite(l->time_s[i]) || !std::isfinite(l->mass_kg[i]))
        throw InvalidCase("load.table", fmt::format("row {} is not finite", i + 1));
      if (!(l->mass_kg[i] > 0.0))
        throw InvalidCase("load.table", fmt::format("row {}: mass {} kg must be positive", i + 1, l->mass_kg[i]));
      if (i > 0 && !(l->time_s[i] > l->time_s[i - 1]))
        throw InvalidCase("load.table", fmt::format("row {}: time {} s does not increase (previous {} s)", i + 1,
                                                    l->time_s[i], l->time_s[i - 1]));
    }
  }
}

void validate_contact(const ContactLaw& law) {
  if (const auto* l = std::get_if<TaylorSeriesContact>(&law)) {
    for (int p = 0; p <= TaylorSeriesContact::kMaxOrder; ++p)
      for (int k = 0; p + k <= TaylorSeriesContact::kMaxOrder; ++k) {
        const double a = l->alpha[static_cast<std::size_t>(p)][static_cast<std::size_t>(k)];
        if (!std::isfinite(a))
          throw InvalidCase(fmt::format("contact.alpha_{}{}", p, k), fmt::format("must be a finite number, got {}", a));
      }
  }
  if (const auto* l = std::get_if<KelvinVoigtContact>(&law)) {
    positive("contact.stiffness", l->stiffness_n_per_m);
    non_negative("contact.damping", l->damping_n_s_per_m);
  }
  if (const auto* l = std::get_if<HuntCrossleyContact>(&law)) {
    positive("contact.exponent", l->exponent);
    positive("contact.stiffness", l->stiffness);
    non_negative("contact.lambda", l->lambda_s_per_m);
  }
  if (const auto* l = std::get_if<HertzContact>(&law)) {
    positive("contact.stiffness", l->stiffness);
  }
  if (const auto* l = std::get_if<NewtonRestitutionContact>(&law)) {
    finite("contact.restitution", l->restitution);
    if (l->restitution < 0.0 || l->restitution > 1.0)
      throw InvalidCase("contact.restitution", fmt::format("must lie in [0, 1], got {}", l->restitution));
    non_negative("contact.sticking_velocity", l->sticking_velocity_mps);
  }
}

void validate_support(const MultiStageSpring& s) {
  positive("support.stiffness", s.base_stiffness_n_per_m);
  non_negative("support.damping", s.damping_n_s_per_m);
  if (s.extra_count > MultiStageSpring::kMaxStages)
    throw InvalidCase("support.stage",
                      fmt::format("at most {} extra stages, got {}", MultiStageSpring::kMaxStages, s.extra_count));
  // Stage 2 is also the dual-spring shorthand (support.extra_stiffness, support.offset); the
  // reader maps either spelling back to the line it came from.
  for (std::size_t i = 0; i < s.extra_count; ++i) {
    const std::string stiffness_key = fmt::format("support.stage.{}.stiffness", i + 2);
    const std::string offset_key = fmt::format("support.stage.{}.offset", i + 2);
    non_negative(stiffness_key.c_str(), s.extra_stages[i].stiffness_n_per_m);
    finite(offset_key.c_str(), s.extra_stages[i].offset_m);
  }
}

void validate_excitation(const Excitation& e) {
  switch (e.kind) {
    case ExcitationKind::UnbalancedForce: non_negative("excitation.amplitude", e.force_amplitude_n); break;
    case ExcitationKind::UnbalancedMass: non_negative("excitation.unbalance", e.unbalance_kg_m); break;
    case ExcitationKind::PrescribedMotion: non_negative("excitation.amplitude", e.motion_amplitude_m); break;
  }
  positive("excitation.frequency", e.frequency_hz);
  finite("excitation.phase", e.phase_rad);
  if (e.ramp.enabled) {
    non_negative("excitation.ramp.start", e.ramp.start_hz);
    positive("excitation.ramp.rate", e.ramp.rate_hz_per_s);
    if (e.kind == ExcitationKind::PrescribedMotion)
      throw InvalidCase("excitation.ramp", "a frequency ramp is not supported with excitation.kind = motion");
  }
}

}  // namespace

void validate(const Case& c) {
  positive("duration", c.duration_s);
  finite("gravity", c.gravity_mps2);
  positive("frame.mass", c.frame_mass_kg);
  validate_mass_law(c.load_mass);
  finite("load.fragment_velocity", c.fragment_velocity_mps);
  validate_support(c.support);
  validate_contact(c.contact);
  validate_excitation(c.excitation);
  if (c.initial.kind == InitialConditionKind::Given) {
    finite("initial.w1", c.initial.w1_m);
    finite("initial.v1", c.initial.v1_mps);
    finite("initial.w2", c.initial.w2_m);
    finite("initial.v2", c.initial.v2_mps);
  }
}

}  // namespace vibroimpact
