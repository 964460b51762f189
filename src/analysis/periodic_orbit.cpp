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

namespace {

/// dP^k/dx by forward differences around x (image = P^k(x)); nullopt when a run fails.
std::optional<Eigen::MatrixXd> difference_jacobian(const Case& c, const MachineState& x, const MachineState& image,
                                                   int k, const std::vector<std::size_t>& coords,
                                                   const PointScale& scale, const ShootingOptions& o,
                                                   int& periods_simulated) {
  const auto n = static_cast<Eigen::Index>(coords.size());
  Eigen::MatrixXd jacobian(n, n);
  const Eigen::VectorXd x0 = coordinates_of(x, coords);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double step = o.relative_perturbation * coordinate_scale(coords[static_cast<std::size_t>(j)], scale);
    Eigen::VectorXd xp = x0;
    xp[j] += step;
    const std::optional<MachineState> perturbed = flow_map(c, with_coordinates(c, x, coords, xp), k, nullptr, o.solver);
    periods_simulated += k;
    if (!perturbed) return std::nullopt;
    jacobian.col(j) = (coordinates_of(*perturbed, coords) - coordinates_of(image, coords)) / step;
  }
  return jacobian;
}

/// The stroboscopic points of a run from x: x and the first k - 1 images.
std::vector<StroboscopicPoint> orbit_points(const MachineState& x, const FlowSensitivity& run) {
  std::vector<StroboscopicPoint> points{stroboscopic_point(x)};
  for (std::size_t i = 0; i + 1 < run.stroboscope.size(); ++i) points.push_back(stroboscopic_point(run.stroboscope[i]));
  return points;
}

void set_multipliers(PeriodicOrbit& orbit) {
  orbit.floquet_multipliers = multipliers_of(orbit.monodromy);
  orbit.max_multiplier_modulus = 0.0;
  for (const auto& mu : orbit.floquet_multipliers)
    orbit.max_multiplier_modulus = std::max(orbit.max_multiplier_modulus, std::abs(mu));
  orbit.stable = orbit.converged && orbit.max_multiplier_modulus < 1.0;
}

}  // namespace

std::vector<std::complex<double>> multipliers_of(const Eigen::MatrixXd& monodromy) {
  std::vector<std::complex<double>> mu;
  if (monodromy.size() == 0) return mu;
  Eigen::EigenSolver<Eigen::MatrixXd> eigen(monodromy, false);
  for (Eigen::Index i = 0; i < monodromy.rows(); ++i) mu.push_back(eigen.eigenvalues()[i]);
  std::sort(mu.begin(), mu.end(), [](std::complex<double> a, std::complex<double> b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) > std::abs(b) : a.imag() > b.imag();
  });
  return mu;
}

std::string stability_verdict(const PeriodicOrbit& orbit) {
  if (!orbit.converged) return "not converged";
  if (orbit.stable) return "stable";
  const std::complex<double> mu = orbit.floquet_multipliers.front();  // largest modulus
  if (std::abs(mu.imag()) > 1e-9 * std::abs(mu)) return "unstable (complex pair outside the unit circle)";
  return mu.real() > 0.0 ? "unstable (saddle: a multiplier beyond +1)" : "unstable (flip: a multiplier beyond -1)";
}

PeriodicOrbit find_periodic_orbit(const Case& c, const MachineState& guess, int k, const PointScale& scale,
                                  const ShootingOptions& o) {
  PeriodicOrbit orbit;
  orbit.multiplicity = k;
  const std::vector<std::size_t> coords = orbit_coordinates(c);
  const auto n = static_cast<Eigen::Index>(coords.size());
  MachineState x = guess;
  auto fail = [&](const std::string& why) {
    orbit.state = x;
    orbit.message = why;
    return orbit;
  };
  for (int iteration = 0; iteration <= o.max_iterations; ++iteration) {
    const FlowSensitivity run = flow_sensitivity(c, x, k, o.solver);
    orbit.periods_simulated += k;
    if (run.status != RunStatus::Finished) return fail("the flow map failed (solver or divergence)");
    const MachineState& image = run.final_state;
    const Eigen::VectorXd x0 = coordinates_of(x, coords);
    const Eigen::VectorXd residual = coordinates_of(image, coords) - x0;
    orbit.residual = scaled_norm(residual, coords, scale);
    orbit.monodromy = run.jacobian;
    orbit.events = run.events;
    orbit.state = x;
    if (orbit.residual <= o.tolerance && iteration > 0) {
      orbit.converged = true;
      orbit.points = orbit_points(x, run);
      break;
    }
    if (iteration == o.max_iterations)
      return fail("no convergence in " + std::to_string(o.max_iterations) + " iterations (residual " +
                  std::to_string(orbit.residual) + ")");
    Eigen::MatrixXd jacobian = run.jacobian;
    if (o.jacobian == JacobianMethod::FiniteDifference) {
      const auto fd = difference_jacobian(c, x, image, k, coords, scale, o, orbit.periods_simulated);
      if (!fd) return fail("the flow map failed on a perturbed state");
      jacobian = *fd;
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
  set_multipliers(orbit);
  std::ostringstream s;
  s << "Newton on P^" << k << " converged in " << orbit.iterations << " iterations (residual " << orbit.residual
    << "), max |Floquet multiplier| " << orbit.max_multiplier_modulus << ": " << stability_verdict(orbit);
  orbit.message = s.str();
  return orbit;
}

}  // namespace vibroimpact
