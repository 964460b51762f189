// SPDX-License-Identifier: MIT
#pragma once
// Private to identification/: the starts of the multi-start search.
#include <vector>

#include "fit_inputs.hpp"

namespace vibroimpact {

/// The scaled starts: the given start first, then options.starts - 1 drawn from the seed
/// (log-uniform within wide positive bounds, uniform within others when starts_within_bounds,
/// else spread around the given start), clamped to the bounds. Drawn up front, so they do not
/// depend on the threads.
std::vector<std::vector<double>> draw_starts(const IdentificationOptions& o, const ScaledParameters& p);

}  // namespace vibroimpact
