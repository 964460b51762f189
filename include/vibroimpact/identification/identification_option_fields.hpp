// SPDX-License-Identifier: MIT
#pragma once
// The field list (formats/option_fields.hpp) of IdentificationOptions: names
// "identification.<field>", bounds, docs. It drives the docs table (docs/identification.md,
// "Options"); a test checks that its bounds are those IdentificationOptions::validate()
// enforces. The progress callback, the Savitzky-Golay window and the channel mask are not
// fields (a callable, a nested options struct with its own validate(), an array).
#include "vibroimpact/formats/option_fields.hpp"
#include "vibroimpact/identification/identify.hpp"

namespace vibroimpact {

const OptionFieldList<IdentificationOptions>& identification_option_fields();

}  // namespace vibroimpact
