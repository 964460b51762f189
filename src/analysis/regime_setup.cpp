// SPDX-License-Identifier: MIT
#include "regime_setup.hpp"

#include <algorithm>
#include <numbers>
#include <sstream>
#include <variant>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"

namespace vibroimpact {

PointScale RegimeSetup::tail_scale(const std::vector<StroboscopicPoint>& points) const {
  const std::size_t n = std::min(points.size(), scale_window);
  return scale_of({points.end() - static_cast<long>(n), points.end()}, omega_rad_s);
}

StroboscopicPoint RegimeSetup::sample(const MachineState& s) const {
  StroboscopicPoint p = stroboscopic_point(s);
  const auto* rigid = std::get_if<NewtonRestitutionContact>(&c.contact);
  if (!rigid) return p;
  constexpr double kImpactWindow = 1e-3;  // periods
  const double gap_m = p.w1 - p.w2, closing_mps = p.v2 - p.v1;  // contact at w2 - w1 >= 0
  if (gap_m >= 0.0 && closing_mps > 0.0 && gap_m <= kImpactWindow * period_s * closing_mps)
    p.v2 = p.v1 - rigid->restitution * closing_mps;
  return p;
}

SimulateOptions RegimeSetup::run_options() const {
  SimulateOptions so;
  so.solver = options.solver;
  if (const std::atomic<bool>* cancel = options.cancel) so.progress = [cancel](double) { return !cancel->load(); };
  return so;
}

SimulateOptions RegimeSetup::stroboscope_only(double first_sample_s) const {
  SimulateOptions so = run_options();
  so.output.timeseries = false;
  so.record_impacts = false;
  so.stroboscope_period_s = period_s;
  so.stroboscope_offset_s = first_sample_s;
  return so;
}

RegimeSetup prepare_regime(const Case& case_in, const MachineState& start, const RegimeOptions& o) {
  RegimeSetup setup(case_in, start, o);
  Case& c = setup.c;
  // A frozen mass only means something for a variable-mass law: on a constant mass it would be
  // ignored while recorded as used.
  if (o.frozen_mass_kg && std::holds_alternative<ConstantMass>(c.load_mass))
    throw InvalidOption("regime.frozen_mass",
                        fmt::format("the case's load mass is constant ({} kg): a frozen mass applies to a variable-mass "
                                    "law only; to analyse another mass set load.initial_mass instead",
                                    std::get<ConstantMass>(c.load_mass).mass_kg));
  if (!std::holds_alternative<ConstantMass>(c.load_mass)) {
    if (o.mass_handling == MassHandling::FrozenMass) {
      const double m = o.frozen_mass_kg.value_or(initial_mass(c.load_mass));
      c.load_mass = ConstantMass{m};
      setup.start.x[kMass] = m;
      setup.start.mass_at_floor = false;
      std::ostringstream s;
      s << "load mass frozen at " << m << " kg; ";
      setup.mass_note = s.str();
    } else {
      setup.test = PeriodTest::DriftCompensated;
      setup.mass_note = "variable mass, slow drift compensated; ";
    }
  }
  setup.period_s = c.excitation.period_s();
  setup.omega_rad_s = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
  setup.max_k = std::max(1, o.max_multiplicity);
  // Samples that must repeat: the option, or two cycles of the lag tested (at least six),
  // so a harmonic regime is recognised without waiting for a window sized for k = max_k.
  setup.window = static_cast<std::size_t>(std::max(o.settle_window, 0));
  setup.scale_window = setup.window > 0 ? setup.window : default_settle_window(setup.max_k);
  return setup;
}

}  // namespace vibroimpact
