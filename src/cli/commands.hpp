// SPDX-License-Identifier: MIT
#pragma once
// Registration of the `vibroimpact` subcommands. Each lives in src/cli/<name>_command.cpp and
// adds itself to the app with its options and a callback. A callback reports failure by
// throwing: InputError / InvalidCase (bad input, exit 2, message printed by main) or
// CLI::RuntimeError(code) (exit `code`, nothing printed), e.g. a run that did not finish.
namespace CLI {
class App;
}

namespace vibroimpact::cli {

/// First thing in main: the static `vibroimpact` hands a run it cannot do (a rank under an MPI
/// launcher) to the full front end `vibroimpact-full` by execv, and does not return then
/// (launcher/hand_over.cpp); `vibroimpact-full` runs everything itself (full_front_end.cpp).
void hand_over_runs_done_elsewhere(int argc, char** argv);

void add_simulate_command(CLI::App& app);  // simulate_command.cpp
// Declared for the commands other files add; main.cpp calls the ones that exist.
void add_regime_command(CLI::App& app);    // regime_command.cpp
void add_sweep_command(CLI::App& app);     // sweep_command.cpp
void add_identify_command(CLI::App& app);  // identify_command.cpp
void add_design_command(CLI::App& app);    // design_command.cpp
void add_plot_command(CLI::App& app);      // plot_command.cpp
void add_basins_command(CLI::App& app);    // basins_command.cpp
void add_continue_command(CLI::App& app);  // continue_command.cpp

}  // namespace vibroimpact::cli
