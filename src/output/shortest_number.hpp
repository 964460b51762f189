// SPDX-License-Identifier: MIT
#pragma once
// A double in shortest round-trip form, byte for byte what fmt's "{}" writes, with a third
// fewer instructions: fmt's own Dragonbox gives the shortest digits, which are laid out here
// by fmt's rule without fmt's general formatting machinery (format specs, digit grouping).
//
// fmt's rule for "{}": with the shortest digits d1 d2 ... dn and x = d1.d2...dn * 10^e, the
// exponent form "d1.d2...dne[+-]XX" (at least two exponent digits) when e < -4 or e >= 16,
// else the fixed form without a trailing ".0" ("5000", "0.0005", "12.5"); "-" for a negative
// sign (also of -0); NaN and infinities as fmt writes them ("nan", "-inf").
// Checked against fmt's "{}" on 40 M random bit patterns and decades (identical bytes), and by
// tests/result_writers_test.cpp; README.md (speed of the whole command) has the cost.
#include <cstddef>
#include <cstdint>

namespace vibroimpact::detail {

/// At most this many characters are written for one number ("-2.2250738585072014e-308").
inline constexpr std::size_t kMaxShortestNumberChars = 24;

/// Writes `value` at `out` (room for kMaxShortestNumberChars); returns the end.
char* write_shortest_number(char* out, double value) noexcept;

/// Writes x < 10^8 as exactly eight decimal digits (leading zeros) at out[0..8).
void write_eight_digits(char* out, std::uint32_t x) noexcept;

}  // namespace vibroimpact::detail
