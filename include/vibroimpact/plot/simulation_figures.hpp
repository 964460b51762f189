// SPDX-License-Identifier: MIT
#pragma once
// The figures of one simulation run (the paper's figures 2-7 and 10) and the overlay of
// several runs (figures 4-5: constant vs variable mass).
//
// Figures of write_simulation_figures (file stems; each <stem>.svg, and <stem>.png when asked for):
//   displacements      w1(t), w2(t), mm: whole run | last PlotOptions::zoom_periods periods
//   load_mass          m2(t), kg: whole run | [0, PlotOptions::mass_zoom_s] (variable mass only)
//   contact_force      contact force, kN: whole run | zoom
//   support_force      support force, kN: whole run | zoom
//   phase_portrait     frame (w1 mm, dw1/dt m/s) over the last PlotOptions::steady_fraction
//                      (thinned on a pixel grid, curve_thinning.hpp),
//                      with the once-per-period states (k dots for multiplicity k); narrower
//                      image (height * 8/7 + 100 px) so the axes are about square
//   dissipated_energy  dissipated energy, kJ: whole run
//   impact_peaks       peak contact force of every impact, kN, over time (if impacts recorded)
// A figure whose columns are empty in the result is skipped with a warning.
#include <filesystem>
#include <string>
#include <vector>

#include "vibroimpact/model/case.hpp"
#include "vibroimpact/plot/figure_series.hpp"
#include "vibroimpact/plot/render.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact::plot {

/// The Figure values (not yet drawn), for callers that want to adjust them.
std::vector<Figure> simulation_figures(const Case& c, const SimulationResult& result, const PlotOptions& options = {});

/// Builds simulation_figures() and draws them into `dir`.
PlotResult write_simulation_figures(const Case& c, const SimulationResult& result, const std::filesystem::path& dir,
                                    const PlotOptions& options = {});

/// The same from a series streamed during the run (figure_series.hpp: FigureSeriesCollector)
/// instead of result.series; the impacts still come from `result`.
std::vector<Figure> simulation_figures(const Case& c, const SimulationResult& result, const FigureSeries& series,
                                       const PlotOptions& options = {});
PlotResult write_simulation_figures(const Case& c, const SimulationResult& result, const FigureSeries& series,
                                    const std::filesystem::path& dir, const PlotOptions& options = {});
/// The same, with `more` figures (e.g. run_measure_figures.hpp) drawn after them by the same
/// gnuplot process (one process per command).
PlotResult write_simulation_figures(const Case& c, const SimulationResult& result, const FigureSeries& series,
                                    const std::filesystem::path& dir, const PlotOptions& options,
                                    std::vector<Figure> more);

/// One run to compare: its label in the key and its time series.
struct LabelledRun {
  std::string label;
  TimeSeries series;
};

/// Reads a run folder's timeseries.csv (header t_s,w1_m,w2_m,v1_mps,v2_mps,m2_kg,
/// contact_force_n,support_force_n,dissipated_energy_j; columns in any order, unknown
/// columns ignored, missing columns left empty, lines starting with '#' skipped).
/// Throws std::runtime_error naming the file and line when it cannot be read or parsed.
TimeSeries read_timeseries_csv(const std::filesystem::path& csv_file);

/// Overlays of w1, w2, m2, contact force, support force and dissipated energy of the runs
/// (stems compare_w1, compare_w2, compare_load_mass, compare_contact_force,
/// compare_support_force, compare_dissipated_energy), each whole run | last
/// PlotOptions::comparison_zoom_s seconds (load mass: first PlotOptions::mass_zoom_s).
std::vector<Figure> comparison_figures(const std::vector<LabelledRun>& runs, const PlotOptions& options = {});

/// Reads <run_dir>/timeseries.csv of every folder (label: the folder's name) and draws
/// comparison_figures() into `dir`. An unreadable folder is skipped with a warning; with fewer
/// than one readable run nothing is drawn.
PlotResult write_comparison_figures(const std::vector<std::filesystem::path>& run_dirs,
                                    const std::filesystem::path& dir, const PlotOptions& options = {});

}  // namespace vibroimpact::plot
