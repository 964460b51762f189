// SPDX-License-Identifier: MIT
#pragma once
// The range checks of validate(): each throws InvalidCase naming the case-file key.
#include <cmath>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"

namespace vibroimpact::detail {

inline void finite(const char* key, double v) {
  if (!std::isfinite(v)) throw InvalidCase(key, fmt::format("must be a finite number, got {}", v));
}
inline void positive(const char* key, double v) {
  finite(key, v);
  if (!(v > 0.0)) throw InvalidCase(key, fmt::format("must be positive, got {}", v));
}
inline void non_negative(const char* key, double v) {
  finite(key, v);
  if (v < 0.0) throw InvalidCase(key, fmt::format("must not be negative, got {}", v));
}

}  // namespace vibroimpact::detail
