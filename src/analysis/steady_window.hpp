// SPDX-License-Identifier: MIT
#pragma once
// Private to analysis/: phase 3 of analyse_regime, recording the steady window.
#include "regime_setup.hpp"

namespace vibroimpact {

/// Runs `analysis_periods` (rounded up to a multiple of the cycle of `report.multiplicity`
/// periods) from the first stroboscopic instant at or after `state`, and records them in
/// `report`: window length, end state, impacts, forces, amplitudes, the k stroboscopic points
/// (all window samples when not periodic) and, with record_portrait, the portrait over one
/// cycle. Sets the class to Diverged when the window diverges, to NoImpacts when it has none.
void record_steady_window(const RegimeSetup& setup, const MachineState& state, RegimeReport& report);

}  // namespace vibroimpact
