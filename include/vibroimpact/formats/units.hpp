// SPDX-License-Identifier: MIT
#pragma once
// Physical quantities written as text, e.g. "5280 kN/m", "16 Hz", "127680 N*s/m", "30 deg",
// converted to SI doubles with dimension checking.
//
// Grammar:  quantity := number [unit],  unit := factor (('*' | '·' | '/' | ' ') factor)*,
//           factor := ( symbol | '(' unit ')' | '1' ) ['^' exponent].
// '/' binds like '*' and is left-associative ("kg/m/s" = kg/(m s)); the exponent may be
// negative or fractional ("N/m^1.5"). A space between symbols multiplies ("N s/m").
// Symbols: kg g t m s min h N J W Hz rpm rad deg ° Pa; SI prefixes
// p n u µ m c k M G apply to g m s N J W Hz Pa rad. Angles (rad, deg) are dimensionless.
#include <array>
#include <string>
#include <string_view>

namespace vibroimpact {

/// Exponents of kg, m, s. Exponents may be fractional (Hertz stiffness is N/m^1.5).
struct Dimension {
  double kg = 0.0;
  double m = 0.0;
  double s = 0.0;

  friend Dimension operator*(const Dimension& a, const Dimension& b) { return {a.kg + b.kg, a.m + b.m, a.s + b.s}; }
  friend Dimension operator/(const Dimension& a, const Dimension& b) { return {a.kg - b.kg, a.m - b.m, a.s - b.s}; }
  Dimension pow(double p) const { return {kg * p, m * p, s * p}; }
  /// Equal up to 1e-9 in every exponent.
  bool same_as(const Dimension& other) const;
};

namespace dimensions {
inline constexpr Dimension kDimensionless{0, 0, 0};
inline constexpr Dimension kMass{1, 0, 0};
inline constexpr Dimension kLength{0, 1, 0};
inline constexpr Dimension kTime{0, 0, 1};
inline constexpr Dimension kFrequency{0, 0, -1};      // Hz
inline constexpr Dimension kFrequencyRate{0, 0, -2};  // Hz/s
inline constexpr Dimension kVelocity{0, 1, -1};       // m/s
inline constexpr Dimension kAcceleration{0, 1, -2};   // m/s^2
inline constexpr Dimension kForce{1, 1, -2};          // N
inline constexpr Dimension kEnergy{1, 2, -2};         // J
inline constexpr Dimension kPower{1, 2, -3};          // W
inline constexpr Dimension kStiffness{1, 0, -2};      // N/m
inline constexpr Dimension kDamping{1, 0, -1};        // N*s/m
inline constexpr Dimension kMassPerEnergy{0, -2, 2};  // kg/J
inline constexpr Dimension kMassLength{1, 1, 0};      // kg*m (unbalance)
inline constexpr Dimension kSlowness{0, -1, 1};       // s/m (Hunt-Crossley lambda)
}  // namespace dimensions

/// A value in SI units with its dimension.
struct Quantity {
  double value = 0.0;
  Dimension dimension{};
};

/// Human-readable name of a dimension: "length", "frequency", "stiffness", ... or, for an
/// unnamed one, its SI unit ("kg*m^-1*s^-2").
std::string dimension_name(const Dimension& d);

/// The SI unit of a dimension written with the symbols above: "N/m", "Hz", "kg*m", "N*s/m".
std::string si_unit(const Dimension& d);

/// Parses "number [unit]". A bare number is dimensionless.
/// Throws vibroimpact::InputError with a message quoting the text, e.g.
///   unknown unit 'kNm' in "5 kNm" (known: ...)
Quantity parse_quantity(std::string_view text);

/// Parses and checks the dimension. Throws vibroimpact::InputError, e.g.
///   "16 mm" has dimension length, expected frequency (Hz)
double parse_quantity_as(std::string_view text, const Dimension& expected);

/// As parse_quantity_as(), but a bare number ("0.03") is taken as already in SI units of the
/// expected dimension. Used where a plain number means SI: case files and `--set`.
double parse_value_as(std::string_view text, const Dimension& expected);

}  // namespace vibroimpact
