// SPDX-License-Identifier: MIT
// A double in the JSON of a report (summary.json, design.json, the identification and basin
// reports). JSON has no NaN or infinity, so a value that is not finite is written as null.
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

namespace vibroimpact {

/// `v` as a JSON number, or null when `v` is NaN or infinite.
inline nlohmann::ordered_json json_number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace vibroimpact
