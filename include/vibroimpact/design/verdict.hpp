// SPDX-License-Identifier: MIT
#pragma once
// The verdict of a design check: safe, or not with where and why. It gathers the findings of
// the envelope check (regimes and steady loads at each envelope point), of the start-up and
// run-down transient (peak support force and displacement) and of the shake-out loads
// (Miner's damage per operating hour), all against one DesignLimits.
#include <optional>
#include <string>
#include <vector>

#include "vibroimpact/design/design_limits.hpp"
#include "vibroimpact/design/envelope_check.hpp"
#include "vibroimpact/design/shake_out_loads.hpp"
#include "vibroimpact/design/startup_transient.hpp"

namespace vibroimpact {

struct Verdict {
  bool safe = false;
  std::vector<Finding> findings;  // envelope findings first (in grid order), then transient, then fatigue
  std::string summary;            // one line: "SAFE: ..." or "NOT SAFE: ..."
};

/// Findings of the start-up / run-down against the limits (also a run that did not finish).
std::vector<Finding> startup_findings(const StartupTransient& startup, const DesignLimits& limits);

/// Findings of the shake-out loads: damage per hour over the limit, or a run that did not finish.
std::vector<Finding> load_findings(const ShakeOutLoads& loads, const DesignLimits& limits);

/// The verdict over every part that was checked (null pointers: part not checked).
Verdict make_verdict(const EnvelopeCheck& envelope, const StartupTransient* startup, const ShakeOutLoads* loads,
                     const DesignLimits& limits);

}  // namespace vibroimpact
