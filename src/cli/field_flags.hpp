// SPDX-License-Identifier: MIT
#pragma once
// The library names fields ("regime.max_multiplicity", "sweep.axes"); the command line names
// flags ("--max-k", "--vary"). This is the one table between the two, used to add the study
// flags from the field lists and to report a library error in the user's terms.
//
// A field's flag is its table entry (today's names: --max-k, --min-transient, --box, ...) or,
// without one, derived from the field name: its last part with '_' as '-'
// ("regime.capture_tolerance" -> "--capture-tolerance").
#include <string>
#include <string_view>

#include "vibroimpact/errors.hpp"

namespace vibroimpact::cli {

/// The flag that sets the field, e.g. "--max-k" for "regime.max_multiplicity".
std::string flag_for_field(std::string_view field);

/// The message for a command-line user: the error's field named by its flag (a key that is
/// no options field, e.g. a case key "support.offset", is kept as it is).
std::string user_message(const UserError& e);

}  // namespace vibroimpact::cli
