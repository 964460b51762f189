// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/periodic_orbit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <Eigen/Dense>

#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

constexpr std::array<std::size_t, 4> kCoordinates{kW1, kV1, kW2, kV2};

/// The coordinates the orbit is solved for: all four, or the load's two when the frame's
/// motion is prescribed (w1, v1 are then functions of time, not of the state).
std::vector<std::size_t> free_coordinates(const Case& c) {
  if (c.excitation.kind == ExcitationKind::PrescribedMotion) return {kW2, kV2};
  return {kCoordinates.begin(), kCoordinates.end()};
}

/// Scale of coordinate i (displacement or velocity).
double coordinate_scale(std::size_t i, const PointScale& s) {
  return i == kW1 || i == kW2 ? s.length_m : s.velocity_mps;
}

/// x with the free coordinates replaced, its contact mode made consistent with the new state.
MachineState with_coordinates(const Case& c, const MachineState& x, const std::vector<std::size_t>& coords,
                              const Eigen::VectorXd& values) {
  MachineState y = x;
  for (std::size_t j = 0; j < coords.size(); ++j) y.x[coords[j]] = values[static_cast<Eigen::Index>(j)];
  y.mode = consistent_contact_mode(c, y.x);
  return y;
}

Eigen::VectorXd coordinates_of(const MachineState& x, const std::vector<std::size_t>& coords) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(coords.size()));
  for (std::size_t j = 0; j < coords.size(); ++j) v[static_cast<Eigen::Index>(j)] = x.x[coords[j]];
  return v;
}

/// Scaled max-norm of a coordinate difference.
double scaled_norm(const Eigen::VectorXd& d, const std::vector<std::size_t>& coords, const PointScale& s) {
  double worst = 0.0;
  for (std::size_t j = 0; j < coords.size(); ++j)
    worst = std::max(worst, std::abs(d[static_cast<Eigen::Index>(j)]) / coordinate_scale(coords[j], s));
  return worst;
}

}  // namespace

std::optional<MachineState> flow_map(const Case& c, const MachineState& start, int periods,
                                     std::vector<StroboscopicPoint>* samples, const SolverOptions& solver) {
  const double period = c.excitation.period_s();
  const double t_end = start.t_s + periods * period;
  SimulateOptions so;
  so.solver = solver;
  so.output.timeseries = false;
  so.record_impacts = false;
  if (samples && periods > 1) {
    so.stroboscope_period_s = period;
    so.stroboscope_offset_s = start.t_s;
  }
  const SimulationResult r = simulate_from(c, start, t_end, so);
  if (samples) {
    samples->clear();
    samples->push_back(stroboscopic_point(start));
    for (const MachineState& s : r.stroboscope)
      if (s.t_s > start.t_s + 0.5 * period && s.t_s < t_end - 0.5 * period) samples->push_back(stroboscopic_point(s));
  }
  if (r.status != RunStatus::Finished) return std::nullopt;
  return r.final_state;
}

PeriodicOrbit find_periodic_orbit(const Case& c, const MachineState& guess, int k, const PointScale& scale,
                                  const ShootingOptions& o) {
  PeriodicOrbit orbit;
  orbit.multiplicity = k;
  const std::vector<std::size_t> coords = free_coordinates(c);
  const auto n = static_cast<Eigen::Index>(coords.size());
  MachineState x = guess;
  auto fail = [&](const std::string& why) {
    orbit.state = x;
    orbit.message = why;
    return orbit;
  };
  Eigen::MatrixXd jacobian(n, n);
  for (int iteration = 0; iteration <= o.max_iterations; ++iteration) {
    std::vector<StroboscopicPoint> points;
    const std::optional<MachineState> mapped = flow_map(c, x, k, &points, o.solver);
    orbit.periods_simulated += k;
    if (!mapped) return fail("the flow map failed (solver or divergence)");
    const MachineState& image = *mapped;
    const Eigen::VectorXd x0 = coordinates_of(x, coords);
    const Eigen::VectorXd residual = coordinates_of(image, coords) - x0;
    orbit.residual = scaled_norm(residual, coords, scale);
    if (orbit.residual <= o.tolerance && iteration > 0) {
      orbit.converged = true;
      orbit.state = x;
      orbit.points = std::move(points);
      break;
    }
    if (iteration == o.max_iterations)
      return fail("no convergence in " + std::to_string(o.max_iterations) + " iterations");
    // Forward-difference Jacobian of P^k, one k-period run per coordinate.
    for (Eigen::Index j = 0; j < n; ++j) {
      const double step = o.relative_perturbation * coordinate_scale(coords[static_cast<std::size_t>(j)], scale);
      Eigen::VectorXd xp = x0;
      xp[j] += step;
      const std::optional<MachineState> perturbed =
          flow_map(c, with_coordinates(c, x, coords, xp), k, nullptr, o.solver);
      orbit.periods_simulated += k;
      if (!perturbed) return fail("the flow map failed on a perturbed state");
      jacobian.col(j) = (coordinates_of(*perturbed, coords) - coordinates_of(image, coords)) / step;
    }
    const Eigen::MatrixXd a = jacobian - Eigen::MatrixXd::Identity(n, n);
    Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
    if (!lu.isInvertible()) return fail("J - I is singular (a multiplier at +1: fold)");
    Eigen::VectorXd dx = lu.solve(-residual);
    const double length = scaled_norm(dx, coords, scale);
    if (!std::isfinite(length)) return fail("the Newton step is not finite");
    if (length > o.max_step) dx *= o.max_step / length;
    x = with_coordinates(c, x, coords, x0 + dx);
    orbit.iterations = iteration + 1;
  }
  // The multipliers of the last Jacobian (taken one Newton step from the solution).
  Eigen::EigenSolver<Eigen::MatrixXd> eigen(jacobian, false);
  orbit.max_multiplier_modulus = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    orbit.floquet_multipliers.push_back(eigen.eigenvalues()[i]);
    orbit.max_multiplier_modulus = std::max(orbit.max_multiplier_modulus, std::abs(eigen.eigenvalues()[i]));
  }
  orbit.stable = orbit.max_multiplier_modulus < 1.0;
  std::ostringstream s;
  s << "Newton on P^" << k << " converged in " << orbit.iterations << " iterations (residual " << orbit.residual
    << "), max |Floquet multiplier| " << orbit.max_multiplier_modulus;
  orbit.message = s.str();
  return orbit;
}

}  // namespace vibroimpact
