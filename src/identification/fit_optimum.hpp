// SPDX-License-Identifier: MIT
#pragma once
// Private to identification/: the fit at its optimum: residuals, Jacobian, the fitted model
// channel by channel, cost and impacts.
#include <vector>

#include "fit_inputs.hpp"

namespace vibroimpact {

/// The model evaluated at the best scaled parameters.
struct FitOptimum {
  bool have_point = false;        // the simulation at the optimum ran
  SampledSimulation fitted;       // its motion at the measured times
  std::vector<double> residuals;  // m weighted residuals (when have_point)
  std::vector<double> jacobian;   // row-major m x n; empty when it could not be formed
};

/// Simulates at `best` (when `usable`: some start gave a usable fit) and forms the Jacobian
/// there with `scheme`.
FitOptimum evaluate_optimum(const ResidualModel& model, const DifferenceScheme& scheme, const std::vector<double>& best,
                            bool usable);

/// The data compared and the fitted model, channel by channel, with their rms and residual rms.
void record_channels(const IdentificationProblem& problem, const std::vector<UsedChannel>& channels,
                     const FitOptimum& optimum, IdentificationResult& result);

/// Cost, residual variance 2 cost / (m - n) and the contact onsets within the measured times
/// (one more run, counted in model.simulations). Only for an optimum that simulated.
void record_cost_and_impacts(const ResidualModel& model, const std::vector<double>& best, const FitOptimum& optimum,
                             IdentificationResult& result);

}  // namespace vibroimpact
