// SPDX-License-Identifier: MIT
#pragma once
// --threads of every command that runs work in parallel: a count, 0 for all cores.
#include <string>

namespace CLI {
class App;
}

namespace vibroimpact::cli {

/// Adds `--threads N` (help text `help`); a negative or non-integer N is refused with a
/// message that names the flag and what it takes.
void add_threads_option(CLI::App& command, unsigned& threads, const std::string& help);

}  // namespace vibroimpact::cli
