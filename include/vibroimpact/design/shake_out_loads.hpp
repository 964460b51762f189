// SPDX-License-Identifier: MIT
#pragma once
// The loads of one whole shake-out cycle, for strength and fatigue design: the machine is
// simulated with the case's own mass law (the mold breaking up from the initial to the final
// mass) over one cycle, from static equilibrium, and
//  - the impact-force peaks are gathered into a histogram (the grid's strength);
//  - the support force (springs) and the contact force (grid) histories are rainflow counted
//    (rainflow.hpp, ASTM E1049);
//  - with an S-N curve per component (fatigue_damage.hpp, Basquin), Miner's damage of one
//    cycle and per operating hour = damage per cycle * 3600 s / cycle duration.
// Pure: no I/O.
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "vibroimpact/design/fatigue_damage.hpp"
#include "vibroimpact/design/load_histogram.hpp"
#include "vibroimpact/design/rainflow.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

struct ShakeOutLoadOptions {
  SolverOptions solver{};  // the integrator's settings for the cycle's run
  /// Length of one shake-out cycle, s. Unset: the mass law's duration (tau) for the linear and
  /// piecewise laws, the last table time for a table, else the case's duration.
  std::optional<double> cycle_duration_s;
  double samples_per_period = 64.0;     // force samples per excitation period for the counting (> 0)
  std::size_t histogram_bins = 20;      // bins of the histograms (>= 1)
  double hysteresis_fraction = 1e-3;    // rainflow gate: reversals below this x the largest range are ignored
  std::optional<BasquinCurve> springs;  // S-N curve of the springs (load: support force)
  std::optional<BasquinCurve> grid;     // S-N curve of the grid (load: contact force)
  /// Set to true (Ctrl-C, another thread): the cycle's run ends within 256 steps
  /// (RunStatus::Cancelled). Not an option of the field lists.
  const std::atomic<bool>* cancel = nullptr;

  /// Throws InvalidCase naming the field ("loads.<field>"); checks the curves.
  void validate() const;
};

struct ComponentLoads {
  std::string component;  // "springs" or "grid"
  double max_force_n = 0.0;
  double min_force_n = 0.0;
  std::vector<RainflowCycle> cycles;              // rainflow count of the force history, N
  LoadHistogram range_histogram;                  // of the cycles' ranges, N
  std::optional<FatigueDamage> damage_per_cycle;  // with an S-N curve
  std::optional<double> damage_per_hour;
};

struct ShakeOutLoads {
  RunStatus status = RunStatus::Finished;
  std::string status_message;
  double cycle_duration_s = 0.0;
  double initial_mass_kg = 0.0, final_mass_kg = 0.0;
  std::size_t impacts = 0;
  double max_impact_force_n = 0.0;
  LoadHistogram impact_peak_histogram;  // one count per impact, N
  ComponentLoads springs;               // support force
  ComponentLoads grid;                  // contact force
  double wall_time_s = 0.0;
};

/// The cycle length the loads use for this case (see ShakeOutLoadOptions::cycle_duration_s).
double shake_out_cycle_duration(const Case& c, const ShakeOutLoadOptions& options);

/// Simulates one shake-out cycle of the case and counts its loads.
ShakeOutLoads shake_out_loads(const Case& c, const ShakeOutLoadOptions& options = {});

/// Counts the loads of a finished simulation (exposed for tests and for runs made elsewhere).
ShakeOutLoads count_loads(const SimulationResult& run, double cycle_duration_s, const ShakeOutLoadOptions& options);

}  // namespace vibroimpact
