// SPDX-License-Identifier: MIT
#pragma once
// Field lists of options structs: the one place a setting of a study is listed. A list holds,
// per field, its dotted name ("regime.max_multiplicity"), dimension, doc line, bounds, how it
// enters a study's identity, and where it lives in the struct (a pointer to member). The
// default is never written here: it is read from a default-constructed struct.
//
// One list drives: validate() (bounds, messages naming the field), readers (the design spec,
// the CLI's flags: set_field_text()), the sweep identity text (identity_text(): every field
// is in it or says why not) and the docs tables (markdown_table()).
//
// Names are the library's. A front end that spells them differently (the CLI's flags) keeps
// its own table from field name to its spelling.
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/units.hpp"

namespace vibroimpact {

/// The value of one field: unset (an empty optional), a boolean, an integer (also an enum:
/// the index of its choice), or a real number.
using FieldValue = std::variant<std::monostate, bool, long long, double>;

enum class FieldKind { Integer, Real, Boolean, OptionalReal, Choice };

/// Allowed values of a numeric field (SI). Unset bounds do not restrict.
struct FieldBounds {
  std::optional<double> min;
  std::optional<double> max;
  bool exclusive_min = false;  // min itself not allowed (e.g. "must be positive")
  bool exclusive_max = false;  // max itself not allowed
  bool zero_allowed = false;   // 0 allowed besides [min, max] (0 as "off")
  std::string zero_means;      // what 0 means, for the message, e.g. "no extra periods"
};

inline FieldBounds at_least(double v) {
  FieldBounds b;
  b.min = v;
  return b;
}
inline FieldBounds positive() {
  FieldBounds b;
  b.min = 0.0;
  b.exclusive_min = true;
  return b;
}
inline FieldBounds in_range(double lo, double hi) {
  FieldBounds b;
  b.min = lo;
  b.max = hi;
  return b;
}
/// (lo, hi): both ends excluded.
inline FieldBounds in_open_range(double lo, double hi) {
  FieldBounds b = in_range(lo, hi);
  b.exclusive_min = b.exclusive_max = true;
  return b;
}
/// (lo, hi]: lo excluded.
inline FieldBounds in_half_open_range(double lo, double hi) {
  FieldBounds b = in_range(lo, hi);
  b.exclusive_min = true;
  return b;
}

/// How a field enters a study's identity text (sweep_definition_text): one line
/// "LABEL = VALUE", a custom text, or not at all with the reason.
template <class S>
struct FieldIdentity {
  std::string label;                          // the line's name; empty: see below
  std::function<std::string(const S&)> text;  // custom value text (empty: the value)
  std::string covered_by;                     // another field's line carries this one
  std::string excluded_because;               // not in the identity, and why
};

template <class S>
struct OptionField {
  std::string name;  // dotted field name, e.g. "regime.max_multiplicity"
  FieldKind kind = FieldKind::Real;
  Dimension dimension = dimensions::kDimensionless;
  std::string doc;  // one line, with the unit
  FieldBounds bounds;
  std::vector<std::string> choices;  // names of an enum's values, in order (FieldKind::Choice)
  FieldIdentity<S> identity;
  std::function<FieldValue(const S&)> get;
  std::function<void(S&, const FieldValue&)> set;  // the value must be of the field's kind
};

template <class S>
using OptionFieldList = std::vector<OptionField<S>>;

namespace option_fields_detail {

template <class T>
constexpr FieldKind kind_of() {
  if constexpr (std::is_same_v<T, bool>) return FieldKind::Boolean;
  else if constexpr (std::is_same_v<T, std::optional<double>>) return FieldKind::OptionalReal;
  else if constexpr (std::is_enum_v<T>) return FieldKind::Choice;
  else if constexpr (std::is_integral_v<T>) return FieldKind::Integer;
  else return FieldKind::Real;
}

template <class T>
FieldValue to_value(const T& v) {
  if constexpr (std::is_same_v<T, bool>) return v;
  else if constexpr (std::is_same_v<T, std::optional<double>>) return v ? FieldValue{*v} : FieldValue{};
  else if constexpr (std::is_enum_v<T>) return static_cast<long long>(v);
  else if constexpr (std::is_integral_v<T>) return static_cast<long long>(v);
  else return static_cast<double>(v);
}

template <class T>
T from_value(const FieldValue& v) {
  if constexpr (std::is_same_v<T, bool>) return std::get<bool>(v);
  else if constexpr (std::is_same_v<T, std::optional<double>>)
    return std::holds_alternative<double>(v) ? std::optional<double>(std::get<double>(v)) : std::nullopt;
  else if constexpr (std::is_enum_v<T> || std::is_integral_v<T>) return static_cast<T>(std::get<long long>(v));
  else return std::get<double>(v);
}

}  // namespace option_fields_detail

/// A field stored in member `m` of S.
template <class S, class T>
OptionField<S> field(std::string name, T S::*m, Dimension dimension, std::string doc, FieldBounds bounds = {},
                     FieldIdentity<S> identity = {}) {
  OptionField<S> f;
  f.name = std::move(name);
  f.kind = option_fields_detail::kind_of<T>();
  f.dimension = dimension;
  f.doc = std::move(doc);
  f.bounds = std::move(bounds);
  f.identity = std::move(identity);
  f.get = [m](const S& s) { return option_fields_detail::to_value(s.*m); };
  f.set = [m, name = f.name](S& s, const FieldValue& v) {
    // A whole number beyond the member's type would wrap (2e9 into an int, -1 into an
    // unsigned seed): refused, never clamped.
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      if (const auto* i = std::get_if<long long>(&v); i && !std::in_range<T>(*i))
        throw InvalidOption(name, "must be a whole number in " + std::to_string(std::numeric_limits<T>::min()) + ".." +
                                      std::to_string(std::numeric_limits<T>::max()) + ", got " + std::to_string(*i));
    }
    s.*m = option_fields_detail::from_value<T>(v);
  };
  return f;
}

