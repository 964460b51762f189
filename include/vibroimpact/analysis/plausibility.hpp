// SPDX-License-Identifier: MIT
#pragma once
// Plausibility of a machine and of a run made with it: warnings that name the case key, never
// errors (a caller makes them fatal on request, e.g. the CLI's --strict). A bare number in a
// case file is SI, so `offset = 33` is 33 m: the run is correct for its input, and these checks
// tell the user the input is probably not what was meant.
//
// Before a run (case only):
//   - a spring stage whose offset is more than 100 times the static deflection (m1 + m2) g / C1
//     away from it ("support.offset"), with the value in mm as the likely intent;
//   - the suspension's natural frequency f_n = sqrt(C1 / (m1 + m2)) / 2 pi outside
//     [1e-3, 1e3] times the drive frequency ("support.stiffness");
//   - a soft contact's frequency sqrt(k / m2) / 2 pi below the suspension's ("contact.stiffness":
//     the load sinks into the grid) or above 1e5 times the drive ("contact.stiffness": stiff);
//   - a load mass outside [1e-4, 1e3] times the frame mass ("load.initial_mass").
// After a run:
//   - a spring stage that never engages (max w1 below its offset) ("support.offset");
//   - penetration w2 - w1 beyond half the suspension's static deflection ("contact.stiffness").
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

struct PlausibilityWarning {
  std::string key;      // the case key the warning is about ("support.offset")
  std::string message;  // what is implausible, the numbers, and the likely fix
};

/// Checks of the machine alone (no run needed).
std::vector<PlausibilityWarning> machine_plausibility(const Case& c);

/// What the run checks read from a run's time series (gathered row by row when the series is
/// streamed: SteadyWindowCollector, steady_window_collector.hpp).
struct RunExtremes {
  double max_w1_m = -INFINITY;        // largest frame displacement of the run, m
  double max_penetration_m = 0.0;     // largest w2 - w1 of the run (0 if never positive), m
  std::size_t rows = 0;               // rows seen (0: no series, no checks), 1
};
RunExtremes run_extremes(const TimeSeries& series);

/// Checks of a run of the machine (uses the time series when recorded, else the final state).
std::vector<PlausibilityWarning> run_plausibility(const Case& c, const SimulationResult& result);
/// The same from the extremes of a streamed series.
std::vector<PlausibilityWarning> run_plausibility(const Case& c, const RunExtremes& extremes);

/// "key 'support.offset': message" (the form printed on stderr and in reports).
std::string to_string(const PlausibilityWarning& w);

}  // namespace vibroimpact
