// SPDX-License-Identifier: MIT
#pragma once
// Display units of plot axes. Figures take data in SI base units (s, m, m/s, N, kg, J, Hz, ...)
// and convert it for display: an axis in DisplayUnit::Millimetre shows 1000 * (value in m).
#include <string>

namespace vibroimpact::plot {

enum class DisplayUnit {
  None,                  // dimensionless (multiplicity k, sigma, counts): factor 1, no unit
  Second,                // from s
  Millisecond,           // from s
  Hertz,                 // from Hz
  Metre,                 // from m
  Millimetre,            // from m
  MetrePerSecond,        // from m/s
  MillimetrePerSecond,   // from m/s
  Newton,                // from N
  Kilonewton,            // from N
  Kilogram,              // from kg
  Joule,                 // from J
  Kilojoule,             // from J
  NewtonPerMetre,        // from N/m
  KilonewtonPerMetre,    // from N/m (the paper's C = 5280 kN/m)
  NewtonSecondPerMetre,  // from N s/m (the paper's H = 127680 N s/m)
  Radian,                // from rad
  Degree,                // from rad
  MetrePerSecondSquared,  // from m/s^2
  StandardGravity,        // from m/s^2: g = 9.80665 m/s^2
};

/// Multiply a value in the SI base unit by this factor to get it in `unit`.
double si_to_display_factor(DisplayUnit unit);

/// The unit's symbol as shown on an axis ("mm", "kN", "m/s"); empty for DisplayUnit::None.
const char* unit_symbol(DisplayUnit unit);

/// "quantity, unit" (the axis-label convention of the paper's figures), or just the quantity
/// for DisplayUnit::None.
std::string axis_label(const std::string& quantity, DisplayUnit unit);

}  // namespace vibroimpact::plot
