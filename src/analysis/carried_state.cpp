// SPDX-License-Identifier: MIT
// States carried from one case to another (analysis/carried_state.hpp).
#include "vibroimpact/analysis/carried_state.hpp"

#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

MachineState carried_into(const Case& c, MachineState s) {
  if (c.excitation.kind == ExcitationKind::PrescribedMotion) {
    const double w1 = c.excitation.prescribed_position(s.t_s), v1 = c.excitation.prescribed_velocity(s.t_s);
    s.x[kW2] += w1 - s.x[kW1];
    s.x[kV2] += v1 - s.x[kV1];
    s.x[kW1] = w1;
    s.x[kV1] = v1;
  }
  s.mode = consistent_contact_mode(c, s.x);
  return s;
}

MachineState carried_over(const Case& c, MachineState s, const RegimeOptions& o) {
  s.t_s = next_stroboscopic_instant(c, s.t_s, o.stroboscope_phase_rad);
  s.x[kMass] = o.frozen_mass_kg.value_or(initial_mass(c.load_mass));
  s.mass_at_floor = false;
  return carried_into(c, s);
}

}  // namespace vibroimpact
