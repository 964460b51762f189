// SPDX-License-Identifier: MIT
#pragma once
// A parameter study over the ranks of an MPI job (distributed/work_pool.hpp): the units of
// work (points, bifurcation branches) are handed out by rank 0 one at a time; every record a
// unit produces travels to rank 0 as its store line (sweep_store.hpp: exact doubles and a
// checksum), where it is checked, handed to on_records (the one writer: rank 0 appends it
// to its store) and filed by its index. The results are therefore those of run_sweep() for
// any rank and thread count, and a killed rank loses only the units it had in flight.
#include <atomic>
#include <functional>
#include <span>

#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/distributed/work_pool.hpp"
#include "vibroimpact/formats/case_file.hpp"

namespace vibroimpact {

struct DistributedSweepRun {
  bool started = false;              // false on ranks > 0 when rank 0 could not start (it reports why)
  SweepResults results;              // rank 0: `done` completed (unless cancelled); other ranks: empty
  distributed::WorkPoolReport load;  // rank 0: units and busy time per rank
};

struct DistributedSweepOptions {
  unsigned threads = 0;  // per rank; 0: all cores
  /// Rank 0, main thread: the records that arrived since the last call (e.g. appended to the
  /// store with one sync: SweepStore::append_all). Throwing from it stops the study.
  std::function<void(std::span<const SweepRecord>)> on_records;
  /// Rank 0: records received in this run, records this run has to produce.
  std::function<void(std::size_t done, std::size_t total)> on_progress;
  /// Rank 0: no new unit is handed out once true; every rank: a branch stops between steps.
  const std::atomic<bool>* cancel = nullptr;
};

/// Collective: every rank of the job calls it with the same base case and definition. Rank 0
/// passes what its store holds as `done` (the other ranks' `done` is ignored: rank 0 sends
/// them the unfinished branches' steps). Outside MPI it runs on this process's threads.
/// Throws on rank 0 what a unit or on_records threw, after the units in flight have ended.
DistributedSweepRun run_sweep_distributed(const CaseFile& base, const SweepDefinition& def, SweepResults done,
                                          const DistributedSweepOptions& run);

/// Rank 0, when it cannot start a study it would have run with run_sweep_distributed (e.g.
/// its store is refused): lets the other ranks' run_sweep_distributed return started = false.
void refuse_distributed_sweep_start();

}  // namespace vibroimpact
