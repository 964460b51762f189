// SPDX-License-Identifier: MIT
#pragma once
// The harmonic (k = 1) impacting orbit of a machine, stable or not: the paper's reference for
// sigma = Fmax(k) / Fmax(1), "computed for each particular set of the design parameters".
// Inside the k = 3 and k = 4 regions no stable harmonic regime exists, but the harmonic orbit
// does, as an unstable one; Newton's method on P(x) = x (periodic_orbit.hpp) finds it by
//   1. a continuation in the excitation amplitude s A, s from amplitude_start to 1: at small
//      s the load never lifts off and the orbit is the linear forced response (Newton exact
//      from the static equilibrium); each step starts from the orbit of the step before,
//      halving the step where Newton fails. This is the harmonic branch connected to the
//      machine's linear response, whichever attractors a start set happens to find; else
//   2. from the states of the attractors found at the point.
// The orbit found is the reference only if it impacts (at least one impact per period).
#include <string>
#include <vector>

#include "vibroimpact/analysis/periodic_orbit.hpp"
#include "vibroimpact/analysis/regime.hpp"

namespace vibroimpact {

struct HarmonicOrbitOptions {
  ShootingOptions shooting = default_shooting();  // Newton's settings (its solver: the study's)
  double amplitude_start = 0.0625;                // s of the first continuation step, 1
  double min_amplitude_step = 1.0 / 512.0;        // smallest step in s before giving up, 1
  int max_newton_solves = 60;                     // budget of Newton solves over all guesses

  static ShootingOptions default_shooting() {
    ShootingOptions o;
    o.max_iterations = 12;
    o.tolerance = 1e-7;
    o.max_step = 0.5;
    return o;
  }
};

/// The default options with Newton's runs on the given integrator settings.
inline HarmonicOrbitOptions harmonic_orbit_options(const SolverOptions& solver) {
  HarmonicOrbitOptions o;
  o.shooting.solver = solver;
  return o;
}

struct HarmonicOrbitResult {
  bool found = false;  // a converged k = 1 orbit with impacts
  PeriodicOrbit orbit;
  double max_impact_force_n = 0.0;  // Fmax along the orbit (located force peaks), N
  int newton_solves = 0;
  std::string how;  // "from attractor 2", "amplitude continuation in 9 steps", or why not found
};

/// The harmonic orbit of `c` (constant mass; header comment). `attractors`: those found at
/// the same point, tried first as guesses. Rigid contact: not found (Fmax is not defined).
/// `guesses` (e.g. a neighbouring design's harmonic orbit) are tried first, one Newton solve
/// each; the first that converges to an impacting orbit is taken.
HarmonicOrbitResult find_harmonic_orbit(const Case& c, const std::vector<Attractor>& attractors,
                                        const HarmonicOrbitOptions& options = {},
                                        const std::vector<MachineState>& guesses = {});

}  // namespace vibroimpact
