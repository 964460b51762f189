// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "vibroimpact/model/mass_laws.hpp"

namespace vibroimpact {
namespace {

std::string stage_key(std::size_t i, std::size_t count) {
  return count == 1 ? std::string("support.offset") : fmt::format("support.stage.{}.offset", i + 2);
}

double suspension_static_deflection(const Case& c) {
  return (c.frame_mass_kg + initial_mass(c.load_mass)) * c.gravity_mps2 / c.support.base_stiffness_n_per_m;
}

void check_offsets(const Case& c, std::vector<PlausibilityWarning>& out) {
  const double deflection = suspension_static_deflection(c);
  if (!(deflection > 0.0)) return;
  for (std::size_t i = 0; i < c.support.extra_count; ++i) {
    const double offset = c.support.extra_stages[i].offset_m;
    if (std::abs(offset) <= 100.0 * deflection) continue;
    out.push_back({stage_key(i, c.support.extra_count),
                   fmt::format("offset {} m is {:.3g} times the static deflection {:.4g} mm: the stage cannot "
                               "engage. A bare number is in metres; for {} mm write \"{} mm\"",
                               offset, offset / deflection, deflection * 1e3, offset, offset)});
  }
}

void check_modes(const Case& c, std::vector<PlausibilityWarning>& out) {
  const double drive_hz = c.excitation.frequency_hz;
  const double m2 = initial_mass(c.load_mass);
  if (!(drive_hz > 0.0)) return;
  const double ratio = m2 / c.frame_mass_kg;
  if (ratio > 1e3 || ratio < 1e-4)
    out.push_back({"load.initial_mass", fmt::format("load mass {:.4g} kg is {:.3g} times the frame mass {:.4g} kg",
                                                    m2, ratio, c.frame_mass_kg)});
  double suspension_hz = 0.0;
  if (c.excitation.kind != ExcitationKind::PrescribedMotion) {
    suspension_hz = std::sqrt(c.support.base_stiffness_n_per_m / (c.frame_mass_kg + m2)) / (2.0 * std::numbers::pi);
    const double r = suspension_hz / drive_hz;
    if (r > 1e3 || r < 1e-3)
      out.push_back({"support.stiffness",
                     fmt::format("suspension natural frequency {:.4g} Hz is {:.3g} times the drive frequency {:.4g} Hz",
                                 suspension_hz, r, drive_hz)});
  }
  if (std::holds_alternative<NewtonRestitutionContact>(c.contact)) return;
  // The contact's secant frequency at rest: k_eff = m2 g / delta_static, f = sqrt(g / delta) / 2 pi.
  const StaticEquilibrium rest = static_equilibrium(c);
  const double penetration = rest.w2_m - rest.w1_m;
  if (!(penetration > 0.0) || !(c.gravity_mps2 > 0.0)) return;
  const double contact_hz = std::sqrt(c.gravity_mps2 / penetration) / (2.0 * std::numbers::pi);
  if (suspension_hz > 0.0 && contact_hz < suspension_hz)
    out.push_back({"contact.stiffness",
                   fmt::format("contact frequency {:.4g} Hz (static penetration {:.4g} mm) is below the suspension's "
                               "{:.4g} Hz: the load sinks into the grid",
                               contact_hz, penetration * 1e3, suspension_hz)});
  else if (contact_hz > 1e5 * drive_hz)
    out.push_back({"contact.stiffness", fmt::format("contact frequency {:.4g} Hz is {:.3g} times the drive frequency",
                                                    contact_hz, contact_hz / drive_hz)});
}

}  // namespace

std::vector<PlausibilityWarning> machine_plausibility(const Case& c) {
  std::vector<PlausibilityWarning> out;
  check_offsets(c, out);
  check_modes(c, out);
  return out;
}

RunExtremes run_extremes(const TimeSeries& s) {
  RunExtremes e;
  if (s.size() == 0 || s.w1_m.size() != s.size() || s.w2_m.size() != s.size()) return e;
  e.rows = s.size();
  e.max_w1_m = *std::max_element(s.w1_m.begin(), s.w1_m.end());
  for (std::size_t i = 0; i < s.size(); ++i) e.max_penetration_m = std::max(e.max_penetration_m, s.w2_m[i] - s.w1_m[i]);
  return e;
}

std::vector<PlausibilityWarning> run_plausibility(const Case& c, const SimulationResult& r) {
  return run_plausibility(c, run_extremes(r.series));
}

std::vector<PlausibilityWarning> run_plausibility(const Case& c, const RunExtremes& e) {
  std::vector<PlausibilityWarning> out;
  if (e.rows == 0) return out;
  const double max_w1 = e.max_w1_m;
  for (std::size_t i = 0; i < c.support.extra_count; ++i) {
    const double offset = c.support.extra_stages[i].offset_m;
    if (max_w1 < offset)
      out.push_back({stage_key(i, c.support.extra_count),
                     fmt::format("the stage never engages: the frame reaches w1 = {:.4g} mm, the offset is {:.4g} mm",
                                 max_w1 * 1e3, offset * 1e3)});
  }
  const double max_penetration = e.max_penetration_m;
  const double deflection = c.excitation.kind == ExcitationKind::PrescribedMotion ? 0.0 : suspension_static_deflection(c);
  if (deflection > 0.0 && max_penetration > 0.5 * deflection)
    out.push_back({"contact.stiffness",
                   fmt::format("the load penetrates the grid by {:.4g} mm, more than half the suspension's static "
                               "deflection {:.4g} mm",
                               max_penetration * 1e3, deflection * 1e3)});
  return out;
}

std::string to_string(const PlausibilityWarning& w) { return fmt::format("key '{}': {}", w.key, w.message); }

}  // namespace vibroimpact
