// SPDX-License-Identifier: MIT
#pragma once
// The case-file argument every case-based command takes: `CASE.toml [--set key=value ...]`.
#include <filesystem>
#include <string>
#include <vector>

#include "vibroimpact/formats/case_file.hpp"

namespace CLI {
class App;
}

namespace vibroimpact::cli {

struct CaseInput {
  std::filesystem::path case_file;
  std::vector<std::string> overrides;  // "key=value"
};

/// Adds the positional CASE argument (required) and the repeatable `--set key=value` option.
void add_case_input_options(CLI::App& command, CaseInput& input);

/// Reads and validates the case, then applies and validates the overrides. Throws
/// InputError (every message names the file, line and key, or the --set that is wrong).
CaseFile load_case(const CaseInput& input);

/// Default output folder of a run: out/<case file stem>.
std::filesystem::path default_output_dir(const std::filesystem::path& case_file);

}  // namespace vibroimpact::cli
