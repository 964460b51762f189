// SPDX-License-Identifier: MIT
// Engine benchmark (issue 2): the paper's machine with the energy mass law over 120 s of
// machine time (~1900 impacts). Reports wall time, impacts per second and the peak-force
// error against a run at a 1000x tighter tolerance.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "vibroimpact/simulation/simulate.hpp"

namespace {

using namespace vibroimpact;

Case paper_energy_case() {
  Case c;  // defaults are the paper's machine (model/case.hpp)
  c.name = "paper machine, energy mass law";
  c.duration_s = 120.0;
  c.load_mass = EnergyDissipationMassLaw{5000.0, 2500.0, 4.9e-3};
  return c;
}

SimulateOptions run_options(double rtol, IntegrationMethod method = IntegrationMethod::DormandPrince54) {
  SimulateOptions o;
  o.solver.method = method;
  o.solver.relative_tolerance = rtol;
  o.solver.absolute_tolerance_m = rtol * 1e-2;
  o.output.timeseries = false;
  return o;
}

double max_peak_error(const SimulationResult& run, const SimulationResult& reference) {
  double worst = 0.0;
  const std::size_t n = std::min(run.impacts.size(), reference.impacts.size());
  for (std::size_t i = 0; i < n; ++i)
    worst = std::max(worst, std::abs(run.impacts[i].peak_force_n - reference.impacts[i].peak_force_n) /
                                reference.impacts[i].peak_force_n);
  return worst;
}

/// The 120 s case with `method` at rtol = Arg * 1e-9; the reference is dopri5 at 1e-3 rtol.
void run_paper_energy_law(benchmark::State& state, IntegrationMethod method) {
  const double rtol = static_cast<double>(state.range(0)) * 1e-9;  // Arg: rtol in units of 1e-9
  const Case c = paper_energy_case();
  const SimulateOptions options = run_options(rtol, method);
  const SimulationResult reference = simulate(c, run_options(rtol * 1e-3));
  SimulationResult run;
  for (auto _ : state) {
    run = simulate(c, options);
    benchmark::DoNotOptimize(run.max_contact_force_n);
  }
  state.counters["impacts"] = static_cast<double>(run.impacts.size());
  state.counters["impacts_per_s"] =
      benchmark::Counter(static_cast<double>(run.impacts.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["steps"] = static_cast<double>(run.stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(run.stats.rhs_evaluations);
  state.counters["peak_err"] = max_peak_error(run, reference);
  state.counters["impact_count_diff"] =
      std::abs(static_cast<double>(run.impacts.size()) - static_cast<double>(reference.impacts.size()));
  state.counters["final_mass_kg"] = run.final_mass_kg;
}
void BM_PaperEnergyLaw120s(benchmark::State& state) { run_paper_energy_law(state, IntegrationMethod::DormandPrince54); }
BENCHMARK(BM_PaperEnergyLaw120s)->Arg(1000)->Arg(100)->Arg(30)->Arg(10)->Unit(benchmark::kMillisecond);

void BM_PaperEnergyLaw120sDop853(benchmark::State& state) {
  run_paper_energy_law(state, IntegrationMethod::DormandPrince853);
}
BENCHMARK(BM_PaperEnergyLaw120sDop853)->Arg(1000)->Arg(300)->Arg(100)->Arg(30)->Unit(benchmark::kMillisecond);

// solver.method = "exact_flight": free flight in closed form, dop853 in contact.
void BM_PaperEnergyLaw120sExactFlight(benchmark::State& state) {
  run_paper_energy_law(state, IntegrationMethod::ExactFlight);
}
BENCHMARK(BM_PaperEnergyLaw120sExactFlight)->Arg(1000)->Arg(300)->Arg(100)->Arg(30)->Unit(benchmark::kMillisecond);

void BM_PaperRK4_10s(benchmark::State& state) {
  Case c = paper_energy_case();
  c.duration_s = 10.0;
  SimulateOptions options = run_options(1e-8);
  options.solver.method = IntegrationMethod::RungeKutta4;
  for (auto _ : state) benchmark::DoNotOptimize(simulate(c, options).max_contact_force_n);
}
BENCHMARK(BM_PaperRK4_10s)->Unit(benchmark::kMillisecond);

}  // namespace
