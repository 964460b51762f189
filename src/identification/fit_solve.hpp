// SPDX-License-Identifier: MIT
#pragma once
// Private to identification/: one Levenberg-Marquardt solve (Ceres) per start.
#include <vector>

#include "fit_inputs.hpp"
#include "fit_model.hpp"

namespace vibroimpact {

/// Solves from the scaled start `x0` within the scaled bounds. The outcome is in SI; an
/// unusable solve has cost +inf. A solve stopped on a failed evaluation after accepted steps
/// keeps its last accepted point when that point simulates.
StartOutcome solve_from_start(const ResidualModel& model, const DifferenceScheme& scheme, const ScaledParameters& p,
                              std::vector<double> x0, const IdentificationOptions& o);

/// Solves from every start, `concurrent_starts` at a time, each outcome reported as a line to
/// options.progress (serialised) when set.
std::vector<StartOutcome> solve_from_starts(const ResidualModel& model, const DifferenceScheme& scheme,
                                            const std::vector<PreparedParameter>& params, const ScaledParameters& p,
                                            const std::vector<std::vector<double>>& starts,
                                            const IdentificationOptions& o, int concurrent_starts);

/// The usable start with the lowest cost (ties: the first), or -1.
int best_start(const std::vector<StartOutcome>& starts);

}  // namespace vibroimpact
