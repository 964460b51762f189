// SPDX-License-Identifier: MIT
// Bifurcation branches: continuation along the one axis of a study, step by step.
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <fmt/format.h>

#include "vibroimpact/analysis/carried_state.hpp"
#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

/// The start of a step in case `c`: the static equilibrium for a branch's first step,
/// otherwise the previous end state carried over (carried_over: the same excitation phase,
/// this case's load mass, a prescribed frame on this case's motion).
MachineState step_start(const Case& c, const RegimeOptions& o, const std::optional<MachineState>& previous) {
  if (!previous) {
    Case cs = c;
    cs.initial.kind = InitialConditionKind::StaticEquilibrium;
    return initial_state(cs);
  }
  return carried_over(c, *previous, o);
}

/// Records sample_periods periods from `from` (the analysis end state, a stroboscopic instant)
/// into `r`: every stroboscopic w1, every impact, the peak force and frame amplitude. Frozen
/// mass as in the analysis, so the branch describes one instant of the shake-out.
void record_branch_window(const Case& c, const RegimeOptions& o, int sample_periods, const MachineState& from,
                          BifurcationStep& r) {
  Case cw = c;
  if (o.mass_handling == MassHandling::FrozenMass && !std::holds_alternative<ConstantMass>(cw.load_mass))
    cw.load_mass = ConstantMass{o.frozen_mass_kg.value_or(initial_mass(c.load_mass))};
  const double period = c.excitation.period_s();
  SimulateOptions so;
  so.solver = o.solver;
  so.output.timeseries = false;
  so.record_impacts = true;
  so.steady_fraction = 1.0;
  so.stroboscope_period_s = period;
  so.stroboscope_offset_s = from.t_s + period;
  const SimulationResult w = simulate_from(cw, from, from.t_s + (sample_periods + 1e-6) * period, so);
  if (w.status != RunStatus::Finished) {
    r.regime = w.status == RunStatus::Diverged ? RegimeClass::Diverged : RegimeClass::Failed;
    r.end_state = w.final_state;
    return;
  }
  for (const auto& p : w.stroboscope) r.stroboscope_w1_m.push_back(p.x[kW1]);
  for (const auto& im : w.impacts) {
    r.impact_peaks_n.push_back(im.peak_force_n);
    r.impact_velocities_mps.push_back(im.impact_velocity_mps);
  }
  r.max_impact_force_n = w.max_contact_force_n;
  r.frame_amplitude_m = w.frame_amplitude_m;
  // Continue from the last stroboscopic sample: exactly on the stroboscopic phase.
  r.end_state = w.stroboscope.empty() ? w.final_state : w.stroboscope.back();
}

}  // namespace

const char* to_string(BranchDirection d) { return d == BranchDirection::Up ? "up" : "down"; }

std::vector<std::size_t> branch_order(const SweepAxis& axis, BranchDirection d) {
  std::vector<std::size_t> order(axis.values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return axis.values[a] < axis.values[b]; });
  if (d == BranchDirection::Down) std::reverse(order.begin(), order.end());
  return order;
}

BifurcationStep compute_bifurcation_step(const CaseFile& base, const SweepDefinition& def, BranchDirection d,
                                         std::size_t step, const std::optional<MachineState>& start) {
  const SweepAxis& axis = def.axes.at(0);
  BifurcationStep r;
  r.direction = d;
  r.step = step;
  r.value_index = branch_order(axis, d).at(step);
  r.value = axis.values[r.value_index];
  const CaseFile point = point_case(base, def, r.value_index);
  const Case& c = point.machine;
  RegimeOptions o = def.search.regime;
  o.solver = point.solver;
  o.record_portrait = false;
  const RegimeReport rep = analyse_regime(c, step_start(c, o, start), o);
  r.regime = rep.regime;
  r.multiplicity = rep.multiplicity;
  r.transient_periods = rep.transient_periods;
  r.end_state = rep.end_state;
  if (rep.regime == RegimeClass::Diverged || rep.regime == RegimeClass::Failed) return r;
  record_branch_window(c, o, def.bifurcation.sample_periods, rep.end_state, r);
  return r;
}

namespace {
std::string step_text(const BifurcationStep& s) {
  const std::string regime =
      s.regime == RegimeClass::Periodic ? fmt::format("k = {}", s.multiplicity) : std::string(to_string(s.regime));
  return fmt::format("{}, Fmax {:.1f} kN", regime, s.max_impact_force_n * 1e-3);
}
}  // namespace

std::vector<BranchDifference> branch_differences(const std::vector<BifurcationStep>& up,
                                                 const std::vector<BifurcationStep>& down,
                                                 double relative_force_tolerance) {
  std::map<std::size_t, const BifurcationStep*> up_at;
  for (const auto& s : up) up_at[s.value_index] = &s;
  std::vector<BranchDifference> out;
  for (const auto& d : down) {
    const auto it = up_at.find(d.value_index);
    if (it == up_at.end()) continue;
    const BifurcationStep& u = *it->second;
    const bool regime = u.regime != d.regime || (u.regime == RegimeClass::Periodic && u.multiplicity != d.multiplicity);
    const double fu = u.max_impact_force_n, fd = d.max_impact_force_n;
    const bool force = std::abs(fu - fd) > relative_force_tolerance * std::max({std::abs(fu), std::abs(fd), 1.0});
    if (regime || force) out.push_back({d.value_index, d.value, step_text(u), step_text(d), regime});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.value_index < b.value_index; });
  return out;
}

}  // namespace vibroimpact
