// SPDX-License-Identifier: MIT
#include "vibroimpact/formats/option_fields.hpp"

#include <fmt/format.h>

#include "vibroimpact/formats/key_suggestion.hpp"

namespace vibroimpact {
namespace {

double numeric(const FieldValue& v) {
  if (const auto* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(&v)) return *d;
  return 0.0;
}

std::string number_text(double v) { return fmt::format("{}", v); }

}  // namespace

std::string field_value_text(FieldKind kind, const std::vector<std::string>& choices, const FieldValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return "unset";
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const auto* i = std::get_if<long long>(&v)) {
    if (kind == FieldKind::Choice && *i >= 0 && static_cast<std::size_t>(*i) < choices.size())
      return choices[static_cast<std::size_t>(*i)];
    return fmt::format("{}", *i);
  }
  return number_text(std::get<double>(v));
}

std::string field_bounds_text(const FieldBounds& b) {
  std::string t;
  if (b.min && b.max && (b.exclusive_min || b.exclusive_max))
    t = fmt::format("{}{}, {}{}", b.exclusive_min ? "(" : "[", number_text(*b.min), number_text(*b.max),
                    b.exclusive_max ? ")" : "]");
  else if (b.min && b.max) t = fmt::format("{}..{}", number_text(*b.min), number_text(*b.max));
  else if (b.min) t = fmt::format("{} {}", b.exclusive_min ? ">" : ">=", number_text(*b.min));
  else if (b.max) t = fmt::format("<= {}", number_text(*b.max));
  if (b.zero_allowed && !t.empty()) t = "0 or " + t;
  return t;
}

std::string field_bounds_violation(const FieldBounds& b, FieldKind kind, const FieldValue& v) {
  if (kind == FieldKind::Boolean || kind == FieldKind::Choice || std::holds_alternative<std::monostate>(v)) return "";
  const double x = numeric(v);
  const std::string got = field_value_text(kind, {}, v);
  if (!std::isfinite(x)) return fmt::format("must be a finite number, got {}", got);
  if (b.zero_allowed && x == 0.0) return "";
  const bool below = b.min && (b.exclusive_min ? !(x > *b.min) : !(x >= *b.min));
  const bool above = b.max && (b.exclusive_max ? !(x < *b.max) : !(x <= *b.max));
  if (!below && !above) return "";
  std::string rule;
  if (b.min && b.max) {
    FieldBounds range = b;
    range.zero_allowed = false;
    rule = "must be in " + field_bounds_text(range);
  } else if (b.min && b.exclusive_min && *b.min == 0.0) rule = "must be positive";
  else if (b.min && b.exclusive_min) rule = fmt::format("must be more than {}", number_text(*b.min));
  else if (b.min && *b.min == 0.0) rule = "must not be negative";
  else if (b.min) rule = fmt::format("must be at least {}", number_text(*b.min));
  else rule = fmt::format("must be at most {}", number_text(*b.max));
  if (b.zero_allowed) {
    const std::string zero = b.zero_means.empty() ? "0" : fmt::format("0 ({})", b.zero_means);
    rule = fmt::format("must be {} or {}", zero, rule.substr(std::string("must be ").size()));
  }
  return fmt::format("{}, got {}", rule, got);
}

FieldValue parse_field_text(const std::string& name, FieldKind kind, const Dimension& dimension,
                            const std::vector<std::string>& choices, const std::string& text) {
  switch (kind) {
    case FieldKind::Boolean:
      if (text == "true") return true;
      if (text == "false") return false;
      throw InvalidOption(name, fmt::format("expected true or false, got '{}'", text));
    case FieldKind::Choice:
      for (std::size_t i = 0; i < choices.size(); ++i)
        if (choices[i] == text) return static_cast<long long>(i);
      throw InvalidOption(name, fmt::format("unknown choice '{}'{}", text, did_you_mean(text, choices)));
    case FieldKind::Integer: {
      std::size_t used = 0;
      long long v = 0;
      try {
        v = std::stoll(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != text.size())
        throw InvalidOption(name, fmt::format("expected a whole number, got '{}'", text));
      return v;
    }
    case FieldKind::OptionalReal:
      if (text.empty() || text == "unset") return std::monostate{};
      [[fallthrough]];
    case FieldKind::Real: try { return parse_value_as(text, dimension);
      } catch (const InputError& e) {
        throw InvalidOption(name, e.why());
      }
  }
  return std::monostate{};
}

}  // namespace vibroimpact
