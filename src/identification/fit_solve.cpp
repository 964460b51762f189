// SPDX-License-Identifier: MIT
#include "fit_solve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include <fmt/format.h>
#include <glog/logging.h>

#include "fit_cost_function.hpp"
#include "vibroimpact/util/parallel_for.hpp"

namespace vibroimpact {
namespace {

/// Ceres logs its warnings through glog, which, never initialised, prints them raw to stderr
/// ("Logging before InitGoogleLogging() ...") even under --quiet. Initialised once, with every
/// message below FATAL dropped (so no log files either): the fit reports its own outcome.
void silence_solver_logging() {
  static std::once_flag once;
  std::call_once(once, [] {
    FLAGS_minloglevel = google::GLOG_FATAL;
    FLAGS_stderrthreshold = google::GLOG_FATAL;
    FLAGS_logtostderr = false;
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("vibroimpact");
  });
}

ceres::Solver::Options solver_options(const IdentificationOptions& o, std::size_t m, std::size_t n) {
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 2.0 * o.cost_tolerance / static_cast<double>(m - n);
  so.parameter_tolerance = o.parameter_tolerance;
  so.gradient_tolerance = o.gradient_tolerance;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  // The projected line search of a bounded problem: quadratic interpolation needs no
  // gradient at its trial points (cubic would cost n simulations more per trial).
  so.line_search_interpolation_type = ceres::QUADRATIC;
  return so;
}

std::vector<double> to_si(const std::vector<double>& x, const std::vector<double>& scales) {
  std::vector<double> si(x.size());
  for (std::size_t j = 0; j < x.size(); ++j) si[j] = x[j] * scales[j];
  return si;
}

}  // namespace

StartOutcome solve_from_start(const ResidualModel& model, const DifferenceScheme& scheme, const ScaledParameters& p,
                              std::vector<double> x, const IdentificationOptions& o) {
  const std::size_t n = model.parameter_count();
  StartOutcome out;
  out.start = to_si(x, p.scales);
  ceres::Problem cp;
  cp.AddResidualBlock(new SimulationCostFunction(model, scheme), nullptr, x.data());
  for (std::size_t j = 0; j < n; ++j) {
    if (std::isfinite(p.lower[j])) cp.SetParameterLowerBound(x.data(), static_cast<int>(j), p.lower[j]);
    if (std::isfinite(p.upper[j])) cp.SetParameterUpperBound(x.data(), static_cast<int>(j), p.upper[j]);
  }
  ceres::Solver::Summary summary;
  silence_solver_logging();
  ceres::Solve(solver_options(o, model.residual_count(), n), &cp, &summary);
  out.end = to_si(x, p.scales);
  out.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.usable = summary.termination_type != ceres::FAILURE && summary.termination_type != ceres::USER_FAILURE &&
               std::isfinite(summary.final_cost);
  out.cost = summary.final_cost;
  if (!out.usable && summary.num_successful_steps > 0) {
    // Ceres stopped on a failed evaluation but x is its last accepted point: still a candidate.
    std::vector<double> rr(model.residual_count());
    if (model.evaluate(x.data(), rr.data())) {
      out.usable = true;
      out.cost = 0.0;
      for (double v : rr) out.cost += 0.5 * v * v;
    }
  }
  if (!out.usable) out.cost = std::numeric_limits<double>::infinity();
  out.message = summary.message;
  return out;
}

std::vector<StartOutcome> solve_from_starts(const ResidualModel& model, const DifferenceScheme& scheme,
                                            const std::vector<PreparedParameter>& params, const ScaledParameters& p,
                                            const std::vector<std::vector<double>>& starts,
                                            const IdentificationOptions& o, int concurrent_starts) {
  std::vector<StartOutcome> outcomes(starts.size());
  std::mutex progress_mutex;
  parallel_for(starts.size(), static_cast<unsigned>(std::max(concurrent_starts, 1)), [&](std::size_t s) {
    StartOutcome& out = outcomes[s] = solve_from_start(model, scheme, p, starts[s], o);
    if (!o.progress) return;
    std::lock_guard lock(progress_mutex);
    o.progress(fmt::format("start {}/{}: {} after {} iterations, cost {:.6g}: {}", s + 1, starts.size(),
                           out.converged ? "converged" : (out.usable ? "not converged" : "failed"), out.iterations,
                           out.cost, format_values(params, out.end)));
  });
  return outcomes;
}

int best_start(const std::vector<StartOutcome>& starts) {
  int best = -1;
  for (std::size_t s = 0; s < starts.size(); ++s) {
    if (!starts[s].usable) continue;
    if (best < 0 || starts[s].cost < starts[static_cast<std::size_t>(best)].cost) best = static_cast<int>(s);
  }
  return best;
}

}  // namespace vibroimpact
