// SPDX-License-Identifier: MIT
#include "vibroimpact/model/mass_laws.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <type_traits>

namespace vibroimpact {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Index i with time[i] <= t < time[i + 1]; requires 2+ points and time[0] <= t < time.back().
std::size_t table_segment(const TabulatedMass& table, double t) {
  const auto it = std::upper_bound(table.time_s.begin(), table.time_s.end(), t);
  return static_cast<std::size_t>(it - table.time_s.begin()) - 1;
}

[[noreturn]] void energy_law_has_no_prescribed_mass(const char* what) {
  throw std::logic_error(std::string(what) + ": the energy law's mass is a state variable, not a function of time");
}

}  // namespace

double initial_mass(const MassLaw& law) {
  return std::visit(Overloaded{
                        [](const ConstantMass& l) { return l.mass_kg; },
                        [](const LinearMassLoss& l) { return l.initial_mass_kg; },
                        [](const PiecewiseLinearMassLoss& l) { return l.initial_mass_kg; },
                        [](const EnergyDissipationMassLaw& l) { return l.initial_mass_kg; },
                        [&law](const TabulatedMass&) { return prescribed_mass(law, 0.0); },
                    },
                    law);
}

double final_mass(const MassLaw& law) {
  return std::visit(Overloaded{
                        [](const ConstantMass& l) { return l.mass_kg; },
                        [](const LinearMassLoss& l) { return l.final_mass_kg; },
                        [](const PiecewiseLinearMassLoss& l) { return l.final_mass_kg; },
                        [](const EnergyDissipationMassLaw& l) { return l.final_mass_kg; },
                        [](const TabulatedMass& l) {
                          if (l.mass_kg.empty()) return kNaN;
                          return *std::min_element(l.mass_kg.begin(), l.mass_kg.end());
                        },
                    },
                    law);
}

bool mass_is_state(const MassLaw& law) { return std::holds_alternative<EnergyDissipationMassLaw>(law); }

double prescribed_mass(const MassLaw& law, double t) {
  return std::visit(
      Overloaded{
          [](const ConstantMass& l) { return l.mass_kg; },
          [t](const LinearMassLoss& l) {
            if (t <= 0.0) return l.initial_mass_kg;
            if (t >= l.duration_s) return l.final_mass_kg;
            return l.initial_mass_kg - (l.initial_mass_kg - l.final_mass_kg) * t / l.duration_s;
          },
          [t](const PiecewiseLinearMassLoss& l) {
            if (t <= 0.0) return l.initial_mass_kg;
            if (t < l.break_time_s)
              return l.initial_mass_kg - (l.initial_mass_kg - l.break_mass_kg) * t / l.break_time_s;
            if (t < l.duration_s)
              return l.break_mass_kg -
                     (l.break_mass_kg - l.final_mass_kg) * (t - l.break_time_s) / (l.duration_s - l.break_time_s);
            return l.final_mass_kg;
          },
          [](const EnergyDissipationMassLaw&) -> double { energy_law_has_no_prescribed_mass("prescribed_mass"); },
          [t](const TabulatedMass& l) {
            if (l.time_s.empty()) return kNaN;
            if (t <= l.time_s.front()) return l.mass_kg.front();
            if (t >= l.time_s.back()) return l.mass_kg.back();
            const std::size_t i = table_segment(l, t);
            const double s = (t - l.time_s[i]) / (l.time_s[i + 1] - l.time_s[i]);
            return l.mass_kg[i] + s * (l.mass_kg[i + 1] - l.mass_kg[i]);
          },
      },
      law);
}

double prescribed_mass_rate(const MassLaw& law, double t) {
  // One-sided (right) derivative at kinks, so a step starting at a breakpoint sees the new slope.
  return std::visit(
      Overloaded{
          [](const ConstantMass&) { return 0.0; },
          [t](const LinearMassLoss& l) {
            if (t < 0.0 || t >= l.duration_s) return 0.0;
            return -(l.initial_mass_kg - l.final_mass_kg) / l.duration_s;
          },
          [t](const PiecewiseLinearMassLoss& l) {
            if (t < 0.0 || t >= l.duration_s) return 0.0;
            if (t < l.break_time_s) return -(l.initial_mass_kg - l.break_mass_kg) / l.break_time_s;
            return -(l.break_mass_kg - l.final_mass_kg) / (l.duration_s - l.break_time_s);
          },
          [](const EnergyDissipationMassLaw&) -> double { energy_law_has_no_prescribed_mass("prescribed_mass_rate"); },
          [t](const TabulatedMass& l) {
            if (l.time_s.size() < 2 || t < l.time_s.front() || t >= l.time_s.back()) return 0.0;
            const std::size_t i = table_segment(l, t);
            return (l.mass_kg[i + 1] - l.mass_kg[i]) / (l.time_s[i + 1] - l.time_s[i]);
          },
      },
      law);
}

std::vector<double> mass_law_breakpoints(const MassLaw& law) {
  return std::visit(Overloaded{
                        [](const ConstantMass&) { return std::vector<double>{}; },
                        [](const LinearMassLoss& l) { return std::vector<double>{l.duration_s}; },
                        [](const PiecewiseLinearMassLoss& l) {
                          return std::vector<double>{l.break_time_s, l.duration_s};
                        },
                        [](const EnergyDissipationMassLaw&) { return std::vector<double>{}; },
                        [](const TabulatedMass& l) { return l.time_s; },
                    },
                    law);
}

}  // namespace vibroimpact
