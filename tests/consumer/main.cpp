// SPDX-License-Identifier: MIT
// Uses the installed library as an outside project would: the paper's machine from a Case
// value (the defaults are the paper's case) and from case-file text, simulated for 2 s.
// Fails (exit 1) unless both runs finish with impacts, which the paper's machine has at
// every period (16 Hz: about 30 in 2 s).
#include <cstdio>

#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/simulation/simulate.hpp"
#include "vibroimpact/version.hpp"

namespace {

bool runs_with_impacts(const vibroimpact::Case& machine) {
  const vibroimpact::SimulationResult result = vibroimpact::simulate(machine);
  std::printf("%s: %s, %zu impacts, Fmax %.1f kN\n", machine.name.c_str(), to_string(result.status),
              result.impacts.size(), result.max_contact_force_n / 1e3);
  return result.status == vibroimpact::RunStatus::Finished && !result.impacts.empty();
}

}  // namespace

int main() {
  std::printf("vibroimpact %s\n", vibroimpact::kVersion);
  vibroimpact::Case paper;
  paper.name = "paper case (Case value)";
  paper.duration_s = 2.0;
  // The case-file reader pulls in the private dependencies (tomlplusplus, fmt) at link time.
  const vibroimpact::Case from_text = vibroimpact::parse_case_toml(R"toml(name = "paper case (case text)"
duration = "2 s"
[frame]
mass = "15960 kg"
[load]
law = "constant"
initial_mass = "5000 kg"
[support]
stiffness = "5280 kN/m"
damping = "127680 N*s/m"
[contact]
law = "kelvin_voigt"
stiffness = "2e7 N/m"
damping = "127680 N*s/m"
[excitation]
kind = "force"
amplitude = "293 kN"
frequency = "16 Hz"
)toml",
                                                                   "inline.toml")
                                          .machine;
  return runs_with_impacts(paper) && runs_with_impacts(from_text) ? 0 : 1;
}
