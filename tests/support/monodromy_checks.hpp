// SPDX-License-Identifier: MIT
// Shared pieces of the monodromy tests (monodromy_test, monodromy_rosenbrock_test): the cases
// they integrate and the scaled comparison of two Jacobians.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <variant>
#include <vector>

#include <Eigen/Dense>

#include "vibroimpact/analysis/monodromy.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact::testing {

/// Largest entry difference, each entry in the units of dx_i/dx_j scaled by omega, relative
/// to the largest scaled entry of b.
inline double scaled_difference(const Case& c, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const std::vector<std::size_t> coords = orbit_coordinates(c);
  const double omega = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
  auto unit = [&](Eigen::Index i) {
    const std::size_t k = coords[static_cast<std::size_t>(i)];
    return (k == kW1 || k == kW2) ? 1.0 : omega;
  };
  double worst = 0.0, largest = 0.0;
  for (Eigen::Index r = 0; r < a.rows(); ++r)
    for (Eigen::Index col = 0; col < a.cols(); ++col) {
      const double s = unit(col) / unit(r);
      worst = std::max(worst, std::abs(a(r, col) - b(r, col)) * s);
      largest = std::max(largest, std::abs(b(r, col)) * s);
    }
  return worst / largest;
}

/// The default machine with another contact law, started from its static equilibrium.
inline Case with_contact(ContactLaw law) {
  Case c;
  c.contact = law;
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  return c;
}

/// A state on the steady motion, at a stroboscopic instant (40 periods from rest).
inline MachineState steady_state_of(const Case& c, const SolverOptions& solver) {
  SimulateOptions so;
  so.solver = solver;
  so.output.timeseries = false;
  so.record_impacts = false;
  return simulate_from(c, initial_state(c), 40.0 * c.excitation.period_s(), so).final_state;
}

/// A of dx/dt = A x + b(t) for the machine in permanent Kelvin-Voigt contact, x = (w1, v1, w2,
/// v2) (gravity and forcing are in b): its monodromy over a period T is exp(A T).
inline Eigen::Matrix4d linear_system_matrix(const Case& c) {
  const auto& kv = std::get<KelvinVoigtContact>(c.contact);
  const double m1 = c.frame_mass_kg, m2 = initial_mass(c.load_mass);
  const double cs = c.support.base_stiffness_n_per_m, hs = c.support.damping_n_s_per_m;
  const double k = kv.stiffness_n_per_m, h = kv.damping_n_s_per_m;
  Eigen::Matrix4d a;
  a << 0, 1, 0, 0, (-cs - k) / m1, (-hs - h) / m1, k / m1, h / m1, 0, 0, 0, 1, k / m2, h / m2, -k / m2, -h / m2;
  return a;
}

}  // namespace vibroimpact::testing
