// SPDX-License-Identifier: MIT
#pragma once
// Lyapunov exponents of the impacting flow from the variational equations and the saltation
// matrices (analysis/monodromy.hpp), by Benettin's method with QR re-orthonormalisation
// (Benettin, Galgani, Giorgilli & Strelcyn, Meccanica 15, 1980): over each excitation period
// the period Jacobian J_n maps an orthonormal frame Q_{n-1}; J_n Q_{n-1} = Q_n R_n, and
//   lambda_i = (1 / (N T)) sum_n log |R_n(i, i)|,   i = 1..d (d = 4, or 2 for a prescribed frame)
// in 1/s, largest first. Their sum is the mean phase-volume contraction rate
// (1 / (N T)) sum_n log |det J_n|, each rigid impact contributing 2 log e.
#include <atomic>
#include <string>
#include <vector>

#include "vibroimpact/integration/run_status.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/model/run_settings.hpp"
#include "vibroimpact/simulation/machine_state.hpp"

namespace vibroimpact {

struct LyapunovOptions {
  SolverOptions solver{};      // the integrator's settings
  int transient_periods = 50;  // simulated (no variational equations) before averaging, 1
  int periods = 400;           // N, periods averaged over, 1
  /// Set to true (Ctrl-C, another thread): the averaging ends before its next period with
  /// RunStatus::Cancelled and no exponents.
  const std::atomic<bool>* cancel = nullptr;
};

struct LyapunovSpectrum {
  std::vector<double> exponents_per_s;  // largest first, 1/s
  double largest_per_s = 0.0;           // exponents_per_s[0], 1/s
  double volume_contraction_per_s = 0.0;  // (1 / (N T)) sum log |det J_n|, 1/s
  int periods = 0;                      // periods averaged over
  int impacts = 0;                      // impacts over those periods
  RunStatus status = RunStatus::Finished;
  std::string message;
};

/// The spectrum along the motion from `start` (constant or frozen mass).
LyapunovSpectrum lyapunov_exponents(const Case& c, const MachineState& start, const LyapunovOptions& options = {});

}  // namespace vibroimpact
