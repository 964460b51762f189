// SPDX-License-Identifier: MIT
#pragma once
// The field lists (formats/option_fields.hpp) of the design check options: the operating
// envelope, the limits, the start-up transient, the loads, and the whole DesignCheckOptions
// (with the regime analysis and initial-condition set of its envelope check). The design
// spec reader (design_spec.cpp) and the docs table (docs/design.md, "Design spec fields")
// are driven by them. Names are the design spec's keys: "envelope.mass_points",
// "limits.max_sigma", "startup.rate", "loads.histogram_bins", "regime.tolerance",
// "envelope.starts.random", ...
#include "vibroimpact/design/design_check.hpp"
#include "vibroimpact/formats/option_fields.hpp"

namespace vibroimpact {

const OptionFieldList<OperatingEnvelope>& operating_envelope_fields();
const OptionFieldList<DesignLimits>& design_limits_fields();
const OptionFieldList<StartupOptions>& startup_option_fields();
const OptionFieldList<ShakeOutLoadOptions>& shake_out_load_fields();
/// Every field of a design check but the S-N curves (fatigue.*, read apart), in docs order.
const OptionFieldList<DesignCheckOptions>& design_check_option_fields();

}  // namespace vibroimpact
