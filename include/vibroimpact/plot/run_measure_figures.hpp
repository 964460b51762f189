// SPDX-License-Identifier: MIT
#pragma once
// The engineer's figures of one run, from its steady-state measures (analysis/run_measures.hpp):
//   accelerations     frame and load accelerations in g: whole run | the last cycles of the
//                     steady window (a whole number of k-period cycles, at least 5 periods)
//   spectra           amplitude spectra (Hann window) of the steady window's frame acceleration
//                     (g) and foundation force (kN), the drive's harmonics n f and
//                     subharmonics f / k marked
//   transmissibility  the linear transmissibility of the suspended machine (m1 + m2 on C1, H)
//                     over frequency, the run's foundation-force / drive-force ratio at the
//                     working frequency marked (force or unbalance drive only)
// A figure the run has no data for is left out.
#include <vector>

#include "vibroimpact/analysis/run_measures.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/plot/figure.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact::plot {

/// Periods the zoom of a run with multiplicity k shows: whole cycles of k periods, at least
/// `min_periods` (k = 1: 5, k = 3: 6, k = 4: 8 for min_periods 5).
int zoom_periods_for(std::optional<int> multiplicity, int min_periods = 5);

std::vector<Figure> run_measure_figures(const Case& c, const SimulationResult& result, const SteadyStateMeasures& m);
/// The same with the accelerations drawn from `series` instead of result.series (a streamed
/// run's reduced figure series: figure_series.hpp, FigureSeriesCollector).
std::vector<Figure> run_measure_figures(const Case& c, const TimeSeries& series, const SteadyStateMeasures& m);

}  // namespace vibroimpact::plot
