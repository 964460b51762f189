// SPDX-License-Identifier: MIT
#include "vibroimpact/formats/units.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"

namespace vibroimpact {
namespace {

using namespace dimensions;

struct UnitSymbol {
  std::string_view symbol;
  double factor;  // SI value of one unit
  Dimension dimension;
  bool takes_prefix;
};

// Exact symbols are matched before prefix + symbol, so "min", "mm", "h" and "Pa" are
// unambiguous ("h" is the hour, never the hecto prefix).
constexpr double kPi = std::numbers::pi;
constexpr UnitSymbol kUnits[] = {
    {"g", 1e-3, kMass, true},
    {"t", 1e3, kMass, false},
    {"m", 1.0, kLength, true},
    {"s", 1.0, kTime, true},
    {"min", 60.0, kTime, false},
    {"h", 3600.0, kTime, false},
    {"N", 1.0, kForce, true},
    {"J", 1.0, kEnergy, true},
    {"W", 1.0, kPower, true},
    {"Hz", 1.0, kFrequency, true},
    {"rpm", 1.0 / 60.0, kFrequency, false},
    {"rad", 1.0, kDimensionless, true},
    {"deg", kPi / 180.0, kDimensionless, false},
    {"\xC2\xB0", kPi / 180.0, kDimensionless, false},  // °
    {"Pa", 1.0, {1, -1, -2}, true},
};

struct Prefix {
  std::string_view symbol;
  double factor;
};
constexpr Prefix kPrefixes[] = {
    {"p", 1e-12},
    {"n", 1e-9},
    {"u", 1e-6},
    {"\xC2\xB5", 1e-6} /* µ micro sign */,
    {"\xCE\xBC", 1e-6} /* μ greek mu */,
    {"m", 1e-3},
    {"c", 1e-2},
    {"k", 1e3},
    {"M", 1e6},
    {"G", 1e9},
};

std::string known_units_list() {
  std::string list;
  for (const auto& u : kUnits) {
    if (!list.empty()) list += ' ';
    list += u.symbol;
  }
  return list + " (prefixes p n u m c k M G)";
}

std::optional<Quantity> lookup_symbol(std::string_view symbol) {
  for (const auto& u : kUnits)
    if (u.symbol == symbol) return Quantity{u.factor, u.dimension};
  for (const auto& p : kPrefixes) {
    if (symbol.size() <= p.symbol.size() || !symbol.starts_with(p.symbol)) continue;
    const std::string_view rest = symbol.substr(p.symbol.size());
    for (const auto& u : kUnits)
      if (u.takes_prefix && u.symbol == rest) return Quantity{p.factor * u.factor, u.dimension};
  }
  return std::nullopt;
}

bool is_symbol_byte(char ch) {
  const auto c = static_cast<unsigned char>(ch);
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c >= 0x80;
}

// Recursive-descent parser over the unit part of a quantity string.
class UnitParser {
 public:
  UnitParser(std::string_view unit, std::string_view whole) : text_(unit), whole_(whole) {}

  Quantity parse() {
    Quantity q = parse_product();
    skip_spaces();
    if (pos_ < text_.size()) fail(fmt::format("unexpected '{}'", rest_char()));
    return q;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(fmt::format("bad unit in \"{}\": {}", whole_, why));
  }
  std::string rest_char() const {
    std::size_t n = 1;
    while (pos_ + n < text_.size() && (static_cast<unsigned char>(text_[pos_ + n]) & 0xC0) == 0x80) ++n;
    return std::string(text_.substr(pos_, n));
  }
  void skip_spaces() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }
  bool at_middle_dot() const { return text_.substr(pos_).starts_with("\xC2\xB7"); }

