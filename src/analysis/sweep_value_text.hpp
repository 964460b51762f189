// SPDX-License-Identifier: MIT
#pragma once
// Private to analysis/: how a study's messages write an axis value.
#include <string>

#include <fmt/format.h>

namespace vibroimpact {

/// An axis value (SI) in messages and sigma notes: six significant digits.
inline std::string axis_value_text(double v) { return fmt::format("{:.6g}", v); }

}  // namespace vibroimpact
