// SPDX-License-Identifier: MIT
#pragma once
// `sweep` under mpirun: what ranks other than 0 do, rank 0's start, and the load balance.
#include <atomic>

#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/distributed/work_pool.hpp"
#include "vibroimpact/output/distributed_sweep.hpp"
#include "vibroimpact/output/sweep_store.hpp"

namespace vibroimpact::cli {

/// A rank > 0: computes the units rank 0 hands out, writes nothing. Throws CLI::RuntimeError(2)
/// (no message: rank 0 reports it) when rank 0 could not start the study.
void run_sweep_worker_rank(const CaseFile& base, const SweepDefinition& def, unsigned threads,
                           const std::atomic<bool>* cancel);

/// Rank 0 opens its store with `open`; if that throws, the other ranks are released first (so
/// that they end instead of waiting for work), then the error goes on.
template <class OpenStore>
auto open_store_or_release_ranks(OpenStore open) {
  try {
    return open();
  } catch (...) {
    refuse_distributed_sweep_start();
    throw;
  }
}

/// The options of rank 0's run: those of the threaded run, records appended to `store` in
/// batches (one sync per batch).
DistributedSweepOptions distributed_options(const SweepRunOptions& run, SweepStore& store);

/// Prints the units and busy time of every rank (stdout).
void print_load_balance(const distributed::WorkPoolReport& load);

}  // namespace vibroimpact::cli
