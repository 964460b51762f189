// SPDX-License-Identifier: MIT
#pragma once
// Case files (TOML, docs/case-file-schema.md): reading, `--set` overrides, and writing a
// complete case back. A case file holds the machine (Case) and the settings to run it with
// (tables [solver] and [output]): a CaseFile. Numeric keys go through the registry in formats/case_keys.hpp; values may
// be plain SI numbers or quantity strings with units ("5280 kN/m"), checked by dimension.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/model/run_settings.hpp"

namespace vibroimpact {

/// What a case file holds: the machine, and the solver and output settings to run it with.
/// Callers pass `machine` to simulate() and the analyses, `solver` / `output` in their options.
struct CaseFile {
  Case machine{};
  SolverOptions solver{};  // table [solver]
  OutputOptions output{};  // table [output]
};

/// validate() of the machine, then of the solver and output settings (InvalidCase).
void validate(const CaseFile& file);

/// A problem at a place in a case file. what() is "FILE:LINE: key 'KEY': WHY", or
/// "FILE:LINE: WHY" when no key is concerned (a TOML syntax error).
class CaseFileError : public InputError {
 public:
  CaseFileError(std::string file, long line, std::string key, std::string why)
      : InputError(std::move(key), std::move(why), std::move(file), line) {}
};

/// Reads, checks and validates a case file. A table mass law's CSV (`load.table = "m.csv"`)
/// is read relative to the case file's folder. Throws CaseFileError (also for every
/// InvalidCase of validate(), placed at the key's line) or InputError (unreadable file; CSV
/// errors, which name the CSV file, line and column).
CaseFile read_case_file(const std::filesystem::path& path);

/// The same for TOML text; `source_name` names it in messages and its parent folder is the
/// base for a relative `load.table` path.
CaseFile parse_case_toml(std::string_view text, std::string source_name);

/// Applies one override "key=value" (the CLI's `--set`) to a numeric key (value: an SI number or a
/// quantity with unit, e.g. "contact.stiffness=2e7" or "support.offset=30 mm"). Does not
/// validate (several overrides may only be consistent together). Throws InputError with key
/// "case.overrides", given() = ASSIGNMENT and why() = "key 'KEY': why" for a malformed assignment, an unknown key (with
/// the nearest key name), a key that does not apply to the case, or a bad value.
void apply_override(CaseFile& file, std::string_view assignment);

/// Applies every override, then validates; an InvalidCase from validation is rethrown as
/// InputError naming the override that set that key, if any (key "case.overrides").
void apply_overrides(CaseFile& file, std::span<const std::string> assignments);

/// Writes the complete case file (every value after defaults, SI numbers, a unit comment on
/// each line) as TOML that parse_case_toml() reads back to the same CaseFile, bit for bit. A table
/// mass law is written inline as [load.table] t = [...], m2 = [...].
std::string case_to_toml(const CaseFile& file);

}  // namespace vibroimpact
