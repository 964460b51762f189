// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/lyapunov.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "vibroimpact/analysis/monodromy.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

LyapunovSpectrum lyapunov_exponents(const Case& c, const MachineState& start, const LyapunovOptions& o) {
  LyapunovSpectrum out;
  const double period = c.excitation.period_s();
  SimulateOptions so;
  so.solver = o.solver;
  so.output.timeseries = false;
  so.record_impacts = false;
  const SimulationResult transient = simulate_from(c, start, start.t_s + o.transient_periods * period, so);
  if (transient.status != RunStatus::Finished) {
    out.status = transient.status;
    out.message = "the transient did not finish: " + transient.status_message;
    return out;
  }
  MachineState x = transient.final_state;
  const auto n = static_cast<Eigen::Index>(orbit_coordinates(c).size());
  Eigen::MatrixXd q = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd log_sum = Eigen::VectorXd::Zero(n);
  double log_volume = 0.0;
  for (int p = 0; p < o.periods; ++p) {
    if (o.cancel && o.cancel->load()) {
      out.status = RunStatus::Cancelled;
      out.message = fmt::format("cancelled in period {}", p + 1);
      return out;
    }
    const FlowSensitivity run = flow_sensitivity(c, x, 1, o.solver);
    if (run.status != RunStatus::Finished) {
      out.status = run.status;
      out.message = fmt::format("the variational run failed in period {}", p + 1);
      break;
    }
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(run.jacobian * q);
    const Eigen::MatrixXd r = qr.matrixQR().triangularView<Eigen::Upper>();
    q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
    for (Eigen::Index i = 0; i < n; ++i) log_sum[i] += std::log(std::abs(r(i, i)));
    log_volume += run.log_volume_change;
    out.impacts += run.events.impacts;
    x = run.final_state;
    ++out.periods;
  }
  if (out.periods == 0) return out;
  const double time = out.periods * period;
  for (Eigen::Index i = 0; i < n; ++i) out.exponents_per_s.push_back(log_sum[i] / time);
  std::sort(out.exponents_per_s.begin(), out.exponents_per_s.end(), std::greater<>());
  out.largest_per_s = out.exponents_per_s.front();
  out.volume_contraction_per_s = log_volume / time;
  if (out.message.empty())
    out.message = fmt::format("Benettin/QR over {} periods: largest exponent {:.4g} 1/s", out.periods, out.largest_per_s);
  return out;
}

}  // namespace vibroimpact
