// SPDX-License-Identifier: MIT
#pragma once
// Units of work spread over the ranks of an MPI job (mpirun, srun) and the threads of each
// rank, with dynamic load balancing: rank 0 coordinates, handing out one unit at a time to a
// thread that asks for one (its own threads included), so a rank that drew costly units
// (subharmonic, chaotic points: 10-50 times a harmonic one) simply asks less often.
//
// Results. A unit's computation emits zero or more pieces of result as bytes (e.g. one store
// record per finished point or branch step); every piece reaches rank 0, where `receive`
// files it, on rank 0's main thread, in batches, in arrival order. Whatever the caller
// builds from them must not depend on that order (the sweep files each record by its index),
// so results do not depend on the rank or thread count.
//
// Outside MPI (a build without it, or a process not started by an MPI launcher) the same call
// runs the units on the threads of this process: one code path for every rank count.
//
// Failures. A unit that throws stops the hand-out; the units in flight are finished and
// received (nothing finished is lost), then rank 0 rethrows (the first local exception, or a
// std::runtime_error naming the rank and unit of a remote one). Cancellation works the same
// way and returns normally. A rank that dies (kill -9) is noticed by the MPI launcher, which
// ends the whole job: the caller's durable store then holds every unit received before.
//
// The MPI calls are made by the main thread of each rank only (MPI_THREAD_FUNNELED); the
// worker threads never call MPI. Headers of this layer do not include mpi.h.
#include <atomic>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vibroimpact::distributed {

/// This process's place in the job.
struct JobPlace {
  int rank = 0;      // 0: the coordinator (and the one writer of results)
  int size = 1;      // number of ranks
  bool mpi = false;  // MPI was initialised (started by an MPI launcher, MPI built in)
};

/// Whether this build has MPI (CMake option VIBROIMPACT_MPI).
bool mpi_built();

/// Whether an MPI launcher started this process (OMPI_COMM_WORLD_SIZE, PMIX_RANK, PMI_RANK or
/// PMI_SIZE set), whether or not the build has MPI. Touches nothing of MPI.
bool started_by_mpi_launcher();

/// The job of this process. The first call initialises MPI when the build has it and the
/// process was started by an MPI launcher (OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_RANK set);
/// MPI is finalised at exit. Otherwise {0, 1, false}, and MPI is never touched.
const JobPlace& job();

/// Rank 0's `text` and `ok` to every rank (collective: every rank must call it). Rank 0 uses
/// it to start the other ranks with shared context (ok) or to tell them it failed before the
/// work began (not ok: they should end quietly, rank 0 reports the error). Returns `ok` as
/// rank 0 gave it. Outside MPI: returns `ok` unchanged.
bool share_from_rank0(std::string& text, bool ok = true);

/// The work one rank did in one run_work_pool call.
struct RankLoad {
  int rank = 0;
  unsigned threads = 0;
  std::size_t units = 0;  // units computed
  double busy_s = 0.0;    // summed over the rank's threads: wall time spent in compute()
  double cpu_s = 0.0;     // summed over the rank's threads: CPU time of compute() (busy_s
                          // less the time the threads waited for a core)
};

struct WorkPoolReport {
  std::vector<RankLoad> ranks;  // rank 0 only: one entry per rank, by rank
  double wall_s = 0.0;          // rank 0: from the first hand-out to the last result received
  double max_unit_s = 0.0;      // rank 0: the longest single unit
};

struct WorkPoolOptions {
  unsigned threads = 0;                       // worker threads per rank; 0: all cores
  const std::atomic<bool>* cancel = nullptr;  // true: hand out no new unit (rank 0 decides)
};

/// Sends one piece of a unit's result to rank 0. Thread-safe; may be called many times.
using EmitPiece = std::function<void(std::string bytes)>;
/// Computes one unit on any rank and thread.
using ComputeUnit = std::function<void(std::uint64_t unit, const EmitPiece& emit)>;
/// One piece of a unit's result, as it arrived at rank 0.
struct Piece {
  std::uint64_t unit = 0;
  std::string bytes;
};
/// Files the pieces that arrived since the last call (in arrival order) on rank 0's main
/// thread, after the units due have been handed out: a durable store syncs once per batch
/// (group commit) without holding up the ranks. Throwing from it stops the run (rethrown).
using ReceivePieces = std::function<void(std::span<const Piece> pieces)>;

/// Runs `units` (rank 0's list; the other ranks' is ignored) over every rank of the job.
/// Collective: every rank calls it, with the same `compute`. Returns when every rank is done.
WorkPoolReport run_work_pool(const std::vector<std::uint64_t>& units, const ComputeUnit& compute,
                             const ReceivePieces& receive, const WorkPoolOptions& options = {});

/// Units 0 .. count-1 over the job, and every unit's result (its bytes) on every rank, in
/// unit order: for SPMD callers whose next steps depend on all results (the design check runs
/// the same command on every rank; only rank 0 writes). Collective. A unit that throws makes
/// every rank throw (rank 0 the original exception, the others std::runtime_error with its
/// message), so no rank is left waiting.
std::vector<std::string> compute_everywhere(std::size_t count, const std::function<std::string(std::size_t)>& compute,
                                            const WorkPoolOptions& options = {});

}  // namespace vibroimpact::distributed
