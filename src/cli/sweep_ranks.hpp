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

/// Rank 0 of an MPI job: when it leaves scope before starting() was called (an error before
/// the work began: a refused store, a bad output folder), it releases the other ranks, which
/// would otherwise wait for work forever; they end with status 2, rank 0 reports the error.
class ReleaseRanksUnlessStarted {
 public:
  ReleaseRanksUnlessStarted() = default;
  ~ReleaseRanksUnlessStarted() {
    if (distributed::job().mpi && !started_) refuse_distributed_sweep_start();
  }
  ReleaseRanksUnlessStarted(const ReleaseRanksUnlessStarted&) = delete;
  ReleaseRanksUnlessStarted& operator=(const ReleaseRanksUnlessStarted&) = delete;
  /// Called just before run_sweep_distributed (which starts the other ranks itself).
  void starting() { started_ = true; }

 private:
  bool started_ = false;
};

/// The options of rank 0's run: those of the threaded run, records appended to `store` in
/// batches (one sync per batch).
DistributedSweepOptions distributed_options(const SweepRunOptions& run, SweepStore& store);

/// Prints the units and busy time of every rank (stdout).
void print_load_balance(const distributed::WorkPoolReport& load);

}  // namespace vibroimpact::cli
