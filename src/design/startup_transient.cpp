// SPDX-License-Identifier: MIT
#include "vibroimpact/design/startup_transient.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"

namespace vibroimpact {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double tangent_stiffness(const MultiStageSpring& s, double w1) {
  double k = s.base_stiffness_n_per_m;
  for (std::size_t i = 0; i < s.extra_count; ++i)
    if (w1 > s.extra_stages[i].offset_m) k += s.extra_stages[i].stiffness_n_per_m;
  return k;
}

/// The machine at a constant mass with the transient's excitation (unbalance scaling, ramp
/// off), starting at rest in static equilibrium.
Case transient_case(const Case& design, double mass, const StartupOptions& o) {
  Case c = design;
  c.load_mass = ConstantMass{mass};
  c.excitation.ramp.enabled = false;
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  if (c.excitation.kind == ExcitationKind::UnbalancedForce && o.force_scales_with_frequency) {
    const double w = kTwoPi * design.excitation.frequency_hz;
    c.excitation.kind = ExcitationKind::UnbalancedMass;
    c.excitation.unbalance_kg_m = design.excitation.force_amplitude_n / (w * w);
  }
  return c;
}

/// Output at the working rate; steps bounded by the working period (the ramp's end
/// frequency may be far lower and would allow steps too long for the working regime).
SimulateOptions transient_run_options(const Case& design, const StartupOptions& o) {
  const double f_max = design.excitation.frequency_hz;
  SimulateOptions so;
  so.solver = o.solver;
  if (const std::atomic<bool>* cancel = o.cancel) so.progress = [cancel](double) { return !cancel->load(); };
  so.solver.max_step_s = o.solver.max_step_s > 0.0 ? std::min(o.solver.max_step_s, 0.2 / f_max) : 0.2 / f_max;
  so.output.timeseries = true;
  so.output.sample_rate_hz = o.samples_per_period * f_max;
  return so;
}

struct Segment {
  SimulationResult result;
  double time_shift = 0.0;  // added to the segment's times
};

void append(TransientPassage& p, const SimulationResult& r, double shift, const Excitation& e, bool ramp) {
  const TimeSeries& s = r.series;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!p.t_s.empty() && s.t_s[i] + shift <= p.t_s.back()) continue;  // joint sample
    p.t_s.push_back(s.t_s[i] + shift);
    p.frequency_hz.push_back(ramp ? e.frequency_at(s.t_s[i]) : e.frequency_hz);
    p.w1_m.push_back(s.w1_m[i]);
    p.support_force_n.push_back(s.support_force_n[i]);
    p.contact_force_n.push_back(s.contact_force_n[i]);
  }
}

/// Peaks over the samples with t in [t0, t1] (and frequency <= f_window for the resonance ones).
void find_peaks(TransientPassage& p, double t0, double t1, double f_window) {
  for (std::size_t i = 0; i < p.t_s.size(); ++i) {
    const double t = p.t_s[i];
    if (t < t0 - 1e-12 || t > t1 + 1e-12) continue;
    const double d = std::abs(p.w1_m[i] - p.static_frame_displacement_m);
    const double f = p.support_force_n[i];
    const double fr = p.frequency_hz[i];
    if (d > p.peak_displacement.value) p.peak_displacement = {d, t, fr};
    if (f > p.peak_support_force.value) p.peak_support_force = {f, t, fr};
    if (fr <= f_window) {
      if (d > p.resonance_displacement.value) p.resonance_displacement = {d, t, fr};
      if (f > p.resonance_support_force.value) p.resonance_support_force = {f, t, fr};
    }
    p.max_impact_force_n = std::max(p.max_impact_force_n, p.contact_force_n[i]);
  }
}

double working_amplitude(const TransientPassage& p, double t0, double t1) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < p.t_s.size(); ++i)
    if (p.t_s[i] >= t0 && p.t_s[i] <= t1) {
      lo = std::min(lo, p.w1_m[i]);
      hi = std::max(hi, p.w1_m[i]);
    }
  return hi >= lo ? 0.5 * (hi - lo) : 0.0;
}

void fill_statics(TransientPassage& p, const Case& c, double mass) {
  p.load_mass_kg = mass;
  p.static_frame_displacement_m = static_equilibrium(c).w1_m;
  p.static_support_force_n = (c.frame_mass_kg + mass) * c.gravity_mps2;
}

void set_status(TransientPassage& p, const SimulationResult& r) {
  if (r.status != RunStatus::Finished && p.status == RunStatus::Finished) {
    p.status = r.status;
    p.status_message = r.status_message;
  }
}

TransientPassage run_up(const Case& design, const StartupOptions& o, double f_window) {
  const double mass = o.run_up_mass_kg.value_or(initial_mass(design.load_mass));
  Case c = transient_case(design, mass, o);
  c.excitation.ramp = {true, o.start_hz, o.rate_hz_per_s};
  TransientPassage p;
  p.name = "run-up";
  fill_statics(p, c, mass);
  p.from_hz = o.start_hz;
  p.to_hz = design.excitation.frequency_hz;
  p.ramp_duration_s = c.excitation.ramp_end_s();
  const double t_end = p.ramp_duration_s + o.settle_s;
  const SimulationResult r = simulate_from(c, initial_state(c), t_end, transient_run_options(design, o));
  set_status(p, r);
  if (p.status == RunStatus::Finished) p.status_message = "reached the end time";
  append(p, r, 0.0, c.excitation, true);
  find_peaks(p, 0.0, p.ramp_duration_s, f_window);
  p.working_frame_amplitude_m = working_amplitude(p, t_end - 1.0 / p.to_hz, t_end);
  return p;
}

