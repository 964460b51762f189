// SPDX-License-Identifier: MIT
#include "case_input.hpp"

#include <CLI/CLI.hpp>

#include "vibroimpact/formats/case_file.hpp"

namespace vibroimpact::cli {

void add_case_input_options(CLI::App& command, CaseInput& input) {
  command.add_option("case", input.case_file, "Case file (TOML), see docs/case-file-schema.md")->required();
  command
      .add_option("--set", input.overrides,
                  "Override a numeric case key, e.g. --set support.offset=\"30 mm\" "
                  "(repeatable; units as in the case file, a bare number is SI)")
      ->type_name("KEY=VALUE")
      ->take_all()
      ->allow_extra_args(false);
}

CaseFile load_case(const CaseInput& input) {
  CaseFile c = read_case_file(input.case_file);
  if (!input.overrides.empty()) apply_overrides(c, input.overrides);
  return c;
}

std::filesystem::path default_output_dir(const std::filesystem::path& case_file, std::string_view command) {
  return std::filesystem::path("out") / case_file.stem() / command;
}

}  // namespace vibroimpact::cli
