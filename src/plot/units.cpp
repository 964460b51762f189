// SPDX-License-Identifier: MIT
#include "vibroimpact/plot/units.hpp"

#include <numbers>

namespace vibroimpact::plot {

double si_to_display_factor(DisplayUnit unit) {
  switch (unit) {
    case DisplayUnit::Millisecond:
    case DisplayUnit::Millimetre:
    case DisplayUnit::MillimetrePerSecond: return 1e3;
    case DisplayUnit::Kilonewton:
    case DisplayUnit::Kilojoule:
    case DisplayUnit::KilonewtonPerMetre: return 1e-3;
    case DisplayUnit::Degree: return 180.0 / std::numbers::pi;
    case DisplayUnit::StandardGravity: return 1.0 / 9.80665;
    default: return 1.0;
  }
}

const char* unit_symbol(DisplayUnit unit) {
  switch (unit) {
    case DisplayUnit::None: return "";
    case DisplayUnit::Second: return "s";
    case DisplayUnit::Millisecond: return "ms";
    case DisplayUnit::Hertz: return "Hz";
    case DisplayUnit::Metre: return "m";
    case DisplayUnit::Millimetre: return "mm";
    case DisplayUnit::MetrePerSecond: return "m/s";
    case DisplayUnit::MillimetrePerSecond: return "mm/s";
    case DisplayUnit::Newton: return "N";
    case DisplayUnit::Kilonewton: return "kN";
    case DisplayUnit::Kilogram: return "kg";
    case DisplayUnit::Joule: return "J";
    case DisplayUnit::Kilojoule: return "kJ";
    case DisplayUnit::NewtonPerMetre: return "N/m";
    case DisplayUnit::KilonewtonPerMetre: return "kN/m";
    case DisplayUnit::NewtonSecondPerMetre: return "N·s/m";
    case DisplayUnit::Radian: return "rad";
    case DisplayUnit::Degree: return "°";
    case DisplayUnit::MetrePerSecondSquared: return "m/s²";
    case DisplayUnit::StandardGravity: return "g";
  }
  return "";
}

std::string axis_label(const std::string& quantity, DisplayUnit unit) {
  const std::string symbol = unit_symbol(unit);
  if (symbol.empty()) return quantity;
  if (quantity.empty()) return symbol;
  return quantity + ", " + symbol;
}

}  // namespace vibroimpact::plot
