// SPDX-License-Identifier: MIT
// A study as units of work with stable ids, for front ends that spread it over processes
// (distributed/work_pool.hpp), and the branch continuation the threaded scheduler shares.
#include <algorithm>

#include "sweep_branch_run.hpp"
#include "vibroimpact/analysis/sweep.hpp"

namespace vibroimpact {
namespace {

bool ends_branch_run(RegimeClass c) { return c == RegimeClass::Diverged || c == RegimeClass::Failed; }

std::size_t branch_length(const SweepDefinition& def) {
  return def.bifurcation.enabled ? def.axes.at(0).values.size() : 0;
}

}  // namespace

std::optional<MachineState> branch_continuation_state(const std::vector<BifurcationStep>& branch) {
  if (branch.empty() || ends_branch_run(branch.back().regime)) return std::nullopt;
  return branch.back().end_state;
}

void continue_branch(const CaseFile& base, const SweepDefinition& def, BranchDirection direction, std::size_t next,
                     std::optional<MachineState> state, const std::function<bool()>& stop,
                     const std::function<void(SweepRecord)>& emit) {
  for (; next < branch_length(def); ++next) {
    if (stop()) return;
    SweepRecord record;
    record.step = compute_bifurcation_step(base, def, direction, next, state);
    // After a divergence the branch restarts from the static equilibrium.
    if (ends_branch_run(record.step->regime)) state.reset();
    else state = record.step->end_state;
    emit(std::move(record));
  }
}

std::vector<std::uint64_t> sweep_units_to_do(const SweepDefinition& def, const SweepResults& done) {
  const std::size_t points = def.point_count();
  std::vector<std::uint64_t> units;
  // The branches first: long sequential chains.
  if (def.bifurcation.enabled) {
    if (done.up.size() < branch_length(def)) units.push_back(points);
    if (done.down.size() < branch_length(def)) units.push_back(points + 1);
  }
  for (std::size_t p = 0; p < points; ++p)
    if (p >= done.points.size() || !done.points[p]) units.push_back(p);
  return units;
}

std::size_t sweep_records_to_do(const SweepDefinition& def, const SweepResults& done) {
  std::size_t n = def.point_count() - std::min(def.point_count(), done.points_done());
  const std::size_t b = branch_length(def);
  n += b - std::min(b, done.up.size()) + b - std::min(b, done.down.size());
  return n;
}

void compute_sweep_unit(const CaseFile& base, const SweepDefinition& def, const SweepResults& done, std::uint64_t unit,
                        const std::function<void(SweepRecord)>& emit, const std::atomic<bool>* cancel) {
  const std::size_t points = def.point_count();
  auto stop = [cancel] { return cancel && cancel->load(); };
  if (unit < points) {
    if (stop()) return;
    SweepRecord record;
    const auto p = static_cast<std::size_t>(unit);
    record.point = compute_sweep_point(base, def, p, neighbour_seeds(def, done, p), cancel);
    if (record.point) emit(std::move(record));
    return;
  }
  if (!def.bifurcation.enabled || unit > points + 1) throw std::out_of_range("compute_sweep_unit: no such unit");
  const BranchDirection d = unit == points ? BranchDirection::Up : BranchDirection::Down;
  const auto& branch = d == BranchDirection::Up ? done.up : done.down;
  continue_branch(base, def, d, branch.size(), branch_continuation_state(branch), stop, emit);
}

void file_sweep_record(SweepResults& results, SweepRecord record) {
  if (record.point) {
    const std::size_t p = record.point->index;
    if (p >= results.points.size()) throw std::out_of_range("file_sweep_record: point outside the study");
    results.points[p] = std::move(*record.point);
  } else if (record.step) {
    auto& branch = record.step->direction == BranchDirection::Up ? results.up : results.down;
    if (record.step->step != branch.size()) throw std::logic_error("file_sweep_record: branch step out of order");
    branch.push_back(std::move(*record.step));
  }
}

}  // namespace vibroimpact
