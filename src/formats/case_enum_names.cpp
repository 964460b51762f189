// SPDX-License-Identifier: MIT
#include "vibroimpact/formats/case_enum_names.hpp"

#include <array>
#include <utility>
#include <variant>

namespace vibroimpact {
namespace {

// Index i of each table is the variant index / enumerator order of the model type.
constexpr std::array<std::string_view, 5> kMassLawNames = {"constant", "linear", "piecewise_linear", "energy", "table"};
constexpr std::array<std::string_view, 5> kContactLawNames = {"taylor", "kelvin_voigt", "hunt_crossley", "hertz",
                                                              "restitution"};
constexpr std::array<std::string_view, 3> kExcitationKindNames = {"force", "unbalance", "motion"};
constexpr std::array<std::string_view, 3> kInitialKindNames = {"zero", "static", "given"};
constexpr std::array<std::string_view, 6> kMethodNames = {"dopri5", "rk4", "rosenbrock", "auto", "dop853",
                                                          "exact_flight"};
constexpr std::array<std::string_view, 2> kReactiveTermNames = {"none", "meshchersky"};

static_assert(std::variant_size_v<MassLaw> == kMassLawNames.size());
static_assert(std::variant_size_v<ContactLaw> == kContactLawNames.size());

template <std::size_t N>
std::optional<std::size_t> index_of(const std::array<std::string_view, N>& names, std::string_view name) {
  for (std::size_t i = 0; i < N; ++i)
    if (names[i] == name) return i;
  return std::nullopt;
}

template <std::size_t N>
std::string joined(const std::array<std::string_view, N>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += " | ";
    out += n;
  }
  return out;
}

template <class Variant, std::size_t... I>
Variant variant_by_index(std::size_t index, std::index_sequence<I...>) {
  Variant v;
  ((index == I ? (v = std::variant_alternative_t<I, Variant>{}, 0) : 0), ...);
  return v;
}

template <class Enum, std::size_t N>
std::optional<Enum> enum_from_name(const std::array<std::string_view, N>& names, std::string_view name) {
  const auto i = index_of(names, name);
  if (!i) return std::nullopt;
  return static_cast<Enum>(*i);
}

}  // namespace

std::string_view mass_law_name(const MassLaw& law) { return kMassLawNames[law.index()]; }
std::string_view contact_law_name(const ContactLaw& law) { return kContactLawNames[law.index()]; }
std::string_view excitation_kind_name(ExcitationKind kind) {
  return kExcitationKindNames[static_cast<std::size_t>(kind)];
}
std::string_view initial_condition_kind_name(InitialConditionKind kind) {
  return kInitialKindNames[static_cast<std::size_t>(kind)];
}
std::string_view integration_method_name(IntegrationMethod method) {
  return kMethodNames[static_cast<std::size_t>(method)];
}
std::string_view reactive_term_name(ReactiveTerm term) { return kReactiveTermNames[static_cast<std::size_t>(term)]; }

std::optional<MassLaw> mass_law_from_name(std::string_view name) {
  const auto i = index_of(kMassLawNames, name);
  if (!i) return std::nullopt;
  return variant_by_index<MassLaw>(*i, std::make_index_sequence<std::variant_size_v<MassLaw>>{});
}
std::optional<ContactLaw> contact_law_from_name(std::string_view name) {
  const auto i = index_of(kContactLawNames, name);
  if (!i) return std::nullopt;
  return variant_by_index<ContactLaw>(*i, std::make_index_sequence<std::variant_size_v<ContactLaw>>{});
}
std::optional<ExcitationKind> excitation_kind_from_name(std::string_view name) {
  return enum_from_name<ExcitationKind>(kExcitationKindNames, name);
}
std::optional<InitialConditionKind> initial_condition_kind_from_name(std::string_view name) {
  return enum_from_name<InitialConditionKind>(kInitialKindNames, name);
}
std::optional<IntegrationMethod> integration_method_from_name(std::string_view name) {
  return enum_from_name<IntegrationMethod>(kMethodNames, name);
}
std::optional<ReactiveTerm> reactive_term_from_name(std::string_view name) {
  return enum_from_name<ReactiveTerm>(kReactiveTermNames, name);
}

std::string mass_law_names() { return joined(kMassLawNames); }
std::string contact_law_names() { return joined(kContactLawNames); }
std::string excitation_kind_names() { return joined(kExcitationKindNames); }
std::string initial_condition_kind_names() { return joined(kInitialKindNames); }
std::string integration_method_names() { return joined(kMethodNames); }
std::string reactive_term_names() { return joined(kReactiveTermNames); }

}  // namespace vibroimpact