  Quantity parse_product() {
    Quantity q = parse_factor();
    for (;;) {
      skip_spaces();
      if (pos_ >= text_.size() || text_[pos_] == ')') return q;
      bool divide = false;
      if (text_[pos_] == '*') {
        ++pos_;
      } else if (at_middle_dot()) {
        pos_ += 2;
      } else if (text_[pos_] == '/') {
        divide = true;
        ++pos_;
      } else if (is_symbol_byte(text_[pos_]) || text_[pos_] == '(') {
        // implicit product: "N s/m"
      } else {
        return q;
      }
      skip_spaces();
      const Quantity rhs = parse_factor();
      if (divide) {
        q.value /= rhs.value;
        q.dimension = q.dimension / rhs.dimension;
      } else {
        q.value *= rhs.value;
        q.dimension = q.dimension * rhs.dimension;
      }
    }
  }

  Quantity parse_factor() {
    skip_spaces();
    Quantity base;
    if (pos_ >= text_.size()) fail("a unit symbol is missing at the end");
    if (text_[pos_] == '(') {
      // Each level is a recursion: the depth is bounded so no input can exhaust the stack.
      if (++depth_ > kMaxNesting) fail(fmt::format("parentheses nested deeper than {}", kMaxNesting));
      ++pos_;
      base = parse_product();
      --depth_;
      skip_spaces();
      if (pos_ >= text_.size() || text_[pos_] != ')') fail("missing ')'");
      ++pos_;
    } else if (text_[pos_] == '1') {
      ++pos_;
      base = Quantity{1.0, kDimensionless};
    } else if (is_symbol_byte(text_[pos_]) && !at_middle_dot()) {
      const std::size_t start = pos_;
      while (pos_ < text_.size() && is_symbol_byte(text_[pos_]) && !at_middle_dot()) ++pos_;
      const std::string_view symbol = text_.substr(start, pos_ - start);
      const auto found = lookup_symbol(symbol);
      if (!found)
        throw InputError(fmt::format("unknown unit '{}' in \"{}\" (known: {})", symbol, whole_, known_units_list()));
      base = *found;
    } else {
      fail(fmt::format("expected a unit symbol, found '{}'", rest_char()));
    }
    skip_spaces();
    if (pos_ < text_.size() && text_[pos_] == '^') {
      ++pos_;
      skip_spaces();
      double exponent = 0.0;
      const char* first = text_.data() + pos_;
      const char* last = text_.data() + text_.size();
      if (first < last && *first == '+') ++first;
      const auto [ptr, ec] = std::from_chars(first, last, exponent);
      if (ec != std::errc() || !std::isfinite(exponent)) fail("'^' must be followed by a number");
      pos_ = static_cast<std::size_t>(ptr - text_.data());
      if (!(std::abs(exponent) <= kMaxExponent))
        fail(fmt::format("exponent {} is out of range (at most {} in magnitude)", exponent, kMaxExponent));
      base.value = std::pow(base.value, exponent);
      base.dimension = base.dimension.pow(exponent);
      for (double e : {base.dimension.kg, base.dimension.m, base.dimension.s})
        if (!(std::abs(e) <= kMaxExponent))
          fail(fmt::format("the unit's dimension has an exponent {} beyond {} in magnitude", e, kMaxExponent));
    }
    return base;
  }