TransientPassage run_down(const Case& design, const StartupOptions& o, double f_window) {
  const double mass = o.run_down_mass_kg.value_or(final_mass(design.load_mass));
  Case steady = transient_case(design, mass, o);
  TransientPassage p;
  p.name = "run-down";
  fill_statics(p, steady, mass);
  p.from_hz = design.excitation.frequency_hz;
  p.to_hz = o.run_down_end_hz;
  // Settle at the working frequency, then ramp down from the reached state; the ramp's phase
  // continues the settled excitation's phase so the force has no jump.
  const SimulationResult settled =
      simulate_from(steady, initial_state(steady), o.settle_s, transient_run_options(design, o));
  set_status(p, settled);
  append(p, settled, -o.settle_s, steady.excitation, false);
  p.working_frame_amplitude_m = working_amplitude(p, -1.0 / p.from_hz, 0.0);
  if (p.status != RunStatus::Finished) return p;
  Case c = steady;
  c.excitation.frequency_hz = o.run_down_end_hz;
  c.excitation.ramp = {true, design.excitation.frequency_hz, o.rate_hz_per_s};
  c.excitation.phase_rad = std::fmod(steady.excitation.phase_at(o.settle_s) + steady.excitation.phase_rad, kTwoPi);
  p.ramp_duration_s = c.excitation.ramp_end_s();
  MachineState start = settled.final_state;
  start.t_s = 0.0;
  const SimulationResult r = simulate_from(c, start, p.ramp_duration_s, transient_run_options(design, o));
  set_status(p, r);
  if (p.status == RunStatus::Finished) p.status_message = "reached the end time";
  append(p, r, 0.0, c.excitation, true);
  find_peaks(p, 0.0, p.ramp_duration_s, f_window);
  return p;
}

}  // namespace

void StartupOptions::validate(const Case& c) const {
  auto fail = [](const char* field, const std::string& why) {
    throw InvalidCase(std::string("startup.") + field, why);
  };
  const double f = c.excitation.frequency_hz;
  if (c.excitation.kind == ExcitationKind::PrescribedMotion)
    fail("enabled", "a start-up transient needs a force or unbalance excitation, not excitation.kind = motion");
  if (!(start_hz >= 0.0 && start_hz < f))
    fail("start", fmt::format("must be in [0, excitation.frequency = {} Hz), got {} Hz", f, start_hz));
  if (!(rate_hz_per_s > 0.0 && std::isfinite(rate_hz_per_s)))
    fail("rate", fmt::format("must be positive, got {} Hz/s", rate_hz_per_s));
  if (!(settle_s >= 0.0 && std::isfinite(settle_s))) fail("settle", fmt::format("must be >= 0, got {} s", settle_s));
  if (run_down && !(run_down_end_hz > 0.0 && run_down_end_hz < f))
    fail("run_down_end", fmt::format("must be in (0, excitation.frequency = {} Hz), got {} Hz", f, run_down_end_hz));
  if (run_up_mass_kg && !(*run_up_mass_kg > 0.0)) fail("run_up_mass", "must be positive");
  if (run_down_mass_kg && !(*run_down_mass_kg > 0.0)) fail("run_down_mass", "must be positive");
  if (!(samples_per_period > 0.0)) fail("samples_per_period", "must be positive");
  if (!(resonance_window_factor >= 1.0)) fail("resonance_window", "must be at least 1");
}

NaturalFrequencyBand support_natural_frequencies(const Case& design, double load_mass_kg) {
  Case c = design;
  c.load_mass = ConstantMass{load_mass_kg};
  const double w1 = static_equilibrium(c).w1_m;
  const double k_eq = tangent_stiffness(c.support, w1);
  const double k_lo = std::min(k_eq, c.support.base_stiffness_n_per_m);
  const double k_hi = std::max(k_eq, c.support.base_stiffness_n_per_m);
  return {std::sqrt(k_lo / (c.frame_mass_kg + load_mass_kg)) / kTwoPi, std::sqrt(k_hi / c.frame_mass_kg) / kTwoPi};
}

StartupTransient simulate_startup(const Case& design, const StartupOptions& o) {
  validate(design);
  o.validate(design);
  const auto wall0 = std::chrono::steady_clock::now();
  StartupTransient out;
  out.natural_frequencies =
      support_natural_frequencies(design, o.run_up_mass_kg.value_or(initial_mass(design.load_mass)));
  const double f_window = o.resonance_window_factor * out.natural_frequencies.high_hz;
  out.run_up = run_up(design, o, f_window);
  if (o.run_down) out.run_down = run_down(design, o, f_window);
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace vibroimpact
