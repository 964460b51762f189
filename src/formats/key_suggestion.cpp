// SPDX-License-Identifier: MIT
#include "vibroimpact/formats/key_suggestion.hpp"

#include <algorithm>
#include <limits>
#include <vector>

namespace vibroimpact {
namespace {
std::string_view last_component(std::string_view key) {
  const auto dot = key.rfind('.');
  return dot == std::string_view::npos ? key : key.substr(dot + 1);
}
}  // namespace

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string nearest_name(std::string_view word, std::span<const std::string> candidates) {
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  std::size_t best = std::numeric_limits<std::size_t>::max();
  std::string best_name;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best) {
      best = d;
      best_name = c;
    }
  }
  if (best <= limit) return best_name;
  // Same leaf name in another table, e.g. "stiffness" at top level.
  const std::string_view leaf = last_component(word);
  for (const auto& c : candidates)
    if (last_component(c) == leaf) return c;
  // A misspelt leaf in the right table: compare leaves among keys of the same table.
  const auto dot = word.rfind('.');
  if (dot != std::string_view::npos) {
    const std::string_view table = word.substr(0, dot + 1);
    best = std::numeric_limits<std::size_t>::max();
    for (const auto& c : candidates) {
      if (!std::string_view(c).starts_with(table)) continue;
      const std::size_t d = edit_distance(leaf, last_component(c));
      if (d < best) {
        best = d;
        best_name = c;
      }
    }
    if (best <= std::max<std::size_t>(2, leaf.size() / 3)) return best_name;
  }
  return {};
}

std::string did_you_mean(std::string_view word, std::span<const std::string> candidates) {
  const std::string n = nearest_name(word, candidates);
  return n.empty() ? std::string() : " (did you mean '" + n + "'?)";
}

}  // namespace vibroimpact
