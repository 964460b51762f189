// SPDX-License-Identifier: MIT
#include "sweep_ranks.hpp"

#include <cstdio>

#include <CLI/CLI.hpp>

namespace vibroimpact::cli {

void run_sweep_worker_rank(const CaseFile& base, const SweepDefinition& def, unsigned threads,
                           const std::atomic<bool>* cancel) {
  DistributedSweepOptions run;
  run.threads = threads;
  run.cancel = cancel;
  const DistributedSweepRun r = run_sweep_distributed(base, def, SweepResults{}, run);
  if (!r.started) throw CLI::RuntimeError(2);
}

DistributedSweepOptions distributed_options(const SweepRunOptions& run, SweepStore& store) {
  DistributedSweepOptions d;
  d.threads = run.threads;
  d.cancel = run.cancel;
  d.on_progress = run.on_progress;
  d.on_records = [&store](std::span<const SweepRecord> records) { store.append_all(records); };
  return d;
}

void print_load_balance(const distributed::WorkPoolReport& load) {
  std::size_t units = 0;
  double cpu_s = 0.0;
  for (const auto& r : load.ranks) {
    units += r.units;
    cpu_s += r.cpu_s;
  }
  std::printf("  load balance: %zu ranks, %zu units in %.2f s (longest unit %.3f s, CPU %.4f s per unit)\n",
              load.ranks.size(), units, load.wall_s, load.max_unit_s, units ? cpu_s / static_cast<double>(units) : 0.0);
  for (const auto& r : load.ranks) {
    // Busy share: compute time over the time the rank's threads were there to compute.
    const double available = load.wall_s * r.threads;
    std::printf("    rank %d: %u thread(s), %zu units, busy %.2f s (%.0f%%), CPU %.2f s\n", r.rank, r.threads, r.units,
                r.busy_s, available > 0 ? 100.0 * r.busy_s / available : 0.0, r.cpu_s);
  }
}

}  // namespace vibroimpact::cli
