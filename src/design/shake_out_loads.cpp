// SPDX-License-Identifier: MIT
#include "vibroimpact/design/shake_out_loads.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"

namespace vibroimpact {
namespace {

struct MassLawDuration {
  std::optional<double> operator()(const ConstantMass&) const { return std::nullopt; }
  std::optional<double> operator()(const LinearMassLoss& m) const { return m.duration_s; }
  std::optional<double> operator()(const PiecewiseLinearMassLoss& m) const { return m.duration_s; }
  std::optional<double> operator()(const EnergyDissipationMassLaw&) const { return std::nullopt; }
  std::optional<double> operator()(const TabulatedMass& m) const {
    if (m.time_s.empty()) return std::nullopt;
    return m.time_s.back();
  }
};

ComponentLoads count_component(std::string name, const std::vector<double>& force,
                               const std::optional<BasquinCurve>& curve, double cycle_s, const ShakeOutLoadOptions& o) {
  ComponentLoads c;
  c.component = std::move(name);
  if (!force.empty()) {
    const auto [lo, hi] = std::minmax_element(force.begin(), force.end());
    c.min_force_n = *lo;
    c.max_force_n = *hi;
  }
  c.cycles = rainflow_count(force, o.hysteresis_fraction * (c.max_force_n - c.min_force_n));
  c.range_histogram = range_histogram(c.cycles, o.histogram_bins);
  if (curve) {
    BasquinCurve named = *curve;
    named.component = c.component;
    c.damage_per_cycle = miner_damage(c.cycles, named);
    c.damage_per_hour = c.damage_per_cycle->damage * 3600.0 / cycle_s;
  }
  return c;
}

}  // namespace

void ShakeOutLoadOptions::validate() const {
  if (cycle_duration_s && !(*cycle_duration_s > 0.0 && std::isfinite(*cycle_duration_s)))
    throw InvalidCase("loads.cycle_duration", fmt::format("must be positive, got {} s", *cycle_duration_s));
  if (!(samples_per_period > 0.0)) throw InvalidCase("loads.samples_per_period", "must be positive");
  if (histogram_bins < 1) throw InvalidCase("loads.histogram_bins", "must be at least 1");
  if (!(hysteresis_fraction >= 0.0 && hysteresis_fraction < 1.0))
    throw InvalidCase("loads.hysteresis", "must be in [0, 1)");
  // Named by their place in the options, whatever their own `component` says.
  for (const auto& [name, curve] : {std::pair{"springs", &springs}, std::pair{"grid", &grid}})
    if (*curve) {
      BasquinCurve named = **curve;
      named.component = name;
      named.validate();
    }
}

double shake_out_cycle_duration(const Case& c, const ShakeOutLoadOptions& o) {
  if (o.cycle_duration_s) return *o.cycle_duration_s;
  return std::visit(MassLawDuration{}, c.load_mass).value_or(c.duration_s);
}

ShakeOutLoads count_loads(const SimulationResult& run, double cycle_s, const ShakeOutLoadOptions& o) {
  ShakeOutLoads out;
  out.status = run.status;
  out.status_message = run.status_message;
  out.cycle_duration_s = cycle_s;
  if (!run.series.m2_kg.empty()) out.initial_mass_kg = run.series.m2_kg.front();
  out.final_mass_kg = run.final_mass_kg;
  out.impacts = run.impacts.size();
  std::vector<double> peaks;
  peaks.reserve(run.impacts.size());
  for (const auto& im : run.impacts) peaks.push_back(im.peak_force_n);
  for (const double p : peaks)
    if (std::isfinite(p)) out.max_impact_force_n = std::max(out.max_impact_force_n, p);
  out.impact_peak_histogram = make_histogram(peaks, {}, o.histogram_bins);
  out.springs = count_component("springs", run.series.support_force_n, o.springs, cycle_s, o);
  out.grid = count_component("grid", run.series.contact_force_n, o.grid, cycle_s, o);
  return out;
}

ShakeOutLoads shake_out_loads(const Case& design, const ShakeOutLoadOptions& o) {
  o.validate();
  const auto wall0 = std::chrono::steady_clock::now();
  Case c = design;
  c.duration_s = shake_out_cycle_duration(design, o);
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  validate(c);
  SimulateOptions so;
  so.solver = o.solver;
  if (const std::atomic<bool>* cancel = o.cancel) so.progress = [cancel](double) { return !cancel->load(); };
  so.output.timeseries = true;
  so.output.sample_rate_hz = o.samples_per_period * c.excitation.frequency_hz;
  so.record_impacts = true;
  const SimulationResult run = simulate(c, so);
  ShakeOutLoads out = count_loads(run, c.duration_s, o);
  out.initial_mass_kg = initial_mass(c.load_mass);
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace vibroimpact
