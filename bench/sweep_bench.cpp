// SPDX-License-Identifier: MIT
// Sweep benchmark (issue 3): the paper's dual-spring machine over support.offset 20-45 mm x
// support.extra_stiffness 1-30 C1 (C1 = 5280 kN/m), 64 x 64 points with 4 initial conditions
// each; transient up to 200 periods, 24 periods analysed, early stop once the map repeats.
//
// The full 4096-point map takes minutes, too long for a benchmark iteration, so each run
// measures a representative subset — every 8th point of the 64 x 64 grid in both directions
// (8 x 8 = 64 points spread over the whole plane, so its regime mix is that of the map) —
// and extrapolates: full_map_s = 4096 / points_per_s. Variants:
//   The case runs at rtol 1e-7 (and once at the library default 1e-8, for comparison).
//   threads 1 and 2 (scaling); early stop on and off (off: min_transient = max_transient and
//   no capture, every start runs the whole 200-period budget); capture of later starts by the
//   first start's attractor on and off; the 0-1 test on the transient's samples (the issue's
//   200 + 24 periods) or on 1000 extra periods (the library default for single analyses); and
//   the durable store (fsync per point).
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <time.h>
#include <unistd.h>

#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/output/sweep_store.hpp"

namespace {

using namespace vibroimpact;

constexpr double kC1 = 5.28e6;
constexpr int kGrid = 64;   // the full map
constexpr int kStride = 8;  // subset: every 8th point in both directions

/// rtol: the map runs at 1e-7 (its periodic classes on this subset match 1e-8 to one point of
/// 64, see docs/regimes-and-sweeps.md); 1e-8 is the library default, for comparison.
CaseFile paper_dual_spring(double rtol = 1e-7) {
  CaseFile c;  // defaults: the paper's machine, Kelvin-Voigt contact, 293 kN at 16 Hz
  c.machine.name = "paper machine, dual springs";
  c.machine.support = dual_spring(kC1, 6.0 * kC1, 0.030, 127680.0);
  c.solver.relative_tolerance = rtol;
  c.solver.absolute_tolerance_m = 1e-2 * rtol;
  c.output.timeseries = false;
  return c;
}

/// Values i = first, first + stride, ... of the 64-point grid from lo to hi.
std::vector<double> subset(double lo, double hi) {
  std::vector<double> v;
  for (int i = kStride / 2; i < kGrid; i += kStride) v.push_back(lo + (hi - lo) * i / (kGrid - 1));
  return v;
}

SweepDefinition paper_study(bool early_stop, int chaos_test_periods, bool capture) {
  SweepDefinition def;
  def.axes.push_back(SweepAxis{"support.offset", subset(0.020, 0.045), "support.offset=20mm:45mm:64 (every 8th)"});
  def.axes.push_back(
      SweepAxis{"support.extra_stiffness", subset(kC1, 30.0 * kC1), "support.extra_stiffness=1:30 C1 (every 8th)"});
  def.search.starts.random_starts = 2;  // zero, static equilibrium, 2 random: 4 starts
  def.search.regime.max_transient_periods = 200;
  def.search.regime.analysis_periods = 24;
  def.search.regime.chaos_test_periods = chaos_test_periods;
  if (!capture) def.search.regime.capture_tolerance = 0.0;
  if (!early_stop) def.search.regime.min_transient_periods = def.search.regime.max_transient_periods;
  return def;
}

/// CPU seconds of the whole process (all threads): on a shared machine, points per CPU second
/// is the rate that does not depend on what else runs.
double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void report(benchmark::State& state, const SweepDefinition& def, const SweepResults& r, double wall_s, double cpu_s) {
  const double points = static_cast<double>(def.point_count());
  state.counters["points"] = points;
  state.counters["points_per_s"] = points / wall_s;
  state.counters["points_per_cpu_s"] = points / cpu_s;
  state.counters["cpu_per_wall"] = cpu_s / wall_s;
  // Seconds for the full 64 x 64 map at this rate.
  state.counters["full_map_s"] = kGrid * kGrid * wall_s / points;
  std::map<std::string, int> classes;
  double transient = 0.0;
  int attractors = 0;
  for (const auto& p : r.points)
    for (const auto& a : p->attractors) {
      ++attractors;
      transient += a.transient_periods;
      ++classes[a.regime == RegimeClass::Periodic ? "k" + std::to_string(a.multiplicity) : to_string(a.regime)];
    }
  state.counters["mean_transient_periods"] = transient / std::max(attractors, 1);
  double irregular_starts = 0.0;
  for (const auto& p : r.points)
    for (const auto& a : p->attractors)
      if (a.regime == RegimeClass::Chaotic || a.regime == RegimeClass::QuasiPeriodic)
        irregular_starts += a.starts_reached;
  state.counters["irregular_start_share"] = irregular_starts / (points * 4.0);
  for (const auto& [name, n] : classes) state.counters["attr_" + name] = n;
}

void BM_PaperDualSpringMap(benchmark::State& state) {
  const unsigned threads = static_cast<unsigned>(state.range(0));
  const bool early_stop = state.range(1) != 0;
  const CaseFile c = paper_dual_spring(static_cast<double>(state.range(4)) / 1e9);
  const SweepDefinition def = paper_study(early_stop, static_cast<int>(state.range(2)), state.range(3) != 0);
  SweepRunOptions run;
  run.threads = threads;
  SweepResults r;
  double wall = 0.0, cpu = 0.0;
  for (auto _ : state) {
    const double c0 = process_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    r = run_sweep(c, def, SweepResults::empty_for(def), run);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += process_cpu_s() - c0;
    benchmark::DoNotOptimize(r.points.data());
  }
  report(state, def, r, wall / static_cast<double>(state.iterations()), cpu / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_PaperDualSpringMap)
    // chaos_periods 0: the 0-1 test on the transient's samples (the 200 + 24 periods);
    // 1000 is the library default for single-case analyses.
    // rtol_e9: the solver's relative tolerance in units of 1e-9.
    ->ArgNames({"threads", "early_stop", "chaos_periods", "capture", "rtol_e9"})
    ->Args({1, 1, 0, 1, 100})
    ->Args({2, 1, 0, 1, 100})
    ->Args({2, 0, 0, 0, 100})
    ->Args({2, 1, 0, 0, 100})
    ->Args({2, 1, 1000, 1, 100})
    ->Args({2, 1, 0, 1, 10})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

/// The same with every point appended to the durable store (write + fdatasync per point).
void BM_PaperDualSpringMapWithStore(benchmark::State& state) {
  const CaseFile c = paper_dual_spring();
  const SweepDefinition def = paper_study(true, 0, true);
  const auto file =
      std::filesystem::temp_directory_path() / ("vibroimpact_sweep_bench_" + std::to_string(getpid())) / "sweep.store";
  SweepResults r;
  double wall = 0.0, cpu = 0.0;
  for (auto _ : state) {
    const double c0 = process_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    SweepStore store = SweepStore::create(file, c, def, true);
    SweepRunOptions run;
    run.threads = 2;
    run.on_record = [&store](const SweepRecord& rec) { store.append(rec); };
    r = run_sweep(c, def, SweepResults::empty_for(def), run);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += process_cpu_s() - c0;
  }
  std::filesystem::remove_all(file.parent_path());
  report(state, def, r, wall / static_cast<double>(state.iterations()), cpu / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_PaperDualSpringMapWithStore)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace
