// SPDX-License-Identifier: MIT
#pragma once
// "Did you mean ...?" for misspelt keys and names.
#include <span>
#include <string>
#include <string_view>

namespace vibroimpact {

/// Levenshtein edit distance (bytes).
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word`: edit distance at most max(2, |word| / 3), or else a
/// candidate whose last dotted component equals the word's last component
/// ("stiffness" -> "support.stiffness"). Empty when nothing is close.
std::string nearest_name(std::string_view word, std::span<const std::string> candidates);

/// " (did you mean 'x'?)" or "" — ready to append to a message.
std::string did_you_mean(std::string_view word, std::span<const std::string> candidates);

}  // namespace vibroimpact
