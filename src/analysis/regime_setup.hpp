// SPDX-License-Identifier: MIT
#pragma once
// Private to analysis/: what every phase of analyse_regime (regime.cpp) reads, worked out once
// from the case and the options before the transient starts.
#include <cstddef>
#include <string>
#include <vector>

#include "vibroimpact/analysis/period_detection.hpp"
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/machine_state.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

/// The analysed machine and the settings of the period tests.
struct RegimeSetup {
  RegimeSetup(const Case& analysed, const MachineState& from, const RegimeOptions& o)
      : c(analysed), start(from), options(o) {}

  Case c;                        // the analysed case: no output; a variable mass frozen if asked
  MachineState start;            // the start state (its mass frozen with the case's)
  const RegimeOptions& options;  // outlives the analysis
  PeriodTest test = PeriodTest::Repeat;
  std::string mass_note;         // how the mass was handled, prefixed to every detail
  double period_s = 0.0;         // excitation period
  double omega_rad_s = 0.0;      // excitation circular frequency
  int max_k = 1;                 // largest lag tested, at least 1
  std::size_t window = 0;        // samples that must repeat (0: two cycles of the lag tested)
  std::size_t scale_window = 0;  // samples the scale of the period tests is taken over

  /// Scale of the last scale_window samples (the settled part), for the period tests.
  PointScale tail_scale(const std::vector<StroboscopicPoint>& points) const;

  /// The stroboscopic point of `s` for the period tests. Rigid contact: a sample taken just
  /// before an impact (approaching, the impact due within kImpactWindow periods) gets the
  /// velocity after it, v2 = v1 - e (v2 - v1), so an orbit whose impact lies on the section
  /// gives one point, whichever side of the impact the sample falls.
  StroboscopicPoint sample(const MachineState& s) const;

  /// Run options with the analysis's solver that end the run (RunStatus::Cancelled) once
  /// options.cancel is set; nothing recorded yet.
  SimulateOptions run_options() const;

  /// Run options that record nothing but the stroboscope, once per period from
  /// `first_sample_s` (on_stroboscope still to be set).
  SimulateOptions stroboscope_only(double first_sample_s) const;
};

/// The setup of one analysis: the case without output, a variable load mass frozen at
/// options.frozen_mass_kg (or the law's initial mass) under MassHandling::FrozenMass, else
/// analysed with the drift-compensated period test.
RegimeSetup prepare_regime(const Case& c, const MachineState& start, const RegimeOptions& options);

}  // namespace vibroimpact
