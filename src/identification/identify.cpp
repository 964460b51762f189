// SPDX-License-Identifier: MIT
#include "vibroimpact/identification/identify.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include <ceres/ceres.h>
#include <Eigen/SVD>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/identification/model_sampling.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

const char* to_string(IdentificationStatus s) {
  switch (s) {
    case IdentificationStatus::Converged: return "converged";
    case IdentificationStatus::NoConvergence: return "no_convergence";
    case IdentificationStatus::Failed: return "failed";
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
  auto fail = [](std::string_view field, const std::string& why) {
    throw InputError(fmt::format("identification option {}: {}", field, why));
  };
  if (starts < 1) fail("starts", fmt::format("must be >= 1, got {}", starts));
  if (!(start_spread >= 0.0) || !std::isfinite(start_spread))
    fail("start_spread", fmt::format("must be finite and >= 0, got {}", start_spread));
  if (!(simulation_relative_tolerance > 0.0 && simulation_relative_tolerance < 1.0))
    fail("simulation_relative_tolerance", fmt::format("must be in (0, 1), got {}", simulation_relative_tolerance));
  if (!(simulation_absolute_tolerance_m > 0.0) || !std::isfinite(simulation_absolute_tolerance_m))
    fail("simulation_absolute_tolerance_m", fmt::format("must be > 0, got {}", simulation_absolute_tolerance_m));
  if (!(relative_step > 0.0 && relative_step < 0.1))
    fail("relative_step", fmt::format("must be in (0, 0.1), got {}", relative_step));
  if (max_iterations < 1) fail("max_iterations", fmt::format("must be >= 1, got {}", max_iterations));
  if (!(cost_tolerance > 0.0) || !std::isfinite(cost_tolerance))
    fail("cost_tolerance", fmt::format("must be finite and > 0, got {}", cost_tolerance));
  if (!(parameter_tolerance >= 0.0)) fail("parameter_tolerance", "must be >= 0");
  if (!(gradient_tolerance >= 0.0)) fail("gradient_tolerance", "must be >= 0");
  if (!(flat_direction_tolerance > 0.0 && flat_direction_tolerance < 1.0))
    fail("flat_direction_tolerance", fmt::format("must be in (0, 1), got {}", flat_direction_tolerance));
  if (!(max_relative_standard_error > 0.0))
    fail("max_relative_standard_error", fmt::format("must be > 0, got {}", max_relative_standard_error));
  if (!(max_correlation > 0.0 && max_correlation <= 1.0))
    fail("max_correlation", fmt::format("must be in (0, 1], got {}", max_correlation));
  if (!(bound_tolerance >= 0.0)) fail("bound_tolerance", "must be >= 0");
  if (threads < 0) fail("threads", fmt::format("must be >= 0, got {}", threads));
  if (velocity_estimate == VelocityEstimate::SavitzkyGolay) savitzky_golay.validate();
  if (!(sampling.oversampling >= 1.0) || !std::isfinite(sampling.oversampling))
    fail("sampling.oversampling", fmt::format("must be finite and >= 1, got {}", sampling.oversampling));
}

namespace {

/// Runs f(0), ..., f(count - 1) on up to `threads` threads (deterministic: each index is
/// independent; only the order of execution varies).
template <class F>
void parallel_for(std::size_t count, int threads, F&& f) {
  const std::size_t workers = std::min<std::size_t>(count, static_cast<std::size_t>(std::max(threads, 1)));
  if (workers <= 1) {
    for (std::size_t i = 0; i < count; ++i) f(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < count; i = next++) f(i);
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

/// Uniform double in [0, 1) from the 32-bit output of std::mt19937, whose sequence the standard
/// fixes (std::uniform_real_distribution is implementation-defined): same starts everywhere.
double uniform01(std::mt19937& gen) { return static_cast<double>(gen()) / 4294967296.0; }

/// One channel compared in the fit.
struct UsedChannel {
  MeasuredChannel channel;
  std::vector<double> measured;  // SI
  double sigma = 1.0;            // noise std, SI
  bool estimated = false;
  bool noise_estimated = false;
};

/// The weighted residuals as a function of the scaled parameters: the model of the fit.
/// Thread-safe: evaluate() only reads shared state (and counts in atomics).
class ResidualModel {
 public:
  ResidualModel(Case fit_case, std::vector<std::string> keys, std::vector<double> scales,
                std::vector<double> times, std::vector<UsedChannel> channels, SamplingOptions sampling)
      : case_(std::move(fit_case)), keys_(std::move(keys)), scales_(std::move(scales)),
        times_(std::move(times)), channels_(std::move(channels)), sampling_(sampling) {}

  std::size_t parameter_count() const { return keys_.size(); }
  std::size_t residual_count() const { return times_.size() * channels_.size(); }
  const std::vector<UsedChannel>& channels() const { return channels_; }
  const std::vector<double>& times() const { return times_; }
  const std::vector<double>& scales() const { return scales_; }

  /// The case at scaled parameters x (not validated).
  Case case_at(const double* x) const {
    Case c = case_;
    for (std::size_t j = 0; j < keys_.size(); ++j) set_case_value(c, keys_[j], x[j] * scales_[j]);
    return c;
  }

  /// Simulates at x; false when the case is invalid there or the run did not finish.
  bool sample(const double* x, SampledSimulation& out) const {
    ++simulations;
    try {
      out = sample_simulation(case_at(x), times_, sampling_);
    } catch (const InvalidCase&) {
      ++failures;
      return false;
    } catch (const InputError&) {
      ++failures;
      return false;
    }
    if (out.status != RunStatus::Finished) {
      ++failures;
      return false;
    }
    return true;
  }

  /// r[k * N + i] = (simulated - measured) / sigma_k for channel k at sample i.
  bool evaluate(const double* x, double* r) const {
    SampledSimulation s;
    if (!sample(x, s)) return false;
    const std::size_t n = times_.size();
    for (std::size_t k = 0; k < channels_.size(); ++k) {
      const auto& ch = channels_[k];
      const auto& sim = s.motion[ch.channel];
      for (std::size_t i = 0; i < n; ++i) {
        const double v = (sim[i] - ch.measured[i]) / ch.sigma;
        if (!std::isfinite(v)) { ++failures; return false; }
        r[k * n + i] = v;
      }
    }
    return true;
  }

  mutable std::atomic<long> simulations{0};
  mutable std::atomic<long> failures{0};

 private:
  Case case_;
  std::vector<std::string> keys_;
  std::vector<double> scales_;
  std::vector<double> times_;
  std::vector<UsedChannel> channels_;
  SamplingOptions sampling_;
};

/// Finite-difference settings of the Jacobian, in scaled parameters.
struct DifferenceScheme {
  FiniteDifference method = FiniteDifference::Forward;
  double relative_step = 1e-6;
  std::vector<double> lower, upper;  // scaled bounds
  int threads = 1;
};

/// Jacobian J (row-major m x n) of the residuals at x, whose residuals r0 are known.
/// Steps are one-sided inwards at a bound; a failed perturbed simulation is retried on the
/// other side. False when a column cannot be formed.
bool finite_difference_jacobian(const ResidualModel& model, const DifferenceScheme& scheme,
                                const double* x, const double* r0, double* jacobian) {
  const std::size_t n = model.parameter_count(), m = model.residual_count();
  struct Perturbation {
    std::size_t j;        // parameter perturbed
    double step;          // scaled step, signed
    bool central;         // one of a +h / -h pair
    std::vector<double> r{};
    bool ok = false;
  };
  std::vector<Perturbation> plan;
  for (std::size_t j = 0; j < n; ++j) {
    double h = scheme.relative_step * std::max(std::abs(x[j]), 1.0);
    const bool fits_up = x[j] + h <= scheme.upper[j], fits_down = x[j] - h >= scheme.lower[j];
    if (scheme.method == FiniteDifference::Central && fits_up && fits_down) {
      plan.push_back({j, h, true});
      plan.push_back({j, -h, true});
      continue;
    }
    if (!fits_up && fits_down) {
      h = -h;
    } else if (!fits_up && !fits_down) {
      // Bounds narrower than the step: half way to the farther bound.
      const double room_up = scheme.upper[j] - x[j], room_down = x[j] - scheme.lower[j];
      h = room_up >= room_down ? 0.5 * room_up : -0.5 * room_down;
    }
    plan.push_back({j, h, false});
  }
  auto run = [&](Perturbation& p) {
    std::vector<double> xp(x, x + n);
    xp[p.j] = x[p.j] + p.step;
    p.step = xp[p.j] - x[p.j];  // the step actually taken, after rounding
    p.r.resize(m);
    p.ok = p.step != 0.0 && model.evaluate(xp.data(), p.r.data());
  };
  parallel_for(plan.size(), scheme.threads, [&](std::size_t i) { run(plan[i]); });
  // A failed one-sided step is retried on the other side (e.g. a case invalid beyond the
  // start); a central pair with one failure falls back to the one-sided difference it has.
  for (auto& p : plan) {
    if (p.ok || p.central) continue;
    const double other = -p.step;
    if (x[p.j] + other > scheme.upper[p.j] || x[p.j] + other < scheme.lower[p.j]) continue;
    p.step = other;
    run(p);
  }
  for (std::size_t j = 0; j < n; ++j) {
    std::vector<const Perturbation*> done;
    for (const auto& p : plan)
      if (p.j == j && p.ok) done.push_back(&p);
    if (done.empty()) return false;
    for (std::size_t i = 0; i < m; ++i)
      jacobian[i * n + j] = done.size() == 2 ? (done[0]->r[i] - done[1]->r[i]) / (done[0]->step - done[1]->step)
                                             : (done[0]->r[i] - r0[i]) / done[0]->step;
  }
  return true;
}

/// Ceres cost function: one parameter block (the scaled parameters), all residuals.
class SimulationCostFunction final : public ceres::CostFunction {
 public:
  SimulationCostFunction(const ResidualModel& model, DifferenceScheme scheme)
      : model_(model), scheme_(std::move(scheme)) {
    set_num_residuals(static_cast<int>(model.residual_count()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(model.parameter_count()));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* x = parameters[0];
    const std::size_t n = model_.parameter_count(), m = model_.residual_count();
    // Ceres evaluates a point several times (for a bounded problem the projected line search
    // evaluates the candidate, then its cost is taken, then cost and Jacobian once the step
    // is accepted): keep the last point's residuals and Jacobian.
    if (!(cache_valid_ && std::equal(x, x + n, cache_x_.begin()))) {
      cache_valid_ = cache_has_jacobian_ = false;
      cache_r_.resize(m);
      if (!model_.evaluate(x, cache_r_.data())) return false;
      cache_x_.assign(x, x + n);
      cache_valid_ = true;
    }
    std::copy(cache_r_.begin(), cache_r_.end(), residuals);
    if (jacobians == nullptr || jacobians[0] == nullptr) return true;
    if (!cache_has_jacobian_) {
      cache_j_.resize(m * n);
      if (!finite_difference_jacobian(model_, scheme_, x, cache_r_.data(), cache_j_.data())) return false;
      cache_has_jacobian_ = true;
    }
    std::copy(cache_j_.begin(), cache_j_.end(), jacobians[0]);
    return true;
  }

 private:
  const ResidualModel& model_;
  DifferenceScheme scheme_;
  mutable bool cache_valid_ = false, cache_has_jacobian_ = false;
  mutable std::vector<double> cache_x_, cache_r_, cache_j_;
};

struct PreparedParameter {
  std::string key;
  std::string unit;
  double start, lower, upper, scale;
};

std::vector<PreparedParameter> prepare_parameters(const IdentificationProblem& p) {
  if (p.parameters.empty()) throw InputError("identify: no parameter to fit (give at least one key)");
  std::vector<PreparedParameter> out;
  std::set<std::string> seen;
  for (const auto& fp : p.parameters) {
    if (!seen.insert(fp.key).second) throw InputError(fmt::format("identify: key {} is listed twice", fp.key));
    if (find_case_key(fp.key) && is_run_setting_key(fp.key))
      throw InputError(fmt::format("{}: a run setting, not a property of the machine: it cannot be fitted", fp.key));
    const double current = get_case_value(p.base_case, fp.key);  // throws InvalidCase naming the key
    const KeyInfo* info = find_case_key(fp.key);
    if (info != nullptr && info->integer)
      throw InputError(fmt::format("{}: an integer setting cannot be fitted", fp.key));
    PreparedParameter q;
    q.key = fp.key;
    q.unit = si_unit(case_key_dimension(p.base_case, fp.key));
    q.start = fp.start.value_or(current);
    q.lower = fp.lower;
    q.upper = fp.upper;
    if (std::isnan(q.lower) || std::isnan(q.upper) || !(q.lower < q.upper))
      throw InputError(fmt::format("{}: lower bound {} must be below upper bound {}", fp.key, q.lower, q.upper));
    if (!std::isfinite(q.start))
      throw InputError(fmt::format("{}: start value {} is not finite", fp.key, q.start));
    if (q.start < q.lower || q.start > q.upper)
      throw InputError(fmt::format("{}: start value {} {} is outside the bounds [{}, {}]", fp.key, q.start, q.unit,
                                   q.lower, q.upper));
    if (fp.scale < 0.0 || !std::isfinite(fp.scale))
      throw InputError(fmt::format("{}: scale {} must be finite and >= 0", fp.key, fp.scale));
    q.scale = fp.scale;
    if (q.scale == 0.0) q.scale = std::abs(q.start);
    if (q.scale == 0.0) {
      for (double b : {q.lower, q.upper})
        if (std::isfinite(b)) q.scale = std::max(q.scale, std::abs(b));
    }
    if (q.scale == 0.0)
      throw InputError(fmt::format("{}: the start value is 0 and there are no bounds: give a scale (its typical "
                                   "magnitude, {}) or a non-zero start", fp.key, q.unit));
    out.push_back(std::move(q));
  }
  return out;
}

std::vector<UsedChannel> prepare_channels(const IdentificationProblem& p) {
  const auto& o = p.options;
  const auto& data = p.measured;
  std::vector<UsedChannel> out;
  for (MeasuredChannel ch : kMeasuredChannels) {
    const std::size_t k = channel_index(ch);
    if (!o.use_channel[k]) continue;
    UsedChannel u{ch, {}, 0.0, false, false};
    double derived_sigma_gain = 0.0;
    if (data.has(ch)) {
      u.measured = data[ch];
    } else if (const auto w = displacement_of(ch);
               w && o.velocity_estimate == VelocityEstimate::SavitzkyGolay && data.has(*w) &&
               o.use_channel[channel_index(*w)]) {
      const SmoothedDerivative d = savitzky_golay_derivative(data.t_s, data[*w], o.savitzky_golay);
      u.measured = d.derivative;
      u.estimated = true;
      double sum = 0.0;
      for (double g : d.noise_gain) sum += g * g;
      derived_sigma_gain = std::sqrt(sum / static_cast<double>(d.noise_gain.size()));
    } else {
      continue;
    }
    const double given = p.noise_std[k];
    if (!(given >= 0.0) || !std::isfinite(given))
      throw InputError(fmt::format("identify: noise std of {} must be finite and >= 0, got {}", channel_name(ch), given));
    if (given > 0.0) {
      u.sigma = given;
    } else {
      u.noise_estimated = true;
      if (u.estimated) {
        const auto w = *displacement_of(ch);
        const double sw = p.noise_std[channel_index(w)] > 0.0 ? p.noise_std[channel_index(w)]
                                                               : estimate_noise_std(data.t_s, data[w]);
        u.sigma = sw * derived_sigma_gain;
      } else {
        u.sigma = estimate_noise_std(data.t_s, u.measured);
      }
      // Noise-free data (synthetic, or a constant mass): fall back to a tiny fraction of the
      // signal, so the weights stay finite.
      double peak = 0.0;
      for (double v : u.measured) peak = std::max(peak, std::abs(v));
      u.sigma = std::max(u.sigma, 1e-9 * std::max(peak, 1e-300));
    }
    out.push_back(std::move(u));
  }
  if (out.empty()) {
    std::string have;
    for (MeasuredChannel ch : data.channels()) have += std::string(have.empty() ? "" : ", ") + std::string(channel_name(ch));
    throw InputError(fmt::format("identify: no channel to fit (measured: {}; check the channels selected)",
                                 have.empty() ? "none" : have));
  }
  return out;
}

std::string format_values(const std::vector<PreparedParameter>& ps, const std::vector<double>& si) {
  std::string s;
  for (std::size_t j = 0; j < ps.size(); ++j)
    s += fmt::format("{}{} = {:.6g} {}", j ? ", " : "", ps[j].key, si[j], ps[j].unit);
  return s;
}

}  // namespace

IdentificationResult identify(const IdentificationProblem& problem) {
  const auto wall_start = std::chrono::steady_clock::now();
  const IdentificationOptions& o = problem.options;
  o.validate();
  validate(problem.measured);
  const std::vector<PreparedParameter> params = prepare_parameters(problem);
  const std::vector<UsedChannel> channels = prepare_channels(problem);
  const std::size_t n = params.size();
  const std::vector<double>& times = problem.measured.t_s;
  if (times.front() < 0.0)
    throw InputError(fmt::format("{}: measured times start at {} s; the simulation starts at t = 0",
                                 problem.measured.source, times.front()));
  const std::size_t m = times.size() * channels.size();
  if (m <= n)
    throw InputError(fmt::format("identify: {} residual(s) for {} parameter(s): need more data", m, n));

  // The case the fit simulates: the base case at the start values, with tight solver settings.
  Case fit_case = problem.base_case;
  SamplingOptions sampling = o.sampling;
  sampling.solver = o.solver;
  sampling.solver.relative_tolerance = o.simulation_relative_tolerance;
  sampling.solver.absolute_tolerance_m = o.simulation_absolute_tolerance_m;
  fit_case.duration_s = std::max(times.back(), 1e-9);
  for (const auto& q : params) set_case_value(fit_case, q.key, q.start);
  validate(fit_case);  // bad start values are user input: throw here, not inside the solver
  validate(sampling.solver);

  std::vector<std::string> keys;
  std::vector<double> scales, lower, upper, first(n);
  for (std::size_t j = 0; j < n; ++j) {
    keys.push_back(params[j].key);
    scales.push_back(params[j].scale);
    lower.push_back(params[j].lower / params[j].scale);
    upper.push_back(params[j].upper / params[j].scale);
    first[j] = params[j].start / params[j].scale;
  }
  ResidualModel model(fit_case, keys, scales, times, channels, sampling);

  // Starts, scaled; drawn up front so they do not depend on the threads.
  std::vector<std::vector<double>> starts{first};
  std::mt19937 gen(o.seed);
  for (int s = 1; s < o.starts; ++s) {
    std::vector<double> x(n);
    for (std::size_t j = 0; j < n; ++j) {
      const double u = uniform01(gen);
      const double lo = lower[j], hi = upper[j];
      if (o.starts_within_bounds && std::isfinite(lo) && std::isfinite(hi)) {
        x[j] = (lo > 0.0 && hi / lo > 10.0) ? lo * std::pow(hi / lo, u) : lo + (hi - lo) * u;
      } else if (first[j] != 0.0) {
        x[j] = first[j] * std::exp(std::log1p(o.start_spread) * (2.0 * u - 1.0));
      } else {
        x[j] = o.start_spread * (2.0 * u - 1.0);
      }
      x[j] = std::clamp(x[j], lo, hi);
    }
    starts.push_back(std::move(x));
  }

  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = o.threads > 0 ? o.threads : hardware;
  const int concurrent_starts = std::min<int>(threads, static_cast<int>(starts.size()));
  DifferenceScheme scheme{o.finite_difference, o.relative_step, lower, upper,
                          std::max(1, threads / std::max(concurrent_starts, 1))};

  IdentificationResult result;
  result.starts.resize(starts.size());
  std::mutex progress_mutex;
  auto report = [&](const std::string& line) {
    if (!o.progress) return;
    std::lock_guard lock(progress_mutex);
    o.progress(line);
  };

  auto solve_start = [&](std::size_t s) {
    StartOutcome& out = result.starts[s];
    std::vector<double> x = starts[s];
    out.start.resize(n);
    for (std::size_t j = 0; j < n; ++j) out.start[j] = x[j] * scales[j];
    ceres::Problem cp;
    cp.AddResidualBlock(new SimulationCostFunction(model, scheme), nullptr, x.data());
    for (std::size_t j = 0; j < n; ++j) {
      if (std::isfinite(lower[j])) cp.SetParameterLowerBound(x.data(), static_cast<int>(j), lower[j]);
      if (std::isfinite(upper[j])) cp.SetParameterUpperBound(x.data(), static_cast<int>(j), upper[j]);
    }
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
    ceres::Solver::Summary summary;
    ceres::Solve(so, &cp, &summary);
    out.end.resize(n);
    for (std::size_t j = 0; j < n; ++j) out.end[j] = x[j] * scales[j];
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
    report(fmt::format("start {}/{}: {} after {} iterations, cost {:.6g}: {}", s + 1, starts.size(),
                       out.converged ? "converged" : (out.usable ? "not converged" : "failed"), out.iterations,
                       out.cost, format_values(params, out.end)));
  };
  parallel_for(starts.size(), concurrent_starts, solve_start);

  for (std::size_t s = 0; s < result.starts.size(); ++s) {
    result.iterations += result.starts[s].iterations;
    if (!result.starts[s].usable) continue;
    if (result.best_start < 0 || result.starts[s].cost < result.starts[static_cast<std::size_t>(result.best_start)].cost)
      result.best_start = static_cast<int>(s);
  }

  // Parameters at the best start (or the given starts when every start failed).
  std::vector<double> best = first;
  if (result.best_start >= 0) {
    const auto& b = result.starts[static_cast<std::size_t>(result.best_start)];
    for (std::size_t j = 0; j < n; ++j) best[j] = b.end[j] / scales[j];
  }
  result.fitted_case = problem.base_case;
  for (std::size_t j = 0; j < n; ++j) set_case_value(result.fitted_case, keys[j], best[j] * scales[j]);
  for (std::size_t j = 0; j < n; ++j) {
    ParameterEstimate e;
    e.key = keys[j];
    e.unit = params[j].unit;
    e.value = best[j] * scales[j];
    e.standard_error = std::numeric_limits<double>::quiet_NaN();
    e.start = params[j].start;
    e.lower = params[j].lower;
    e.upper = params[j].upper;
    e.scale = scales[j];
    e.at_bound = std::abs(best[j] - lower[j]) <= o.bound_tolerance || std::abs(best[j] - upper[j]) <= o.bound_tolerance;
    result.parameters.push_back(std::move(e));
  }
  result.residual_count = m;

  // Residuals and Jacobian at the optimum.
  std::vector<double> r(m), jac(m * n);
  SampledSimulation fitted;
  const bool have_point = result.best_start >= 0 && model.sample(best.data(), fitted);
  bool have_jacobian = false;
  if (have_point) {
    const std::size_t N = times.size();
    for (std::size_t k = 0; k < channels.size(); ++k)
      for (std::size_t i = 0; i < N; ++i)
        r[k * N + i] = (fitted.motion[channels[k].channel][i] - channels[k].measured[i]) / channels[k].sigma;
    DifferenceScheme final_scheme = scheme;
    final_scheme.threads = threads;
    have_jacobian = finite_difference_jacobian(model, final_scheme, best.data(), r.data(), jac.data());
  }

  // The data compared and the fitted model, channel by channel.
  result.measured.source = problem.measured.source;
  result.measured.t_s = times;
  result.fitted.source = problem.base_case.name;
  result.fitted.t_s = times;
  for (std::size_t k = 0; k < channels.size(); ++k) {
    const auto& ch = channels[k];
    ChannelResidual cr;
    cr.channel = ch.channel;
    cr.estimated = ch.estimated;
    cr.noise_estimated = ch.noise_estimated;
    cr.samples = times.size();
    cr.noise_std = ch.sigma;
    double mean = 0.0;
    for (double v : ch.measured) mean += v;
    mean /= static_cast<double>(ch.measured.size());
    double ss = 0.0, sr = 0.0;
    for (std::size_t i = 0; i < times.size(); ++i) {
      ss += (ch.measured[i] - mean) * (ch.measured[i] - mean);
      if (have_point) sr += (r[k * times.size() + i] * ch.sigma) * (r[k * times.size() + i] * ch.sigma);
    }
    cr.rms_measured = std::sqrt(ss / static_cast<double>(times.size()));
    cr.rms_residual = have_point ? std::sqrt(sr / static_cast<double>(times.size()))
                                 : std::numeric_limits<double>::quiet_NaN();
    result.channels.push_back(cr);
    result.measured[ch.channel] = ch.measured;
    if (have_point) result.fitted[ch.channel] = fitted.motion[ch.channel];
  }

  if (have_point) {
    double cost = 0.0;
    for (double v : r) cost += 0.5 * v * v;
    result.cost = cost;
    result.residual_variance = 2.0 * cost / static_cast<double>(m - n);
    // Impacts in the window: one run with the event-located contact onsets.
    Case c = model.case_at(best.data());
    c.duration_s = times.back();
    SimulateOptions so;
    so.solver = sampling.solver;
    so.output.timeseries = false;
    const SimulationResult run = simulate(c, so);
    ++model.simulations;
    for (const auto& imp : run.impacts)
      if (imp.onset_s >= times.front() && imp.onset_s <= times.back()) ++result.impacts_in_window;
  }

  result.covariance = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n),
                                                std::numeric_limits<double>::quiet_NaN());
  result.correlation = result.covariance;
  if (have_jacobian) {
    // Covariance of the scaled parameters: s^2 (J^T J)^+ by the SVD J = U S V^T, dropping the
    // directions whose singular value is below flat_direction_tolerance of the largest.
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
        jac.data(), static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(n));
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
    const Eigen::VectorXd sv = svd.singularValues();
    const Eigen::MatrixXd V = svd.matrixV();
    const double smax = sv.size() > 0 ? sv(0) : 0.0;
    Eigen::MatrixXd cov_scaled = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    std::vector<bool> undetermined(n, false);
    for (Eigen::Index k = 0; k < sv.size(); ++k) {
      const double rel = smax > 0.0 ? sv(k) / smax : 0.0;
      result.relative_singular_values.push_back(rel);
      if (rel > o.flat_direction_tolerance) {
        cov_scaled += V.col(k) * V.col(k).transpose() / (sv(k) * sv(k));
        continue;
      }
      // A flat direction: name the keys that take part in it.
      IdentificationWarning w;
      w.issue = IdentifiabilityIssue::FlatDirection;
      std::string combo;
      for (std::size_t j = 0; j < n; ++j) {
        const double comp = V(static_cast<Eigen::Index>(j), k);
        if (std::abs(comp) < 0.1) continue;
        undetermined[j] = true;
        w.keys.push_back(keys[j]);
        combo += fmt::format("{}{:+.3f} {}", combo.empty() ? "" : " ", comp, keys[j]);
      }
      w.message = fmt::format("the data do not determine {}: the mismatch is flat along ({}) in scaled "
                              "parameters (relative singular value {:.2g} < {:.2g}); its standard error is unbounded",
                              fmt::join(w.keys, ", "), combo, rel, o.flat_direction_tolerance);
      result.warnings.push_back(std::move(w));
    }
    cov_scaled *= result.residual_variance;
    for (std::size_t a = 0; a < n; ++a) {
      for (std::size_t b = 0; b < n; ++b) {
        const auto ia = static_cast<Eigen::Index>(a), ib = static_cast<Eigen::Index>(b);
        if (undetermined[a] || undetermined[b]) {
          result.covariance(ia, ib) = a == b ? std::numeric_limits<double>::infinity()
                                             : std::numeric_limits<double>::quiet_NaN();
        } else {
          result.covariance(ia, ib) = cov_scaled(ia, ib) * scales[a] * scales[b];
        }
      }
    }
    for (std::size_t a = 0; a < n; ++a) {
      const auto ia = static_cast<Eigen::Index>(a);
      result.parameters[a].standard_error = std::sqrt(result.covariance(ia, ia));
      for (std::size_t b = 0; b < n; ++b) {
        const auto ib = static_cast<Eigen::Index>(b);
        if (undetermined[a] || undetermined[b]) continue;
        const double d = std::sqrt(cov_scaled(ia, ia) * cov_scaled(ib, ib));
        result.correlation(ia, ib) = a == b ? 1.0 : (d > 0.0 ? cov_scaled(ia, ib) / d : std::numeric_limits<double>::quiet_NaN());
      }
    }
    for (std::size_t j = 0; j < n; ++j) {
      const auto& e = result.parameters[j];
      if (undetermined[j]) continue;
      const double reference = std::max(std::abs(e.value), e.scale);
      if (e.standard_error > o.max_relative_standard_error * reference) {
        result.warnings.push_back(
            {IdentifiabilityIssue::LargeStandardError, {e.key},
             fmt::format("{} = {:.6g} +- {:.3g} {}: the standard error is {:.3g} times max(|value|, scale) = {:.3g} "
                         "(limit {:.3g}): the data hardly determine it", e.key, e.value, e.standard_error, e.unit,
                         e.standard_error / reference, reference, o.max_relative_standard_error)});
      }
    }
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) {
        const double rho = result.correlation(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
        if (std::isfinite(rho) && std::abs(rho) > o.max_correlation)
          result.warnings.push_back(
              {IdentifiabilityIssue::StrongCorrelation, {keys[a], keys[b]},
               fmt::format("{} and {} are correlated (rho = {:.4f}): the data determine mainly a combination of them",
                           keys[a], keys[b], rho)});
      }
  }
  for (const auto& e : result.parameters) {
    if (!e.at_bound) continue;
    const bool low = std::abs(e.value - e.lower) <= std::abs(e.value - e.upper);
    result.warnings.push_back(
        {IdentifiabilityIssue::AtBound, {e.key},
         fmt::format("{} = {:.6g} {} is at its {} bound: the optimum may lie beyond it, and its standard error "
                     "treats it as free", e.key, e.value, e.unit, low ? "lower" : "upper")});
  }

  if (result.best_start < 0 || !have_point) {
    result.status = IdentificationStatus::Failed;
    result.message = result.best_start < 0
        ? fmt::format("no start produced a usable fit (first start: {})", result.starts.front().message)
        : "the simulation at the best parameters failed";
  } else if (result.starts[static_cast<std::size_t>(result.best_start)].converged) {
    result.status = IdentificationStatus::Converged;
    result.message = fmt::format("converged (start {} of {}): {}", result.best_start + 1, result.starts.size(),
                                 result.starts[static_cast<std::size_t>(result.best_start)].message);
  } else {
    result.status = IdentificationStatus::NoConvergence;
    result.message = fmt::format("best start ({} of {}) did not converge: {}", result.best_start + 1,
                                 result.starts.size(), result.starts[static_cast<std::size_t>(result.best_start)].message);
  }
  if (have_point && !have_jacobian) result.message += "; the Jacobian at the optimum could not be formed (no covariance)";
  result.simulations = model.simulations.load();
  result.failed_simulations = model.failures.load();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace vibroimpact
