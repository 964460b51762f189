// SPDX-License-Identifier: MIT
#pragma once
// The figure of a basin map (analysis/basins.hpp): every cell coloured by the attractor it
// reaches, one colour per attractor, the key naming each attractor's k, Fmax and share.
#include <string>

#include "vibroimpact/analysis/basins.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/plot/figure.hpp"

namespace vibroimpact::plot {

/// The key entry of attractor i (0-based) of the map, e.g. "A2: k = 3, Fmax 125.2 kN, 41.3 %".
std::string basin_attractor_label(const BasinMap& map, std::size_t i);

/// "basin_map": a discrete heat map over the plane (display units mm, m/s, rad). Needs at
/// least two cells along each axis (heat-map centres strictly increase after sorting).
Figure basin_map_figure(const Case& c, const BasinDefinition& def, const BasinMap& map);

}  // namespace vibroimpact::plot
