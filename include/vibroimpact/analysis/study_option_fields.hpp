// SPDX-License-Identifier: MIT
#pragma once
// The field lists (formats/option_fields.hpp) of the study options: the regime analysis, the
// initial-condition set, the attractor search and the bifurcation options, and of a whole
// sweep definition (all of them nested). Each field is listed once, here; validate(), the
// design spec reader, the CLI's flags, the sweep identity text and the docs tables
// (docs/regimes-and-sweeps.md, "Study options") are driven by these lists.
//
// Field names: "regime.<field>", "starts.<field>", "search.<field>", "bifurcation.<field>";
// the design spec reads the first two under its [regime] and [envelope.starts] tables.
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/formats/option_fields.hpp"

namespace vibroimpact {

const OptionFieldList<RegimeOptions>& regime_option_fields();
const OptionFieldList<InitialConditionSet>& initial_condition_set_fields();
/// The attractor search's own fields (search.*) after those of its regime and starts.
const OptionFieldList<AttractorSearchOptions>& attractor_search_option_fields();
const OptionFieldList<BifurcationOptions>& bifurcation_option_fields();
/// Every field of a sweep definition except its axes, in identity-text order.
const OptionFieldList<SweepDefinition>& sweep_definition_fields();

}  // namespace vibroimpact
