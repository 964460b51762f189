// SPDX-License-Identifier: MIT
#include "threads_flag.hpp"

#include <charconv>

#include <CLI/CLI.hpp>

namespace vibroimpact::cli {

void add_threads_option(CLI::App& command, unsigned& threads, const std::string& help) {
  const CLI::Validator count(
      [](std::string& text) {
        unsigned n = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), n);
        if (error == std::errc() && end == text.data() + text.size()) return std::string();
        return "takes a thread count: 0 (all cores) or a positive whole number, not '" + text + "'";
      },
      "N");
  command.add_option("--threads", threads, help)->check(count)->capture_default_str();
}

}  // namespace vibroimpact::cli
