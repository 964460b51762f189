// SPDX-License-Identifier: MIT
#pragma once
// The flow map and its Jacobian from the variational equations.
//
// Over n excitation periods from a state x0 at a stroboscopic instant, flow_sensitivity()
// integrates the machine together with Phi(t) = dx(t)/dx0:
//   inside a mode     Phi' = D_x f(t, x) Phi,                 Phi(t0) = I
//   at every switch   Phi+ = S Phi-   (S the saltation matrix of the switch: contact onset and
//                     release, restitution reset, stick start and release, spring stage,
//                     mass floor, mass-law breakpoint; src/analysis/variational_system.hpp)
// Phi(t0 + n T) restricted to the orbit coordinates is the Jacobian of P^n; at a periodic
// orbit of multiplicity k with n = k it is the monodromy matrix, whose eigenvalues are the
// Floquet multipliers. Its determinant obeys Liouville's formula,
//   det Phi = exp(integral of trace D_x f dt) * product over switches of det S,
// e.g. e^2 for each rigid impact of a ball on a kinematically driven table (both the position
// and the velocity deviation reverse with factor e).
#include <cstddef>
#include <limits>
#include <vector>
#include <Eigen/Dense>

#include "vibroimpact/integration/run_status.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/model/run_settings.hpp"
#include "vibroimpact/simulation/machine_state.hpp"

namespace vibroimpact {

/// What happened along a run, for continuation and reports: impacts, extreme forces, and
/// the margins whose vanishing is a grazing bifurcation.
struct OrbitEvents {
  int impacts = 0;                 // contact onsets (soft laws), rigid impacts and stick starts
  int stage_switches = 0;          // spring-stage crossings (engagements and releases)
  int stick_releases = 0;          // rigid law: sticking load lifting off
  double max_contact_force_n = 0.0;  // at located force peaks and step ends (rigid law: 0)
  double max_support_force_n = 0.0;  // at step ends and events
  /// Smallest relative approach velocity v2 - v1 at an impact, m/s (grazing: -> 0).
  double min_impact_velocity_mps = std::numeric_limits<double>::infinity();
  /// Smallest |v1| at a spring-stage crossing, m/s (a stage just touched: -> 0).
  double min_stage_speed_mps = std::numeric_limits<double>::infinity();
  /// Largest w1 - offset of the first extra spring stage over the run, m (< 0: never engaged;
  /// NaN without extra stages). Sampled at step ends and events.
  double max_stage_reach_m = std::numeric_limits<double>::quiet_NaN();
};

/// The state coordinates an orbit is solved for (kW1, kV1, kW2, kV2), only (kW2, kV2) when the
/// frame's motion is prescribed.
std::vector<std::size_t> orbit_coordinates(const Case& c);

struct FlowSensitivity {
  RunStatus status = RunStatus::Finished;
  MachineState final_state;                // x(t0 + n T)
  std::vector<MachineState> stroboscope;   // x(t0 + T), ..., x(t0 + n T)
  Eigen::MatrixXd jacobian;                // dx(t0 + n T)/dx0 over orbit_coordinates(c)
  OrbitEvents events;
  double log_volume_change = 0.0;          // sum over periods of log |det| of the period Jacobians
};

/// x0 -> x(t0 + periods T) and its Jacobian (header comment). `start` must be at a
/// stroboscopic instant. The Jacobian is integrated period by period (the product of the
/// period Jacobians), which keeps it representable over long runs.
FlowSensitivity flow_sensitivity(const Case& c, const MachineState& start, int periods,
                                 const SolverOptions& solver = {});

}  // namespace vibroimpact
