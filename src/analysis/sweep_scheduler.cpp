// SPDX-License-Identifier: MIT
// Running a study: the units of work a study still lacks (points, branch steps), run in
// parallel, handed to the caller as records, stopped on cancellation or on a failed unit.
#include <algorithm>
#include <atomic>
#include <mutex>

#include "sweep_branch_run.hpp"
#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/util/parallel_for.hpp"

namespace vibroimpact {
namespace {

/// One task for a worker: a whole branch (a sequential chain), or one point.
struct SweepTask {
  enum class Kind { Branch, Point } kind;
  BranchDirection direction;
  std::size_t point;
};

/// The state of one run_sweep call, shared by its workers.
class SweepScheduler {
 public:
  SweepScheduler(const CaseFile& base, const SweepDefinition& def, SweepResults& done, const SweepRunOptions& run)
      : base_(base),
        def_(def),
        done_(done),
        run_(run),
        branch_length_(def.bifurcation.enabled ? def.axes.at(0).values.size() : 0) {}

  /// Cuts the results to the study's shape and lists the work of each seed pass (sweep.hpp):
  /// the two branches first (long sequential chains, in pass 0), then the missing points.
  std::vector<std::vector<SweepTask>> plan() {
    if (done_.points.size() != def_.point_count()) done_.points.resize(def_.point_count());
    if (done_.up.size() > branch_length_) done_.up.resize(branch_length_);
    if (done_.down.size() > branch_length_) done_.down.resize(branch_length_);
    std::vector<std::vector<SweepTask>> tasks(static_cast<std::size_t>(seed_passes(def_)));
    if (def_.bifurcation.enabled) {
      if (done_.up.size() < branch_length_) tasks[0].push_back({SweepTask::Kind::Branch, BranchDirection::Up, 0});
      if (done_.down.size() < branch_length_) tasks[0].push_back({SweepTask::Kind::Branch, BranchDirection::Down, 0});
      total_units_ += 2 * branch_length_ - done_.up.size() - done_.down.size();
    }
    for (std::size_t p = 0; p < done_.points.size(); ++p)
      if (!done_.points[p])
        tasks[static_cast<std::size_t>(seed_pass(def_, p))].push_back({SweepTask::Kind::Point, BranchDirection::Up, p});
    total_units_ += done_.points.size() - done_.points_done();
    return tasks;
  }

  /// Runs one task; a throw stops the other workers from taking work (parallel_for rethrows).
  void run(const SweepTask& task) {
    try {
      if (task.kind == SweepTask::Kind::Point) run_point(task.point);
      else run_branch(task.direction);
    } catch (...) {
      failed_.store(true);
      throw;
    }
  }

 private:
  bool cancelled() const { return failed_.load() || (run_.cancel && run_.cancel->load()); }

  void run_point(std::size_t p) {
    if (cancelled()) return;
    SearchSeeds seeds;
    {
      // The sources are of an earlier pass: fixed by now (the lock only orders the reads).
      std::lock_guard lock(mutex_);
      seeds = neighbour_seeds(def_, done_, p);
    }
    SweepRecord record;
    record.point = compute_sweep_point(base_, def_, p, seeds, run_.cancel);
    if (record.point) finish(std::move(record));  // empty: interrupted inside the point
  }

  /// Continues a branch from its last finished step. Only this task touches this branch.
  void run_branch(BranchDirection direction) {
    std::optional<MachineState> state;
    std::size_t next = 0;
    {
      std::lock_guard lock(mutex_);
      const auto& branch = direction == BranchDirection::Up ? done_.up : done_.down;
      next = branch.size();
      state = branch_continuation_state(branch);
    }
    continue_branch(
        base_, def_, direction, next, state, [this] { return cancelled(); },
        [this](SweepRecord record) { finish(std::move(record)); });
  }

  /// Hands the record to the caller, then files it in the results and reports progress.
  void finish(SweepRecord record) {
    // Outside the lock: a durable store's sync then holds up only this worker.
    if (run_.on_record) run_.on_record(record);
    std::lock_guard lock(mutex_);
    if (record.point) {
      const std::size_t p = record.point->index;
      done_.points[p] = std::move(*record.point);
    } else if (record.step) {
      auto& branch = record.step->direction == BranchDirection::Up ? done_.up : done_.down;
      branch.push_back(std::move(*record.step));
    }
    ++units_done_;
    if (run_.on_progress) run_.on_progress(units_done_, total_units_);
  }

  const CaseFile& base_;
  const SweepDefinition& def_;
  SweepResults& done_;
  const SweepRunOptions& run_;
  const std::size_t branch_length_;
  std::size_t total_units_ = 0;
  std::mutex mutex_;  // guards done_, units_done_ and on_progress
  std::size_t units_done_ = 0;
  std::atomic<bool> failed_{false};  // a unit threw (e.g. the store could not be written): stop
};

}  // namespace

SweepResults SweepResults::empty_for(const SweepDefinition& def) {
  SweepResults r;
  r.points.resize(def.point_count());
  return r;
}

std::size_t SweepResults::points_done() const {
  return static_cast<std::size_t>(
      std::count_if(points.begin(), points.end(), [](const auto& p) { return p.has_value(); }));
}

bool SweepResults::complete(const SweepDefinition& def) const {
  if (points.size() != def.point_count() || points_done() != points.size()) return false;
  if (!def.bifurcation.enabled) return true;
  const std::size_t n = def.axes.at(0).values.size();
  return up.size() == n && down.size() == n;
}

SweepResults run_sweep(const CaseFile& base, const SweepDefinition& def, SweepResults done,
                       const SweepRunOptions& run) {
  def.validate();
  SweepScheduler scheduler(base, def, done, run);
  // One pass after the other: a pass's seeds are the results of the passes before it.
  for (const std::vector<SweepTask>& tasks : scheduler.plan()) {
    if (run.cancel && run.cancel->load()) break;
    parallel_for(tasks.size(), run.threads, [&](std::size_t t) { scheduler.run(tasks[t]); });
  }
  return done;
}

}  // namespace vibroimpact
