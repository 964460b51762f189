// SPDX-License-Identifier: MIT
#pragma once
// Laws for the load mass m2(t) (paper section 1.2). Every law is stated by unambiguous
// physical quantities: the initial (total) mass m_initial, the final mass m_final (the cast
// alone, the floor of the process), a duration tau, and for the piecewise law a break point
// (t*, m(t*)). docs/model.md (section 7) maps them to the paper's symbols:
//   paper linear law   m2(t) = m2^0 (1 - t/tau) + m2^k   has  m2^0 = m_initial - m_final
//   paper eq. (4)-(5)  uses m2^0 = m_initial (the total).
#include <algorithm>
#include <cstddef>
#include <variant>
#include <vector>

namespace vibroimpact {

struct ConstantMass {
  double mass_kg = 5000.0;
};

/// m(t) = m_initial - (m_initial - m_final) t / tau for t <= tau, m_final after.
struct LinearMassLoss {
  double initial_mass_kg = 5000.0;
  double final_mass_kg = 2500.0;
  double duration_s = 120.0;  // tau
};

/// Eq. (4)-(5): linear from (0, m_initial) to (t*, m*), then linear to (tau, m_final).
struct PiecewiseLinearMassLoss {
  double initial_mass_kg = 5000.0;
  double break_time_s = 20.0;     // t*
  double break_mass_kg = 3500.0;  // m2(t*)
  double final_mass_kg = 2500.0;  // m2^k
  double duration_s = 120.0;      // tau
};

/// Eq. (6)-(7): dm/dt = -Ke N, N = power dissipated in the contact (W); m >= m_final.
struct EnergyDissipationMassLaw {
  double initial_mass_kg = 5000.0;
  double final_mass_kg = 2500.0;
  double ke_kg_per_j = 1e-5;  // Ke: kg of mold broken off per joule dissipated
};

/// Measured m(t) as a table (e.g. from CSV), linear interpolation, held constant outside.
struct TabulatedMass {
  std::vector<double> time_s;
  std::vector<double> mass_kg;
};

using MassLaw =
    std::variant<ConstantMass, LinearMassLoss, PiecewiseLinearMassLoss, EnergyDissipationMassLaw, TabulatedMass>;

/// The mass at t = 0, kg.
double initial_mass(const MassLaw& law);
/// The lowest mass the law can reach, kg.
double final_mass(const MassLaw& law);
/// True when m2 is a state variable driven by the dissipated power (the energy law).
bool mass_is_state(const MassLaw& law);
/// Prescribed laws: m(t) and dm/dt(t). Not valid for the energy law.
double prescribed_mass(const MassLaw& law, double t);
double prescribed_mass_rate(const MassLaw& law, double t);
/// Times where a prescribed law has a kink (t*, tau, table points): integration restarts there.
std::vector<double> mass_law_breakpoints(const MassLaw& law);

}  // namespace vibroimpact
