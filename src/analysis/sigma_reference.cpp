// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/sigma_reference.hpp"

namespace vibroimpact {

bool is_harmonic_impacting(const RegimeReport& r) {
  return r.regime == RegimeClass::Periodic && r.multiplicity == 1 && r.impacts_in_window > 0;
}

const Attractor* coexisting_harmonic(const std::vector<Attractor>& attractors) {
  const Attractor* harmonic = nullptr;
  for (const auto& a : attractors)
    if (is_harmonic_impacting(a.report) && (!harmonic || a.starts_reached > harmonic->starts_reached)) harmonic = &a;
  return harmonic;
}

double sigma_ratio(double max_impact_force_n, double reference_force_n) {
  return reference_force_n > 0.0 ? max_impact_force_n / reference_force_n : std::numeric_limits<double>::quiet_NaN();
}

void apply_sigma_reference(std::vector<Attractor>& attractors, const SigmaReference& reference) {
  for (auto& a : attractors) {
    a.sigma = sigma_ratio(a.report.max_impact_force_n, reference.force_n);
    a.sigma_reference = reference.source;
  }
}

}  // namespace vibroimpact
