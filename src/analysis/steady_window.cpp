// SPDX-License-Identifier: MIT
#include "steady_window.hpp"

#include <algorithm>

#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

/// The window's run from a stroboscopic instant; it records the portrait if asked.
SimulationResult run_window(const RegimeSetup& setup, const MachineState& state, double t_window0, int window_periods) {
  const RegimeOptions& o = setup.options;
  SimulateOptions wo = setup.run_options();
  wo.output.timeseries = o.record_portrait;
  wo.output.sample_rate_hz = o.portrait_samples_per_period / setup.period_s;
  wo.record_impacts = true;
  wo.steady_fraction = 1.0;
  wo.stroboscope_period_s = setup.period_s;
  wo.stroboscope_offset_s = t_window0;
  // Start the window on a stroboscopic instant so its samples and portrait align with the map.
  MachineState from = state;
  if (t_window0 > state.t_s) {
    SimulateOptions align = setup.run_options();
    align.output.timeseries = false;
    align.record_impacts = false;
    from = simulate_from(setup.c, state, t_window0, align).final_state;
  }
  return simulate_from(setup.c, from, t_window0 + window_periods * setup.period_s, wo);
}

/// The impacts, loads, amplitudes and stroboscopic points of the window (`cycle` periods each).
void record_loads(const SimulationResult& w, int cycle, int window_periods, RegimeReport& report) {
  report.impacts_in_window = static_cast<int>(w.impacts.size());
  report.impacts_per_cycle = static_cast<double>(w.impacts.size()) * cycle / window_periods;
  report.max_impact_force_n = w.max_contact_force_n;
  report.max_support_force_n = w.max_support_force_n;
  report.frame_amplitude_m = w.frame_amplitude_m;
  double v_sum = 0.0;
  for (const auto& im : w.impacts) v_sum += im.impact_velocity_mps;
  report.mean_impact_velocity_mps = w.impacts.empty() ? 0.0 : v_sum / static_cast<double>(w.impacts.size());
  report.load_amplitude_m = w.load_amplitude_m;
  const std::size_t keep =
      report.regime == RegimeClass::Periodic ? static_cast<std::size_t>(cycle) : w.stroboscope.size();
  for (std::size_t i = w.stroboscope.size() >= keep ? w.stroboscope.size() - keep : 0; i < w.stroboscope.size(); ++i)
    report.stroboscope.push_back(stroboscopic_point(w.stroboscope[i]));
}

/// The phase portrait and force history of the window up to t_cycle_end.
void record_portrait(const TimeSeries& s, double t_cycle_end, RegimeReport& report) {
  for (std::size_t i = 0; i < s.size() && s.t_s[i] <= t_cycle_end; ++i) {
    report.t_s.push_back(s.t_s[i]);
    report.w1_m.push_back(s.w1_m[i]);
    report.v1_mps.push_back(s.v1_mps[i]);
    report.w2_m.push_back(s.w2_m[i]);
    report.v2_mps.push_back(s.v2_mps[i]);
    report.contact_force_n.push_back(s.contact_force_n[i]);
    report.support_force_n.push_back(s.support_force_n[i]);
  }
}

}  // namespace

void record_steady_window(const RegimeSetup& setup, const MachineState& state, RegimeReport& report) {
  const RegimeOptions& o = setup.options;
  const int cycle = std::max(1, report.multiplicity);
  const int window_periods = ((std::max(o.analysis_periods, cycle) + cycle - 1) / cycle) * cycle;
  const double t_window0 = next_stroboscopic_instant(setup.c, state.t_s, o.stroboscope_phase_rad);
  const SimulationResult w = run_window(setup, state, t_window0, window_periods);
  report.window_periods = window_periods;
  report.end_state = w.final_state;
  if (w.status == RunStatus::Diverged) {
    report.regime = RegimeClass::Diverged;
    report.detail = setup.mass_note + w.status_message;
    return;
  }
  record_loads(w, cycle, window_periods, report);
  // A period-k regime repeats after its cycle of k periods; an irregular one is shown over the
  // whole window (one period of a chaotic motion shows nothing of its attractor).
  const bool irregular = report.regime == RegimeClass::Chaotic || report.regime == RegimeClass::QuasiPeriodic;
  const int portrait_periods = irregular ? window_periods : cycle;
  if (o.record_portrait)
    record_portrait(w.series, t_window0 + portrait_periods * setup.period_s * (1.0 + 1e-9), report);
  if (report.impacts_in_window == 0) {
    const bool touching = w.final_state.mode != ContactMode::Separated;
    // The motion is still periodic (or not) as found; only the class says "no impacts".
    report.regime = RegimeClass::NoImpacts;
    report.detail = setup.mass_note + (touching ? "the load never leaves the grid" : "the load never touches the grid");
  }
}

}  // namespace vibroimpact
