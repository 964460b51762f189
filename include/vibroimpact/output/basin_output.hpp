// SPDX-License-Identifier: MIT
#pragma once
// The output folder of a basin map (vibroimpact basins):
//   basins.csv            one row per cell: cell,ix,iy,<x>_<unit>,<y>_<unit>,attractor,regime,k,
//                         max_impact_force_n,transient_periods,captured (attractor 1-based;
//                         coordinates in SI, the unit in the column name: m, mps, rad)
//   basin_attractors.csv  attractor,regime,k,cells,share,share_standard_error,max_impact_force_n,
//                         max_support_force_n,frame_amplitude_m,impacts_per_cycle
//   basins.json           the plane, grid and options, every attractor with its share and
//                         standard error, the boundary fraction; the case as TOML
//   case.toml, basin_map.svg/.png (plot/basin_figures.hpp), report.html
// Numbers in shortest round-trip form; equal results give equal files. Every CSV loads with
// numpy.genfromtxt(..., delimiter=",", names=True).
#include <filesystem>
#include <string>

#include "vibroimpact/analysis/basins.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/output/html_report.hpp"

namespace vibroimpact {

std::string basins_csv(const BasinDefinition& def, const BasinResults& results, const BasinMap& map);
std::string basin_attractors_csv(const BasinMap& map);
std::string basins_json(const CaseFile& file, const BasinDefinition& def, const BasinMap& map);

/// Writes the folder's result files (not the store). Throws OutputError.
WrittenOutput write_basin_outputs(const std::filesystem::path& dir, const CaseFile& file, const BasinDefinition& def,
                                  const BasinResults& results, const BasinMap& map,
                                  const FigureOutputOptions& out = {});

}  // namespace vibroimpact
