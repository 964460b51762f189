// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/harmonic_orbit.hpp"

#include <algorithm>
#include <numbers>
#include <variant>

#include <fmt/format.h>

#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

/// The case with its excitation amplitude scaled by s (force, unbalance or motion).
Case with_amplitude(const Case& c, double s) {
  Case out = c;
  out.excitation.force_amplitude_n *= s;
  out.excitation.unbalance_kg_m *= s;
  out.excitation.motion_amplitude_m *= s;
  return out;
}

bool is_impacting(const PeriodicOrbit& orbit) { return orbit.converged && orbit.events.impacts >= 1; }

struct Solver {
  const HarmonicOrbitOptions& options;
  PointScale scale;
  int solves = 0;

  bool exhausted() const { return solves >= options.max_newton_solves; }
  PeriodicOrbit solve(const Case& c, MachineState guess) {
    ++solves;
    guess.mode = consistent_contact_mode(c, guess.x);
    return find_periodic_orbit(c, guess, 1, scale, options.shooting);
  }
};

/// Continuation in the amplitude from the linear response (header comment, step 2).
std::optional<PeriodicOrbit> amplitude_continuation(const Case& c, Solver& solver, int& steps) {
  Case start_case = with_amplitude(c, solver.options.amplitude_start);
  start_case.initial.kind = InitialConditionKind::StaticEquilibrium;
  PeriodicOrbit current = solver.solve(start_case, initial_state(start_case));
  if (!current.converged) return std::nullopt;
  double s = solver.options.amplitude_start;
  double ds = std::min(0.125, 1.0 - s);
  steps = 1;
  while (s < 1.0 && !solver.exhausted()) {
    const double next = std::min(1.0, s + ds);
    PeriodicOrbit trial = solver.solve(with_amplitude(c, next), current.state);
    if (trial.converged) {
      current = std::move(trial);
      s = next;
      ++steps;
      ds = std::min(2.0 * ds, 0.25);
    } else {
      ds *= 0.5;
      if (ds < solver.options.min_amplitude_step) return std::nullopt;
    }
  }
  if (s < 1.0) return std::nullopt;
  return current;
}

}  // namespace

HarmonicOrbitResult find_harmonic_orbit(const Case& c, const std::vector<Attractor>& attractors,
                                        const HarmonicOrbitOptions& options,
                                        const std::vector<MachineState>& guesses) {
  HarmonicOrbitResult out;
  if (std::holds_alternative<NewtonRestitutionContact>(c.contact)) {
    out.how = "not sought: the rigid contact law has no peak force";
    return out;
  }
  if (!std::holds_alternative<ConstantMass>(c.load_mass)) {
    out.how = "not sought: a drifting load mass has no periodic orbit (freeze the mass)";
    return out;
  }
  const double omega = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
  Solver solver{options, PointScale{1e-3, 1e-3 * omega}};
  auto accept = [&](PeriodicOrbit orbit, std::string how) {
    out.found = true;
    out.max_impact_force_n = orbit.events.max_contact_force_n;
    out.orbit = std::move(orbit);
    out.how = std::move(how);
  };
  for (std::size_t i = 0; i < guesses.size() && !out.found && !solver.exhausted(); ++i) {
    PeriodicOrbit orbit = solver.solve(c, guesses[i]);
    if (is_impacting(orbit)) accept(std::move(orbit), "Newton from a neighbouring point's harmonic orbit");
  }
  int steps = 0;
  if (!out.found)
    if (std::optional<PeriodicOrbit> orbit = amplitude_continuation(c, solver, steps); orbit && is_impacting(*orbit))
      accept(std::move(*orbit), fmt::format("Newton along the excitation amplitude in {} steps", steps));
  for (std::size_t i = 0; i < attractors.size() && !out.found && !solver.exhausted(); ++i) {
    const RegimeReport& r = attractors[i].report;
    if (r.regime == RegimeClass::Diverged || r.regime == RegimeClass::Failed) continue;
    PeriodicOrbit orbit = solver.solve(c, r.end_state);
    if (is_impacting(orbit)) accept(std::move(orbit), fmt::format("Newton from attractor {}", i + 1));
  }
  if (!out.found) out.how = "no harmonic impacting orbit found (Newton along the amplitude and from the attractors)";
  out.newton_solves = solver.solves;
  return out;
}

}  // namespace vibroimpact
