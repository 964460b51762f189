// SPDX-License-Identifier: MIT
// The full front end `vibroimpact-full` (dynamically linked: Ceres for identify, MPI opened on
// demand) runs every command itself; only the static `vibroimpact` hands runs over to it
// (launcher/hand_over.cpp says which and why).
#include "commands.hpp"

namespace vibroimpact::cli {

void hand_over_runs_done_elsewhere(int /*argc*/, char** /*argv*/) {}

}  // namespace vibroimpact::cli
