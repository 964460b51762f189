// SPDX-License-Identifier: MIT
#pragma once
// Private to analysis/: phase 2 of analyse_regime, classifying the settled transient.
//
// A repeat found while settling is confirmed (its smallest divisor that also repeats).
// Without one, `chaos_test_periods` more periods are run and the repeat test tried on them,
// strictly and then at the loose tolerance (a slowly converging orbit); with no extra periods
// only the loose test on the transient's end. Still no period: quasi-periodic or chaotic by
// the 0-1 test on the stroboscopic samples.
#include <optional>
#include <string>
#include <vector>

#include "regime_setup.hpp"
#include "transient_settling.hpp"

namespace vibroimpact {

/// The class of the regime, as the report states it, and where its steady window starts.
struct RegimeClassification {
  RegimeClass regime = RegimeClass::Failed;
  int multiplicity = 0;  // k for Periodic, 0 otherwise
  bool settled = false;  // the strict repeat test passed
  std::string method;
  std::string detail;
  double period_residual = 0.0;
  double zero_one_k = 0.0;
  std::vector<StroboscopicPoint> zero_one_samples;  // the samples the 0-1 test used
  int late_periods = 0;  // extra periods that belong to the transient (a late repeat)
  /// Diverged during the extra periods: the analysis ends here, without a steady window.
  bool ended = false;
  MachineState steady_start;  // where the steady window starts (when not ended)
};

/// Quasi-periodic or chaotic, by the 0-1 test on the samples from `first` on, of the
/// coordinate that varies most (w1 is constant when the frame's motion is prescribed).
RegimeClassification zero_one_classification(const RegimeSetup& setup, const std::vector<StroboscopicPoint>& points,
                                             std::size_t first);

/// Classifies the transient that settle_transient() finished (status Finished, no capture).
/// Its samples are extended by those of the extra periods.
RegimeClassification classify_regime(const RegimeSetup& setup, SettledTransient& transient);

}  // namespace vibroimpact
