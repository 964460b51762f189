// SPDX-License-Identifier: MIT
// identify() as its phases: the problem in the solver's terms (fit_inputs), the starts
// (fit_starts), one Ceres solve per start (fit_solve), the model at the optimum
// (fit_optimum), covariance and warnings (fit_covariance), the status (fit_status).
#include "vibroimpact/identification/identify.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include <fmt/format.h>

#include "fit_covariance.hpp"
#include "fit_inputs.hpp"
#include "fit_optimum.hpp"
#include "fit_solve.hpp"
#include "fit_starts.hpp"
#include "fit_status.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/identification/identification_option_fields.hpp"

namespace vibroimpact {

const char* to_string(IdentificationStatus s) {
  switch (s) {
    case IdentificationStatus::Converged: return "converged";
    case IdentificationStatus::NoConvergence: return "no_convergence";
    case IdentificationStatus::Failed: return "failed";
    case IdentificationStatus::LackOfFit: return "lack_of_fit";
  }
  return "unknown";
}

const char* to_string(IdentifiabilityIssue issue) {
  switch (issue) {
    case IdentifiabilityIssue::FlatDirection: return "flat_direction";
    case IdentifiabilityIssue::LargeStandardError: return "large_standard_error";
    case IdentifiabilityIssue::AtBound: return "at_bound";
    case IdentifiabilityIssue::StrongCorrelation: return "strong_correlation";
  }
  return "unknown";
}

bool IdentificationResult::identifiable(std::string_view key) const {
  for (const auto& w : warnings) {
    if (w.issue == IdentifiabilityIssue::StrongCorrelation) continue;
    if (std::find(w.keys.begin(), w.keys.end(), key) != w.keys.end()) return false;
  }
  return true;
}

void IdentificationOptions::validate() const {
  // The bounds are those of the field list (identification_option_fields.cpp): one list for
  // validation, the docs table and the design of the flags.
  validate_fields(identification_option_fields(), *this);
  if (velocity_estimate == VelocityEstimate::SavitzkyGolay) savitzky_golay.validate();
}

namespace {

/// Throws InputError when the data cannot support the fit: no more residuals than parameters.
void check_data_size(const IdentificationProblem& problem, std::size_t channels, std::size_t n) {
  const std::vector<double>& times = problem.measured.t_s;
  const std::size_t m = times.size() * channels;
  if (m <= n) throw InputError(fmt::format("identify: {} residual(s) for {} parameter(s): need more data", m, n));
}

/// The scaled parameters of the best start, or the given start when every start failed.
std::vector<double> best_parameters(const IdentificationResult& result, const ScaledParameters& p) {
  std::vector<double> best = p.first;
  if (result.best_start < 0) return best;
  const auto& b = result.starts[static_cast<std::size_t>(result.best_start)];
  for (std::size_t j = 0; j < best.size(); ++j) best[j] = b.end[j] / p.scales[j];
  return best;
}

/// The estimates at `best` (scaled), standard errors still NaN.
std::vector<ParameterEstimate> parameter_estimates(const std::vector<PreparedParameter>& params,
                                                   const ScaledParameters& p, const std::vector<double>& best,
                                                   const IdentificationOptions& o) {
  std::vector<ParameterEstimate> out;
  for (std::size_t j = 0; j < params.size(); ++j) {
    ParameterEstimate e;
    e.key = p.keys[j];
    e.unit = params[j].unit;
    e.value = best[j] * p.scales[j];
    e.standard_error = std::numeric_limits<double>::quiet_NaN();
    e.start = params[j].start;
    e.lower = params[j].lower;
    e.upper = params[j].upper;
    e.scale = p.scales[j];
    e.at_bound =
        std::abs(best[j] - p.lower[j]) <= o.bound_tolerance || std::abs(best[j] - p.upper[j]) <= o.bound_tolerance;
    out.push_back(std::move(e));
  }
  return out;
}

/// The record's start (MeasuredData::record_start_s): the model's t = 0, where the case's
/// initial conditions and the excitation's phase hold.
double record_start(const MeasuredData& data) { return data.record_start_s.value_or(data.t_s.front()); }

/// The problem with the measured times counted from the record's start, so that data logged
/// at t = 1e6 s are not simulated from 0 (memory and time growing with the clock's value).
IdentificationProblem from_record_start(const IdentificationProblem& problem) {
  IdentificationProblem shifted = problem;
  const double t0 = record_start(problem.measured);
  for (double& t : shifted.measured.t_s) t -= t0;
  shifted.measured.record_start_s = 0.0;
  return shifted;
}

}  // namespace

IdentificationResult identify(const IdentificationProblem& given) {
  validate(given.measured);
  if (record_start(given.measured) > given.measured.t_s.front())
    throw InputError(fmt::format("{}: measured times start at {} s, before the record's start {} s",
                                 given.measured.source, given.measured.t_s.front(), record_start(given.measured)));
  if (const double t0 = record_start(given.measured); t0 != 0.0) {
    // Fitted on the record's own clock, reported on the data's.
    IdentificationResult r = identify(from_record_start(given));
    for (MeasuredData* d : {&r.measured, &r.fitted}) {
      for (double& t : d->t_s) t += t0;
      d->record_start_s = t0;
    }
    return r;
  }
  const IdentificationProblem& problem = given;
  const auto wall_start = std::chrono::steady_clock::now();
  const IdentificationOptions& o = problem.options;
  o.validate();
  const std::vector<PreparedParameter> params = prepare_parameters(problem);
  const std::vector<UsedChannel> channels = prepare_channels(problem);
  check_data_size(problem, channels.size(), params.size());
  const ScaledParameters scaled = scale_parameters(params);
  const ResidualModel model(fit_case_at_start(problem, params), scaled.keys, scaled.scales, problem.measured.t_s,
                            channels, fit_sampling_options(o));

  // Starts: drawn up front, then solved concurrently, the rest of the threads on each
  // start's Jacobian.
  const std::vector<std::vector<double>> starts = draw_starts(o, scaled);
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = o.threads > 0 ? o.threads : hardware;
  const int concurrent_starts = std::min<int>(threads, static_cast<int>(starts.size()));
  DifferenceScheme scheme{o.finite_difference, o.relative_step, scaled.lower, scaled.upper,
                          std::max(1, threads / std::max(concurrent_starts, 1))};
  IdentificationResult result;
  result.starts = solve_from_starts(model, scheme, params, scaled, starts, o, concurrent_starts);
  for (const auto& s : result.starts) result.iterations += s.iterations;
  result.best_start = best_start(result.starts);

  const std::vector<double> best = best_parameters(result, scaled);
  result.fitted_case = problem.base_case;
  for (std::size_t j = 0; j < best.size(); ++j)
    set_case_value(result.fitted_case, scaled.keys[j], best[j] * scaled.scales[j]);
  result.parameters = parameter_estimates(params, scaled, best, o);
  result.residual_count = model.residual_count();

  // The model at the optimum, its Jacobian with all threads.
  scheme.threads = threads;
  const FitOptimum optimum = evaluate_optimum(model, scheme, best, result.best_start >= 0);
  record_channels(problem, channels, optimum, result);
  if (optimum.have_point) record_cost_and_impacts(model, best, optimum, result);
  estimate_covariance(optimum.jacobian, model.residual_count(), scaled, o, result);
  add_bound_warnings(result);

  const FitStatus status = fit_status(result, optimum.have_point, !optimum.jacobian.empty(), o.max_reduced_chi_square);
  result.status = status.status;
  result.message = status.message;
  result.simulations = model.simulations.load();
  result.failed_simulations = model.failures.load();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace vibroimpact
