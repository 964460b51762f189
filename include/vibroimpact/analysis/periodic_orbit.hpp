// SPDX-License-Identifier: MIT
#pragma once
// Periodic orbits by shooting on the stroboscopic flow map.
//
// P is the flow map over one excitation period, from a state at a stroboscopic instant to
// the state one period later (simulate_from). A k-periodic orbit is a fixed point of P^k:
//   F(x) = P^k(x) - x = 0,   x = (w1, v1, w2, v2)   (w2, v2 only when w1 is prescribed).
// Newton's method solves it: (J - I) dx = -F(x), with J = dP^k/dx from the variational
// equations and the saltation matrices of every mode switch (analysis/monodromy.hpp), or, as
// a cross-check, by forward differences (one extra k-period run per coordinate). Newton
// converges to unstable orbits as well as to stable ones. At the solution J is the monodromy
// matrix and its eigenvalues are the orbit's Floquet multipliers: the orbit is stable (an
// attractor) when all lie inside the unit circle. The map is only piecewise smooth (an impact
// that appears or vanishes under a perturbation is a grazing bifurcation); there J is not
// defined, Newton may not converge, and the result says so.
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "vibroimpact/analysis/monodromy.hpp"
#include "vibroimpact/analysis/period_detection.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/model/run_settings.hpp"
#include "vibroimpact/simulation/machine_state.hpp"

namespace vibroimpact {

/// How Newton's method gets dP^k/dx.
enum class JacobianMethod {
  Variational,       // variational equations with saltation matrices (one run per iteration)
  FiniteDifference,  // forward differences of P^k (n + 1 runs per iteration): a cross-check
};

struct ShootingOptions {
  SolverOptions solver{};  // the integrator's settings for every flow-map run
  JacobianMethod jacobian = JacobianMethod::Variational;
  int max_iterations = 6;
  double tolerance = 1e-5;              // scaled distance |P^k(x) - x| accepted as a fixed point
  double relative_perturbation = 1e-3;  // difference step, times the point scale
  /// Largest Newton step, scaled: a longer one leaves the region where the guess was good.
  double max_step = 0.1;
};

struct PeriodicOrbit {
  bool converged = false;
  int multiplicity = 0;                                   // k
  int iterations = 0;                                     // Newton iterations taken
  int periods_simulated = 0;                              // cost, in excitation periods
  double residual = 0.0;                                  // scaled |P^k(x) - x| at the returned state
  MachineState state;                                     // on the orbit, at a stroboscopic instant
  std::vector<StroboscopicPoint> points;                  // the k stroboscopic points, in time order
  Eigen::MatrixXd monodromy;                              // dP^k/dx at `state`, over orbit_coordinates
  std::vector<std::complex<double>> floquet_multipliers;  // eigenvalues of the monodromy matrix
  double max_multiplier_modulus = 0.0;
  bool stable = false;  // converged and every |multiplier| < 1
  OrbitEvents events;   // along the k periods from `state` (impacts, Fmax, grazing margins)
  std::string message;
};

/// "stable", "unstable (saddle: a multiplier beyond +1)", "unstable (flip: beyond -1)",
/// "unstable (complex pair outside the unit circle)" or "not converged".
std::string stability_verdict(const PeriodicOrbit& orbit);

/// Eigenvalues of a square matrix (Floquet multipliers of a monodromy matrix), sorted by
/// decreasing modulus.
std::vector<std::complex<double>> multipliers_of(const Eigen::MatrixXd& monodromy);

/// P^periods: the state `periods` excitation periods after `start` (which must be at a
/// stroboscopic instant), and in `samples` the start and the intermediate stroboscopic
/// points. nullopt when the run does not finish (solver failure or divergence). `solver`:
/// the integrator's settings.
std::optional<MachineState> flow_map(const Case& c, const MachineState& start, int periods,
                                     std::vector<StroboscopicPoint>* samples = nullptr,
                                     const SolverOptions& solver = {});

/// Newton's method on P^k(x) = x from `guess` (at a stroboscopic instant). The mass is
/// taken as it is in the case (freeze it first for a variable-mass law).
PeriodicOrbit find_periodic_orbit(const Case& c, const MachineState& guess, int k, const PointScale& scale,
                                  const ShootingOptions& options = {});

}  // namespace vibroimpact
