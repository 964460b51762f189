// SPDX-License-Identifier: MIT
#pragma once
// The one registry of every numeric case key: its dotted path (as in the case file,
// docs/case-file-schema.md), dimension, SI unit and meaning. The TOML reader and writer,
// `--set`, sweeps (`--vary`) and identification all address case-file fields through it.
//
// A key addresses a CaseFile (formats/case_file.hpp): the machine keys its Case, the solver.*
// and output.* keys its run settings. The overloads on a Case take the machine keys only (a
// run setting is not part of the machine: InvalidCase); design and identification, which
// vary the machine, use them.
//
// Key names are part of the file format. Multi-stage supports: `support.stage.K.stiffness`
// and `support.stage.K.offset`, K = 2..9, is the (K-1)-th extra stage (C_K in
// model/support.hpp); stage 1 is `support.stiffness`. The dual-spring shorthand
// `support.extra_stiffness` / `support.offset` is the same field as stage 2.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/formats/units.hpp"
#include "vibroimpact/model/case.hpp"

namespace vibroimpact {

struct KeyInfo {
  std::string key;         // dotted path, e.g. "contact.stiffness"
  Dimension dimension;     // SI dimension; for a law-dependent one (contact.stiffness,
                           // excitation.amplitude) that of the default law: see
                           // case_key_dimension()
  std::string unit;        // SI unit of the stored value, e.g. "N/m" ("1": dimensionless)
  std::string doc;         // one line, with the unit
  std::string applies_to;  // "" (always) or the condition, e.g. "contact.law = kelvin_voigt"
  bool integer = false;    // stored as an integer (solver.max_steps, solver.guard_samples)
  bool required = false;   // a case file must give it whenever it applies
  /// The SI value in a default-constructed Case (read from it, never written here); unset
  /// when the key does not apply to the default case (e.g. contact.lambda: the default
  /// contact law is Kelvin-Voigt).
  std::optional<double> default_value;
};

/// The keys as a markdown table (key, SI unit, required, applies, default, meaning), one row
/// per key with support.stage.K.* for K = 2 only: docs/case-file-schema.md holds it verbatim.
std::string numeric_case_keys_markdown();

/// Every numeric key, in the order the case file lists them (a key another key's dimension
/// depends on comes first: contact.exponent before contact.stiffness).
const std::vector<KeyInfo>& numeric_case_keys();

/// The registry entry, or nullptr for an unknown key.
const KeyInfo* find_case_key(std::string_view key);

/// Whether the key is a run setting (solver.*, output.*) rather than a machine key.
/// Throws InvalidCase for an unknown key.
bool is_run_setting_key(std::string_view key);

/// Whether the key applies to this case (e.g. contact.damping only to Kelvin-Voigt; a run
/// setting always applies to a CaseFile, never to a Case). Throws InvalidCase for an unknown key.
bool case_key_applies(const CaseFile& file, std::string_view key);
bool case_key_applies(const Case& c, std::string_view key);

/// The key's dimension for this case: contact.stiffness is N/m (Kelvin-Voigt), N/m^n
/// (Hunt-Crossley, n = contact.exponent) or N/m^1.5 (Hertz); excitation.amplitude is N
/// (force) or m (motion). Throws InvalidCase for an unknown key.
Dimension case_key_dimension(const CaseFile& file, std::string_view key);
Dimension case_key_dimension(const Case& c, std::string_view key);

/// The key's SI value. Throws InvalidCase naming the key when it is unknown (with the nearest
/// key name) or does not apply to the case (saying what it needs and what the case has; on a
/// Case, a run setting does not apply).
double get_case_value(const CaseFile& file, std::string_view key);
double get_case_value(const Case& c, std::string_view key);

/// Sets the key's SI value. Same errors as get_case_value(); integer keys also reject
/// non-integral values. Does not validate the case: call validate() after.
void set_case_value(CaseFile& file, std::string_view key, double value);
void set_case_value(Case& c, std::string_view key, double value);

}  // namespace vibroimpact
