// SPDX-License-Identifier: MIT
#pragma once
// Figures of the regime analysis and of parameter studies (the paper's figures 8-10), as
// Figure values (figure.hpp) for write_figures().
//
// regime_figures (file stems):
//   regime_phase_portraits   frame w1 vs dw1/dt | relative motion w2-w1 vs d(w2-w1)/dt, one
//                            closed curve per attractor over its k periods, labelled with k
//   regime_stroboscope       stroboscopic points (w1, dw1/dt) of every attractor
//   regime_time_histories    w1 and w2 over the k periods of each attractor (one panel each)
//   regime_impact_forces     contact force over the k periods of each attractor (one panel each)
// sweep_figures:
//   1-D: sweep_attractors     stroboscopic w1 of every attractor against the parameter
//        sweep_forces         Fmax and sigma of every attractor against the parameter
//        bifurcation          (--bifurcation) stroboscopic w1 | impact peak forces against the
//                             parameter, sweep up in blue, sweep down in red
//   2-D: map_multiplicity     k of the dominant attractor (largest basin), discrete legend
//        map_sigma            largest sigma of the point's attractors, colour bar
//        map_fmax             largest Fmax of the point's attractors, colour bar, kN
//        map_attractors       number of coexisting attractors
//        map_dangerous_basin  summed basin share of the subharmonic and irregular attractors (0..1)
#include <vector>

#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/formats/units.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/plot/figure.hpp"

namespace vibroimpact::plot {

/// The display unit for values of a dimension: length mm, force kN, stiffness kN/m, damping
/// N s/m, frequency Hz, mass kg, time s, velocity m/s; None otherwise.
DisplayUnit display_unit_for(const Dimension& d);

/// The axis of a varied case key (label = the key, unit from its dimension in `c`).
Axis case_key_axis(const Case& c, const std::string& key);

/// Figures of find_attractors() results; attractors without a recorded portrait are skipped.
std::vector<Figure> regime_figures(const Case& c, const AttractorSearch& search);

/// Figures of a completed study; `sigma` from resolve_sigma().
std::vector<Figure> sweep_figures(const Case& base, const SweepDefinition& def, const SweepResults& results,
                                  const std::vector<std::vector<ResolvedSigma>>& sigma);

}  // namespace vibroimpact::plot
