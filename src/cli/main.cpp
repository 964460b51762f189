// SPDX-License-Identifier: MIT
// `vibroimpact`: the command-line front end. Parses, dispatches to a subcommand, and turns
// every failure into a message and an exit code (0 ok, 1 run did not finish, 2 bad input or
// unwritable output, 3 internal error, 4 identify: lack of fit); it never lets an exception escape.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <iterator>
#include <new>
#include <string_view>
#include <utility>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "commands.hpp"
#include "field_flags.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/version.hpp"

int main(int argc, char** argv) {
  try {
    vibroimpact::cli::hand_over_runs_done_elsewhere(argc, argv);
  } catch (const vibroimpact::UserError& e) {
    std::fprintf(stderr, "vibroimpact: error: %s\n", e.what());
    return 2;
  }
  CLI::App app{
      "vibroimpact: dynamics of vibroimpact shake-out machines with variable load mass\n"
      "and nonlinear supports. Every command reads a case file (TOML, see\n"
      "docs/case-file-schema.md); `--set key=value` overrides any numeric key.",
      "vibroimpact"};
  app.set_version_flag("--version", vibroimpact::kVersion);
  app.require_subcommand(1);
  app.footer("Run `vibroimpact COMMAND --help` for the options of a command.");

  // One line per subcommand (declared in src/cli/commands.hpp). Building a command's options
  // costs more than the rest of the start-up (CLI11 makes a few hundred options), so only the
  // command named by the first argument is built; the top level alone for a bare `--version`;
  // every command otherwise (`--help`, a misspelt command: the messages list them all).
  using AddCommand = void (*)(CLI::App&);
  static constexpr std::pair<std::string_view, AddCommand> kCommands[] = {
      {"simulate", vibroimpact::cli::add_simulate_command}, {"plot", vibroimpact::cli::add_plot_command},
      {"identify", vibroimpact::cli::add_identify_command}, {"design", vibroimpact::cli::add_design_command},
      {"regime", vibroimpact::cli::add_regime_command},     {"sweep", vibroimpact::cli::add_sweep_command},
      {"basins", vibroimpact::cli::add_basins_command},     {"continue", vibroimpact::cli::add_continue_command}};
  const std::string_view first = argc > 1 ? std::string_view{argv[1]} : std::string_view{};
  const auto named = std::find_if(std::begin(kCommands), std::end(kCommands),
                                  [&](const auto& c) { return c.first == first; });
  if (named != std::end(kCommands))
    named->second(app);
  else if (!(argc == 2 && first == "--version"))
    for (const auto& c : kCommands) c.second(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command's own exit status, already reported
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "vibroimpact: error: %s\nRun `vibroimpact --help` or `vibroimpact COMMAND --help`.\n",
                 e.what());
    return 2;
  } catch (const vibroimpact::UserError& e) {
    // Bad input or unwritable output; a field the library names is reported by its flag.
    std::fprintf(stderr, "vibroimpact: error: %s\n", vibroimpact::cli::user_message(e).c_str());
    return 2;
  } catch (const std::bad_alloc&) {
    // Outside the runs that keep their finished part (simulate, regime, design stop there).
    std::fprintf(stderr, "vibroimpact: out of memory (std::bad_alloc) before the results could be kept\n");
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vibroimpact: internal error: %s\n", e.what());
    return 3;
  } catch (...) {
    std::fprintf(stderr, "vibroimpact: internal error: unknown exception\n");
    return 3;
  }
  return 0;
}
