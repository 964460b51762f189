// SPDX-License-Identifier: MIT
#pragma once
// `vibroimpact continue` beyond one branch: the 2k branches switched onto at the period
// doublings (--switch-at-pd) and the two-parameter curve of a fold or period doubling
// (--param2 KEY2=FROM:TO --track fold|pd), with their CSV files and figure.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "figure_flags.hpp"
#include "vibroimpact/analysis/branch_switching.hpp"
#include "vibroimpact/analysis/two_parameter_continuation.hpp"

namespace vibroimpact::cli {

/// Most period doublings of the k branch switched onto (one 2k branch each).
inline constexpr std::size_t kMaxSwitchedBranches = 4;

/// The 2k branch of every period doubling of `k_branch` (at most kMaxSwitchedBranches), each
/// continued over the k branch's range with its options `co`.
std::vector<SwitchedBranch> switch_at_period_doublings(const Case& machine, const ContinuationResult& k_branch,
                                                       const ContinuationOptions& co);

struct CurveRequest {
  std::string key2;                // second case key
  double from2 = 0.0, to2 = 0.0;   // SI
  TrackedBifurcation kind = TrackedBifurcation::Fold;
};

/// The curve of the first bifurcation of the requested kind on `k_branch` (computed at
/// key2 = from2), from from2 towards to2, within the k branch's range of co.key. Writes
/// curve.csv and (unless --no-plots) the figure continuation_curve in `dir`. An empty curve when the
/// branch has no such bifurcation (stop_reason says so).
TwoParameterResult run_bifurcation_curve(const Case& machine, const ContinuationResult& k_branch,
                                         const ContinuationOptions& co, const CurveRequest& request,
                                         const std::filesystem::path& dir, const FigureFlags& figures,
                                         bool quiet);

}  // namespace vibroimpact::cli
