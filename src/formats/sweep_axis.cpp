// SPDX-License-Identifier: MIT
#include "vibroimpact/formats/sweep_axis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/formats/units.hpp"

namespace vibroimpact {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  for (;;) {
    const std::size_t at = s.find(sep);
    parts.push_back(trim(s.substr(0, at)));
    if (at == std::string_view::npos) return parts;
    s.remove_prefix(at + 1);
  }
}

}  // namespace

namespace {

// A value text without a unit: a plain number ("45", "4.5e-2").
bool is_bare_number(std::string_view text) {
  const std::string s(trim(text));
  if (s.empty()) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// A bare number is SI: "20mm:45:16" means 20 mm to 45 m. The two ends of a range of a
// dimensional key both carry a unit or neither does.
template <class Parts, class Fail>
void refuse_mixed_units(const Parts& parts, const Dimension& dim, Fail&& fail) {
  if (si_unit(dim) == "1") return;
  std::string bare, with_unit;
  for (const auto part : parts) {
    if (trim(part).empty()) continue;
    (is_bare_number(part) ? bare : with_unit) = std::string(trim(part));
  }
  if (!bare.empty() && !with_unit.empty())
    throw fail(fmt::format("'{}' carries a unit and '{}' does not: a bare number is SI ({} {}); give both a unit, "
                           "e.g. '{}' with the unit of '{}'",
                           with_unit, bare, bare, si_unit(dim), bare, with_unit));
}

}  // namespace

SweepAxis parse_sweep_axis(std::string_view spec, const CaseFile& c) {
  // The library names the field ("sweep.axes") and quotes the text; the CLI names its flag.
  auto fail = [&](const std::string& why) { return InputError::about_text("sweep.axes", std::string(spec), why); };
  const std::size_t eq = spec.find('=');
  if (eq == std::string_view::npos)
    throw fail("expected KEY=FROM:TO:COUNT or KEY=V1,V2,... (e.g. support.offset=20mm:45mm:64)");
  SweepAxis axis;
  axis.spec = std::string(spec);
  axis.key = std::string(trim(spec.substr(0, eq)));
  const std::string_view rhs = trim(spec.substr(eq + 1));
  if (axis.key.empty()) throw fail("no key before '='");
  if (rhs.empty()) throw fail("no values after '='");
  Dimension dim;
  try {
    if (!case_key_applies(c, axis.key))
      throw fail(fmt::format("key '{}' does not apply to this case (it needs {})", axis.key,
                             find_case_key(axis.key)->applies_to));
    dim = case_key_dimension(c, axis.key);
  } catch (const InvalidCase& e) {
    throw fail(e.what());
  }
  auto value = [&](std::string_view text, const char* what) {
    if (text.empty()) throw fail(fmt::format("empty {}", what));
    try {
      return parse_value_as(text, dim);
    } catch (const InputError& e) {
      throw fail(fmt::format("{} '{}': {}", what, text, e.why()));
    }
  };
  if (rhs.find(':') != std::string_view::npos) {
    const auto parts = split(rhs, ':');
    if (parts.size() != 3) throw fail("a range is FROM:TO:COUNT (three fields separated by ':')");
    refuse_mixed_units(std::vector<std::string_view>{parts[0], parts[1]}, dim, fail);
    const double from = value(parts[0], "FROM");
    const double to = value(parts[1], "TO");
    long count = 0;
    {
      const std::string count_text(parts[2]);
      std::size_t used = 0;
      try {
        count = std::stol(count_text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != count_text.size())
        throw fail(fmt::format("COUNT '{}' is not a whole number", count_text));
    }
    if (count < 1) throw fail(fmt::format("COUNT must be at least 1, got {}", count));
    if (count > 1'000'000) throw fail(fmt::format("COUNT {} is more than 1000000 points", count));
    if (count == 1 && from != to) throw fail("COUNT = 1 needs FROM = TO (use a list for one value)");
    if (count > 1 && from == to) throw fail("FROM and TO are equal: the range has one distinct value");
    for (long i = 0; i < count; ++i) {
      const double v = count == 1       ? from
                       : i == count - 1 ? to
                                        : from + (to - from) * static_cast<double>(i) / static_cast<double>(count - 1);
      axis.values.push_back(v);
    }
  } else {
    // A list may mix (each value stands alone, "12 Hz, 14Hz, 16"); a range's two ends may not.
    for (const auto part : split(rhs, ',')) axis.values.push_back(value(part, "value"));
    std::vector<double> sorted = axis.values;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) throw fail("the list repeats a value");
  }
  for (double v : axis.values) {
    if (!std::isfinite(v)) throw fail("values must be finite");
    CaseFile probe = c;
    try {
      set_case_value(probe, axis.key, v);
    } catch (const InvalidCase& e) {
      throw fail(e.what());
    }
  }
  return axis;
}

}  // namespace vibroimpact
