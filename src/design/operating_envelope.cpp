// SPDX-License-Identifier: MIT
#include "vibroimpact/design/operating_envelope.hpp"

#include <cmath>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_keys.hpp"

namespace vibroimpact {
namespace {

double lower_mass(const Case& c, const OperatingEnvelope& e) { return e.min_mass_kg.value_or(final_mass(c.load_mass)); }
double upper_mass(const Case& c, const OperatingEnvelope& e) {
  return e.max_mass_kg.value_or(initial_mass(c.load_mass));
}

/// n evenly spaced values over [lo, hi]; one value (the middle) when n == 1 or lo == hi.
std::vector<double> spaced(double lo, double hi, int n) {
  if (n <= 1 || lo == hi) return {n <= 1 ? 0.5 * (lo + hi) : lo};
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = lo + (hi - lo) * i / (n - 1);
  v.back() = hi;
  return v;
}

void check_points(const char* field, int n) {
  if (n < 1) throw InvalidCase(std::string("envelope.") + field, fmt::format("must be at least 1, got {}", n));
}

void check_spread(const Case& c, const char* field, double spread, const char* key) {
  if (!(spread >= 0.0 && spread < 1.0))
    throw InvalidCase(std::string("envelope.") + field, fmt::format("must be in [0, 1), got {}", spread));
  if (spread > 0.0 && !case_key_applies(c, key))
    throw InvalidCase(std::string("envelope.") + field, fmt::format("the case's contact law has no {} to spread", key));
}

}  // namespace

void OperatingEnvelope::validate(const Case& c) const {
  const double lo = lower_mass(c, *this), hi = upper_mass(c, *this);
  if (!(lo > 0.0) || !std::isfinite(lo))
    throw InvalidCase("envelope.min_mass", fmt::format("must be a positive mass, got {} kg", lo));
  if (!(hi >= lo) || !std::isfinite(hi))
    throw InvalidCase("envelope.max_mass",
                      fmt::format("must be at least envelope.min_mass ({} kg), got {} kg", lo, hi));
  check_points("mass_points", mass_points);
  check_points("frequency_points", frequency_points);
  check_points("contact_stiffness_points", contact_stiffness_points);
  check_points("contact_damping_points", contact_damping_points);
  if (!(frequency_tolerance_hz >= 0.0) || !(frequency_tolerance_hz < c.excitation.frequency_hz))
    throw InvalidCase("envelope.frequency_tolerance",
                      fmt::format("must be in [0, excitation.frequency = {} Hz), got {} Hz", c.excitation.frequency_hz,
                                  frequency_tolerance_hz));
  check_spread(c, "contact_stiffness_spread", contact_stiffness_spread, "contact.stiffness");
  check_spread(c, "contact_damping_spread", contact_damping_spread, "contact.damping");
}

EnvelopeGrid envelope_grid(const Case& design, const OperatingEnvelope& e) {
  e.validate(design);
  EnvelopeGrid g;
  g.masses_kg = spaced(lower_mass(design, e), upper_mass(design, e), e.mass_points);
  const double f = design.excitation.frequency_hz;
  g.frequencies_hz = e.frequency_tolerance_hz > 0.0
                         ? spaced(f - e.frequency_tolerance_hz, f + e.frequency_tolerance_hz, e.frequency_points)
                         : std::vector<double>{f};
  g.stiffness_factors =
      e.contact_stiffness_spread > 0.0
          ? spaced(1.0 - e.contact_stiffness_spread, 1.0 + e.contact_stiffness_spread, e.contact_stiffness_points)
          : std::vector<double>{1.0};
  g.damping_factors = e.contact_damping_spread > 0.0 ? spaced(1.0 - e.contact_damping_spread,
                                                              1.0 + e.contact_damping_spread, e.contact_damping_points)
                                                     : std::vector<double>{1.0};
  for (std::size_t d = 0; d < g.damping_factors.size(); ++d)
    for (std::size_t s = 0; s < g.stiffness_factors.size(); ++s)
      for (std::size_t fi = 0; fi < g.frequencies_hz.size(); ++fi)
        for (std::size_t m = 0; m < g.masses_kg.size(); ++m) {
          EnvelopePoint p;
          p.index = g.points.size();
          p.mass_index = m;
          p.frequency_index = fi;
          p.stiffness_index = s;
          p.damping_index = d;
          p.mass_kg = g.masses_kg[m];
          p.frequency_hz = g.frequencies_hz[fi];
          p.contact_stiffness_factor = g.stiffness_factors[s];
          p.contact_damping_factor = g.damping_factors[d];
          g.points.push_back(p);
        }
  return g;
}

Case case_at(const Case& design, const EnvelopePoint& p) {
  Case c = design;
  c.load_mass = ConstantMass{p.mass_kg};
  c.excitation.frequency_hz = p.frequency_hz;
  c.excitation.ramp.enabled = false;
  if (p.contact_stiffness_factor != 1.0)
    set_case_value(c, "contact.stiffness", get_case_value(c, "contact.stiffness") * p.contact_stiffness_factor);
  if (p.contact_damping_factor != 1.0)
    set_case_value(c, "contact.damping", get_case_value(c, "contact.damping") * p.contact_damping_factor);
  return c;
}

std::string describe(const EnvelopePoint& p) {
  std::string s = fmt::format("m2 = {:.6g} kg, nu = {:.6g} Hz", p.mass_kg, p.frequency_hz);
  if (p.contact_stiffness_factor != 1.0) s += fmt::format(", contact stiffness x {:.4g}", p.contact_stiffness_factor);
  if (p.contact_damping_factor != 1.0) s += fmt::format(", contact damping x {:.4g}", p.contact_damping_factor);
  return s;
}

}  // namespace vibroimpact