  static constexpr int kMaxNesting = 64;        // parentheses
  static constexpr double kMaxExponent = 64.0;  // |p| of a '^p' and of the resulting dimension
  std::string_view text_;
  std::string_view whole_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

struct NamedDimension {
  Dimension dimension;
  std::string_view name;
  std::string_view unit;
};
constexpr NamedDimension kNamedDimensions[] = {
    {kDimensionless, "dimensionless", "1"},
    {kMass, "mass", "kg"},
    {kLength, "length", "m"},
    {kTime, "time", "s"},
    {kFrequency, "frequency", "Hz"},
    {kFrequencyRate, "frequency rate", "Hz/s"},
    {kVelocity, "velocity", "m/s"},
    {kAcceleration, "acceleration", "m/s^2"},
    {kForce, "force", "N"},
    {kEnergy, "energy", "J"},
    {kPower, "power", "W"},
    {kStiffness, "stiffness", "N/m"},
    {kDamping, "damping", "N*s/m"},
    {kMassPerEnergy, "mass per energy", "kg/J"},
    {kMassLength, "mass times length", "kg*m"},
    {kSlowness, "inverse velocity", "s/m"},
    {{1, -1, -2}, "pressure", "Pa"},
    {{1, -0.5, -2}, "Hertz stiffness", "N/m^1.5"},
};

std::string format_exponent(double e) {
  if (e == std::round(e)) return fmt::format("{}", static_cast<long>(std::round(e)));
  return fmt::format("{}", e);
}

}  // namespace

bool Dimension::same_as(const Dimension& o) const {
  constexpr double tol = 1e-9;
  return std::abs(kg - o.kg) < tol && std::abs(m - o.m) < tol && std::abs(s - o.s) < tol;
}

std::string si_unit(const Dimension& d) {
  for (const auto& n : kNamedDimensions)
    if (n.dimension.same_as(d) && n.name != "pressure") return std::string(n.unit);
  // Mass to the first power reads best in newtons: kg m^-1 = N s^2/m^2.
  const bool force_based = std::abs(d.kg - 1.0) < 1e-9;
  const double m = force_based ? d.m - 1.0 : d.m;
  const double s = force_based ? d.s + 2.0 : d.s;
  std::string numerator = force_based ? "N" : (std::abs(d.kg) < 1e-9 ? "" : "kg");
  if (!force_based && !numerator.empty() && std::abs(d.kg - 1.0) >= 1e-9) {
    numerator += '^';
    numerator += format_exponent(d.kg);
  }
  std::string denominator;
  const auto append = [](std::string& out, std::string_view symbol, double e) {
    if (!out.empty()) out += '*';
    out += symbol;
    if (std::abs(e - 1.0) >= 1e-9) {
      out += '^';
      out += format_exponent(e);
    }
  };
  if (m > 1e-9) append(numerator, "m", m);
  if (s > 1e-9) append(numerator, "s", s);
  if (m < -1e-9) append(denominator, "m", -m);
  if (s < -1e-9) append(denominator, "s", -s);
  if (numerator.empty()) numerator.push_back('1');
  return denominator.empty() ? numerator : numerator + "/" + denominator;
}

std::string dimension_name(const Dimension& d) {
  for (const auto& n : kNamedDimensions)
    if (n.dimension.same_as(d)) return std::string(n.name);
  return si_unit(d);
}

Quantity parse_quantity(std::string_view text) {
  const std::string_view t = trim(text);
  if (t.empty()) throw InputError("empty quantity: expected a number with an optional unit, e.g. \"16 Hz\"");
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (*first == '+') ++first;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) throw InputError(fmt::format("number out of range in \"{}\"", text));
  if (ec != std::errc())
    throw InputError(fmt::format("\"{}\" does not start with a number (expected e.g. \"16 Hz\")", text));
  const std::string_view unit = trim(t.substr(static_cast<std::size_t>(ptr - t.data())));
  if (unit.empty()) return Quantity{value, kDimensionless};
  const Quantity u = UnitParser(unit, t).parse();
  return Quantity{value * u.value, u.dimension};
}

double parse_quantity_as(std::string_view text, const Dimension& expected) {
  const Quantity q = parse_quantity(text);
  if (!q.dimension.same_as(expected)) {
    const std::string_view t = trim(text);
    if (q.dimension.same_as(kDimensionless))
      throw InputError(
          fmt::format("\"{}\" has no unit, expected {} ({})", t, dimension_name(expected), si_unit(expected)));
    throw InputError(fmt::format("\"{}\" has dimension {}, expected {} ({})", t, dimension_name(q.dimension),
                                 dimension_name(expected), si_unit(expected)));
  }
  return q.value;
}

double parse_value_as(std::string_view text, const Dimension& expected) {
  const Quantity q = parse_quantity(text);
  const std::string_view t = trim(text);
  const bool bare_number = t.find_first_not_of("0123456789+-.eE") == std::string_view::npos;
  if (bare_number) return q.value;
  return parse_quantity_as(text, expected);
}

}  // namespace vibroimpact
