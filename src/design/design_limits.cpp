// SPDX-License-Identifier: MIT
#include "vibroimpact/design/design_limits.hpp"

#include <cmath>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"

namespace vibroimpact {

void DesignLimits::validate() const {
  auto positive = [](const char* field, const std::optional<double>& v) {
    if (v && !(*v > 0.0 && std::isfinite(*v)))
      throw InvalidCase(std::string("limits.") + field, fmt::format("must be positive, got {}", *v));
  };
  positive("max_impact_force", max_impact_force_n);
  positive("max_support_force", max_support_force_n);
  positive("max_sigma", max_sigma);
  positive("max_frame_amplitude", max_frame_amplitude_m);
  positive("max_startup_support_force", max_startup_support_force_n);
  positive("max_startup_displacement", max_startup_displacement_m);
  positive("max_damage_per_hour", max_damage_per_hour);
  positive("min_grid_acceleration", min_grid_acceleration_g);
}

const char* to_string(FindingKind kind) {
  switch (kind) {
    case FindingKind::Regime: return "regime";
    case FindingKind::NoImpacts: return "no_impacts";
    case FindingKind::SolverFailure: return "solver_failure";
    case FindingKind::ImpactForce: return "impact_force";
    case FindingKind::SupportForce: return "support_force";
    case FindingKind::Sigma: return "sigma";
    case FindingKind::FrameAmplitude: return "frame_amplitude";
    case FindingKind::StartupSupportForce: return "startup_support_force";
    case FindingKind::StartupDisplacement: return "startup_displacement";
    case FindingKind::FatigueDamage: return "fatigue_damage";
    case FindingKind::GridAcceleration: return "grid_acceleration";
  }
  return "unknown";
}

}  // namespace vibroimpact
