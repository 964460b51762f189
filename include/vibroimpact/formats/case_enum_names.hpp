// SPDX-License-Identifier: MIT
#pragma once
// The spellings of the case file's choice keys (load.law, contact.law, excitation.kind,
// initial.kind, solver.method, load.reactive_term) and their conversion both ways.
// These names are part of the file format (docs/case-file-schema.md): never rename one.
#include <optional>
#include <string>
#include <string_view>

#include "vibroimpact/model/case.hpp"
#include "vibroimpact/model/run_settings.hpp"

namespace vibroimpact {

/// "constant" | "linear" | "piecewise_linear" | "energy" | "table"
std::string_view mass_law_name(const MassLaw& law);
/// "taylor" | "kelvin_voigt" | "hunt_crossley" | "hertz" | "restitution"
std::string_view contact_law_name(const ContactLaw& law);
/// "force" | "unbalance" | "motion"
std::string_view excitation_kind_name(ExcitationKind kind);
/// "zero" | "static" | "given"
std::string_view initial_condition_kind_name(InitialConditionKind kind);
/// "dopri5" | "rk4" | "rosenbrock" | "auto" | "dop853" | "exact_flight"
std::string_view integration_method_name(IntegrationMethod method);
/// "none" | "meshchersky"
std::string_view reactive_term_name(ReactiveTerm term);

/// A default-constructed law of that name (the struct's in-class defaults), or nullopt.
std::optional<MassLaw> mass_law_from_name(std::string_view name);
std::optional<ContactLaw> contact_law_from_name(std::string_view name);
std::optional<ExcitationKind> excitation_kind_from_name(std::string_view name);
std::optional<InitialConditionKind> initial_condition_kind_from_name(std::string_view name);
std::optional<IntegrationMethod> integration_method_from_name(std::string_view name);
std::optional<ReactiveTerm> reactive_term_from_name(std::string_view name);

/// The accepted names joined by " | ", for error messages and --help.
std::string mass_law_names();
std::string contact_law_names();
std::string excitation_kind_names();
std::string initial_condition_kind_names();
std::string integration_method_names();
std::string reactive_term_names();

}  // namespace vibroimpact