/// An enum field; `choices` names its values in the order of their underlying values 0, 1, ...
template <class S, class E>
OptionField<S> choice_field(std::string name, E S::*m, std::vector<std::string> choices, std::string doc,
                            FieldIdentity<S> identity = {}) {
  static_assert(std::is_enum_v<E>);
  OptionField<S> f = field(std::move(name), m, dimensions::kDimensionless, std::move(doc), {}, std::move(identity));
  f.choices = std::move(choices);
  return f;
}

/// The fields of a nested struct, reached by `access` (a generic lambda that returns the
/// inner struct of a const or mutable Outer, e.g. `[](auto& o) -> auto& { return o.regime; }`);
/// names get `prefix` in front, identities are kept.
template <class Outer, class Inner, class Access>
void append_nested(OptionFieldList<Outer>& out, Access access, const OptionFieldList<Inner>& inner,
                   const std::string& prefix = "") {
  for (const auto& fi : inner) {
    OptionField<Outer> f;
    f.name = prefix + fi.name;
    f.kind = fi.kind;
    f.dimension = fi.dimension;
    f.doc = fi.doc;
    f.bounds = fi.bounds;
    f.choices = fi.choices;
    f.identity.label = fi.identity.label;
    f.identity.covered_by = fi.identity.covered_by.empty() ? "" : prefix + fi.identity.covered_by;
    f.identity.excluded_because = fi.identity.excluded_because;
    if (fi.identity.text) f.identity.text = [access, t = fi.identity.text](const Outer& o) { return t(access(o)); };
    f.get = [access, g = fi.get](const Outer& o) { return g(access(o)); };
    f.set = [access, s = fi.set](Outer& o, const FieldValue& v) { s(access(o), v); };
    out.push_back(std::move(f));
  }
}

