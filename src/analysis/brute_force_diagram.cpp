// SPDX-License-Identifier: MIT
// The brute-force bifurcation diagram (analysis/brute_force_diagram.hpp).
#include "vibroimpact/analysis/brute_force_diagram.hpp"

#include <algorithm>

#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

BruteForceDiagram brute_force_diagram(const Case& base, const MachineState& start, const BruteForceOptions& o) {
  BruteForceDiagram d;
  MachineState state = start;
  const auto kept = static_cast<std::size_t>(std::max(0, o.sample_periods));
  for (int i = 0; i < o.values; ++i) {
    const double p = o.from + (o.to - o.from) * i / std::max(1, o.values - 1);
    Case c = base;
    set_case_value(c, o.key, p);
    SimulateOptions so;
    so.solver = o.solver;
    so.output.timeseries = false;
    so.record_impacts = false;
    so.stroboscope_period_s = c.excitation.period_s();
    so.stroboscope_offset_s = o.phase_time_s;
    state = carried_into(c, state);
    const double t_end = state.t_s + (o.transient_periods + o.sample_periods) * c.excitation.period_s();
    const SimulationResult r = simulate_from(c, state, t_end, so);
    if (r.status != RunStatus::Finished) {
      state = initial_state(c);
      continue;
    }
    for (std::size_t s = r.stroboscope.size() > kept ? r.stroboscope.size() - kept : 0; s < r.stroboscope.size(); ++s) {
      d.parameter.push_back(p);
      d.value.push_back(r.stroboscope[s].x[o.coordinate]);
    }
    state = r.final_state;
  }
  return d;
}

}  // namespace vibroimpact
