// SPDX-License-Identifier: MIT
// Identification benchmark (issue 5): fit of two contact coefficients (alpha_10, alpha_01 of
// the Taylor law) on 2 s of the paper machine's motion sampled at 2 kHz (w1, w2 with 10 um
// white noise; 8002 residuals), from a start 20 % / 20 % off the truth. Reports the wall
// time to converge, the number of simulations and iterations, and the recovered values'
// error in standard errors. Variants: model sampling (dense output / restart), finite
// differences (forward / central), threads, and three starts instead of one.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>

#include "vibroimpact/identification/identify.hpp"
#include "vibroimpact/identification/model_sampling.hpp"

namespace {

using namespace vibroimpact;

constexpr double kAlpha10 = 2e7, kAlpha01 = 127680.0, kAlpha20 = 1e9;

Case truth_case() {
  Case c;  // the paper machine (model/case.hpp) with the Taylor law
  c.name = "paper machine, Taylor law";
  TaylorSeriesContact law;
  law.alpha[1][0] = kAlpha10;
  law.alpha[0][1] = kAlpha01;
  law.alpha[2][0] = kAlpha20;
  c.contact = law;
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  c.duration_s = 2.0;
  return c;
}

/// 2 s at 2 kHz, w1 and w2 with 10 um noise (seeded, Box-Muller on std::mt19937).
const MeasuredData& measurement() {
  static const MeasuredData data = [] {
    std::vector<double> t;
    for (int k = 0; k <= 4000; ++k) t.push_back(k / 2000.0);
    SolverOptions tight;
    tight.relative_tolerance = 1e-12;
    tight.absolute_tolerance_m = 1e-14;
    const SampledSimulation s = sample_simulation(truth_case(), t, {SamplingMethod::Restart, 8.0, tight});
    MeasuredData d;
    d.source = "synthetic 2 s at 2 kHz";
    d.t_s = t;
    std::mt19937 gen(2024);
    for (MeasuredChannel ch : {MeasuredChannel::W1, MeasuredChannel::W2}) {
      d[ch] = s.motion[ch];
      for (double& v : d[ch]) {
        const double u1 = (static_cast<double>(gen()) + 1.0) / 4294967297.0;
        const double u2 = static_cast<double>(gen()) / 4294967296.0;
        v += 10e-6 * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
      }
    }
    return d;
  }();
  return data;
}

// Arguments: sampling (0 dense output, 1 restart), difference (0 forward, 1 central),
// threads, starts.
void BM_FitTwoContactCoefficients(benchmark::State& state) {
  IdentificationProblem p;
  p.base_case = truth_case();
  p.measured = measurement();
  p.noise_std = {10e-6, 10e-6, 0.0, 0.0, 0.0};
  p.parameters = {{"contact.alpha_10", 1.6e7, 1e6, 1e9}, {"contact.alpha_01", 1.5e5, 1e3, 1e7}};
  p.options.sampling.method = state.range(0) == 0 ? SamplingMethod::DenseOutput : SamplingMethod::Restart;
  p.options.finite_difference = state.range(1) == 0 ? FiniteDifference::Forward : FiniteDifference::Central;
  p.options.threads = static_cast<int>(state.range(2));
  p.options.starts = static_cast<int>(state.range(3));
  IdentificationResult r;
  for (auto _ : state) {
    r = identify(p);
    benchmark::DoNotOptimize(r.cost);
  }
  if (r.status != IdentificationStatus::Converged) state.SkipWithError(r.message.c_str());
  state.counters["simulations"] = static_cast<double>(r.simulations);
  state.counters["iterations"] = r.iterations;
  state.counters["ms_per_sim"] = 1e3 * r.wall_time_s / static_cast<double>(std::max(r.simulations, 1L));
  const auto& a10 = r.parameters[0];
  const auto& a01 = r.parameters[1];
  state.counters["alpha10_err_se"] = (a10.value - kAlpha10) / a10.standard_error;
  state.counters["alpha01_err_se"] = (a01.value - kAlpha01) / a01.standard_error;
  state.counters["alpha10_rel_se"] = a10.standard_error / a10.value;
  state.counters["alpha01_rel_se"] = a01.standard_error / a01.value;
}

BENCHMARK(BM_FitTwoContactCoefficients)
    ->ArgNames({"restart", "central", "threads", "starts"})
    ->Args({0, 0, 1, 1})
    ->Args({0, 0, 2, 1})
    ->Args({0, 1, 2, 1})
    ->Args({1, 0, 2, 1})
    ->Args({0, 0, 2, 3})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
