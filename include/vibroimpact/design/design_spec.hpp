// SPDX-License-Identifier: MIT
#pragma once
// The design-spec file (TOML) of `vibroimpact design`: the operating envelope, the limits, the
// start-up, the loads and S-N curves, and the design variables to search, for a case given
// separately (or named in the spec by `case = "file.toml"`, relative to the spec's folder).
// docs/design.md documents every key; examples/paper_design.toml is a complete example.
//
// Values with a dimension are quantity strings with units ("5 mm", "1 Hz/s", "150 kN") or
// bare numbers in SI. Unknown keys, wrong types and bad values throw CaseFileError
// ("FILE:LINE: key 'KEY': why", with the nearest known key for a misspelt one).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "vibroimpact/design/design_check.hpp"
#include "vibroimpact/design/design_recommendation.hpp"
#include "vibroimpact/model/case.hpp"

namespace vibroimpact {

struct DesignSpec {
  std::string source;                              // file name, for messages
  std::optional<std::filesystem::path> case_file;  // `case`, resolved against the spec's folder
  DesignCheckOptions check;
  std::optional<DesignSearchOptions> search;  // present when [[design.variable]] is given
};

/// The `case` entry of a spec file, resolved against its folder (empty when absent). Reads
/// only that key; throws CaseFileError for a syntax error or a non-string `case`.
std::optional<std::filesystem::path> design_spec_case_file(const std::filesystem::path& spec_file);

/// Reads and checks a spec for this case (the case fixes the dimension of the design
/// variables' keys and is what the envelope and options are validated against). Throws
/// CaseFileError, or InputError when the file cannot be read.
DesignSpec read_design_spec(const std::filesystem::path& spec_file, const Case& c);

/// The same for TOML text; `source_name` names it in messages, its folder is the base of `case`.
DesignSpec parse_design_spec_toml(std::string_view text, std::string source_name, const Case& c);

}  // namespace vibroimpact
