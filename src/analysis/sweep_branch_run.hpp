// SPDX-License-Identifier: MIT
#pragma once
// The continuation of one bifurcation branch, shared by the threaded scheduler
// (sweep_scheduler.cpp) and the units of a distributed study (sweep_units.cpp).
#include <functional>
#include <optional>

#include "vibroimpact/analysis/sweep.hpp"

namespace vibroimpact {

/// The state the branch continues from: the end of its last step, none (static equilibrium)
/// for an empty branch or after a step that diverged or failed.
std::optional<MachineState> branch_continuation_state(const std::vector<BifurcationStep>& branch);

/// Computes steps next, next + 1, ... of the branch from `state`, handing each record to
/// `emit` as soon as it exists; stops early when `stop()` is true before a step.
void continue_branch(const CaseFile& base, const SweepDefinition& def, BranchDirection direction, std::size_t next,
                     std::optional<MachineState> state, const std::function<bool()>& stop,
                     const std::function<void(SweepRecord)>& emit);

}  // namespace vibroimpact
