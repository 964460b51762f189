// SPDX-License-Identifier: MIT
#pragma once
// What a run will cost before it starts: the fastest linear mode of each contact/support
// configuration of the machine against the largest step the solver may take, and from both
// the number of integration steps. An explicit method needs |lambda h| below its stability
// limit (about 3.3 for Dormand-Prince 5(4), 2.8 for RK4) whatever the tolerance, so a mode of
// rate lambda costs about duration * lambda / 3.3 steps; a stiff machine (contact stiffness
// 2e14 N/m, support damping 1e13 N s/m) then asks for 1e9 steps or more.
#include <string>

#include "vibroimpact/model/case.hpp"
#include "vibroimpact/model/run_settings.hpp"

namespace vibroimpact {

/// One linear mode  m s^2 + c s + k = 0  of a configuration of the machine.
struct ModeEstimate {
  std::string configuration;  // e.g. "the load pressed on the grid"
  std::string key;            // case-file key of the value that makes the mode fast
  double rate_per_s = 0.0;    // largest |s| of the mode, 1/s
};

struct RunCostEstimate {
  ModeEstimate fastest;          // the fastest mode over the configurations
  double largest_step_s = 0.0;   // solver.max_step, or period / 5 (RK4: its fixed step)
  double estimated_steps = 0.0;  // over [t_start, t_end], of `method`
  /// The method the run uses: solver.method, with auto resolved (resolved_method).
  IntegrationMethod method = IntegrationMethod::DormandPrince54;
  /// Steps Dormand-Prince would need for stability alone: duration * rate / 3.3, 1.
  double explicit_stability_steps = 0.0;
};

/// solver.method = "auto" picks rosenbrock when the explicit method would be stiff-limited:
/// its stability alone asks for more than this many steps and for more than
/// kAutoStabilityRatio times the steps the largest step allows.
inline constexpr double kAutoStiffSteps = 1e6;
inline constexpr double kAutoStabilityRatio = 10.0;

/// Modes: the frame on its support (all spring stages engaged), the load pressed on the grid
/// (soft laws; Hertz-type laws linearised at ten times the load's weight), with the smaller
/// of the load's initial and final masses.
/// For Rosenbrock (L-stable) the modes do not bound the step: the estimate is the count the
/// largest step allows, a lower bound (accuracy sets the rest; solver.max_steps bounds it).
RunCostEstimate estimate_run_cost(const Case& c, const SolverOptions& s, double duration_s);

/// The method a run of the case uses: solver.method, with auto resolved (kAutoStiffSteps).
IntegrationMethod resolved_method(const Case& c, const SolverOptions& s, double duration_s);

/// Why solver.method = "auto" chose cost.method (the estimate of an auto run over
/// `duration_s`): the fastest mode and its rate, the steps an explicit method needs for its
/// stability alone against those the largest step allows and the thresholds, e.g.
/// "dopri5: the fastest mode (the load pressed on the grid, contact.stiffness: 2.1e3 1/s)
/// needs about 6.4e3 explicit steps for stability over 10 s, not more than 1e6 ...".
std::string auto_method_reason(const RunCostEstimate& cost, double duration_s);

/// Throws InvalidCase naming the key when the run cannot be done within its bounds: the
/// largest step below solver.min_step (key excitation.frequency or solver.max_step), RK4's
/// fixed step beyond the stability limit of the fastest mode (solver.rk4_step), or more
/// estimated steps than solver.max_steps (the key of the fastest mode; the message names
/// solver.method = "rosenbrock" as the fix when the mode's stability sets the count).
void check_run_cost(const Case& c, const SolverOptions& s, double duration_s);

}  // namespace vibroimpact