/// The same for a member `m` of Outer.
template <class Outer, class Inner>
void append_nested(OptionFieldList<Outer>& out, Inner Outer::*m, const OptionFieldList<Inner>& inner,
                   const std::string& prefix = "") {
  append_nested(
      out, [m](auto& o) -> auto& { return o.*m; }, inner, prefix);
}

/// The field of that name, or nullptr.
template <class S>
const OptionField<S>* find_field(const OptionFieldList<S>& list, std::string_view name) {
  for (const auto& f : list)
    if (f.name == name) return &f;
  return nullptr;
}

// ---- Text of values -------------------------------------------------------------------------

/// The value as text: integers and reals in shortest round-trip form, booleans true/false, an
/// enum by its choice name, an unset optional as "unset".
std::string field_value_text(FieldKind kind, const std::vector<std::string>& choices, const FieldValue& v);

/// The bounds as text, e.g. "1..64", "> 0", ">= 0", "0 or >= 16"; "" when unbounded.
std::string field_bounds_text(const FieldBounds& b);

/// "" when the value is within the bounds, otherwise why not (e.g. "must be at least 1, got 0").
std::string field_bounds_violation(const FieldBounds& b, FieldKind kind, const FieldValue& v);

/// Parses text for a field of this kind: a quantity in `dimension` (units.hpp) for reals, a
/// whole number for integers, true/false for booleans, a choice name for enums, "" or "unset"
/// for an unset optional. Throws InvalidOption(name, why).
FieldValue parse_field_text(const std::string& name, FieldKind kind, const Dimension& dimension,
                            const std::vector<std::string>& choices, const std::string& text);

template <class S>
std::string field_text(const OptionField<S>& f, const S& s) {
  return field_value_text(f.kind, f.choices, f.get(s));
}

/// Sets the field from text (parse_field_text). Throws InvalidOption naming the field.
template <class S>
void set_field_text(const OptionField<S>& f, S& s, const std::string& text) {
  f.set(s, parse_field_text(f.name, f.kind, f.dimension, f.choices, text));
}

/// Throws InvalidOption naming the first field whose value is out of its bounds.
template <class S>
void validate_fields(const OptionFieldList<S>& list, const S& s) {
  for (const auto& f : list) {
    const std::string why = field_bounds_violation(f.bounds, f.kind, f.get(s));
    if (!why.empty()) throw InvalidOption(f.name, why);
  }
}

/// The identity lines of every field that has one, "LABEL = VALUE\n" each, in list order.
template <class S>
std::string identity_text(const OptionFieldList<S>& list, const S& s) {
  std::string out;
  for (const auto& f : list) {
    if (f.identity.label.empty()) continue;
    out += f.identity.label + " = " + (f.identity.text ? f.identity.text(s) : field_text(f, s)) + "\n";
  }
  return out;
}

/// A markdown table of the fields: field, default (from a default-constructed S), unit,
/// allowed values, meaning. One row per field, in list order; the docs hold it verbatim.
template <class S>
std::string markdown_table(const OptionFieldList<S>& list) {
  const S defaults{};
  std::string out = "| field | default | unit | allowed | meaning |\n|---|---|---|---|---|\n";
  for (const auto& f : list) {
    std::string allowed = f.kind == FieldKind::Choice ? "" : field_bounds_text(f.bounds);
    if (f.kind == FieldKind::Choice)
      for (std::size_t i = 0; i < f.choices.size(); ++i) allowed += (i ? " \\| " : "") + f.choices[i];
    if (f.kind == FieldKind::Boolean) allowed = "true \\| false";
    const std::string unit = f.kind == FieldKind::Real || f.kind == FieldKind::OptionalReal ? si_unit(f.dimension) : "";
    std::string doc;
    for (char ch : f.doc) doc += ch == '|' ? std::string("\\|") : std::string(1, ch);
    out += "| `" + f.name + "` | " + field_text(f, defaults) + " | " + unit + " | " + allowed + " | " + doc + " |\n";
  }
  return out;
}

}  // namespace vibroimpact
