// SPDX-License-Identifier: MIT
// The library without the CLI: reads a case file, searches the steady regimes from the
// default set of initial conditions and prints each attractor's multiplicity k, peak impact
// force Fmax and sigma = Fmax(k) / Fmax(1). Usage: paper_regime [CASE.toml]
// (default: examples/paper_dual_spring.toml). Exit status: 0 at least one attractor found,
// 1 none, 2 bad input.
#include <cstdio>
#include <exception>
#include <filesystem>

#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/formats/case_file.hpp"

int main(int argc, char** argv) {
  const std::filesystem::path case_file =
      argc > 1 ? std::filesystem::path(argv[1])
               : std::filesystem::path(VIBROIMPACT_SOURCE_DIR) / "examples" / "paper_dual_spring.toml";
  try {
    // A case file holds the machine and how to run it; the run settings go in the options.
    const vibroimpact::CaseFile file = vibroimpact::read_case_file(case_file);
    const vibroimpact::Case& machine = file.machine;
    vibroimpact::AttractorSearchOptions options;
    options.regime.solver = file.solver;
    const vibroimpact::AttractorSearch search = vibroimpact::find_attractors(machine, options);
    std::printf("%s: %d starts, %zu attractor(s)\n", machine.name.c_str(), search.starts, search.attractors.size());
    for (const vibroimpact::Attractor& a : search.attractors) {
      const vibroimpact::RegimeReport& r = a.report;
      // sigma is NaN (printed "nan") when no harmonic regime coexists to serve as the reference.
      std::printf("  %-15s k = %2d  Fmax = %7.1f kN  sigma = %.3f  (basin %3.0f %%)\n", to_string(r.regime),
                  r.multiplicity, r.max_impact_force_n / 1e3, a.sigma, 100.0 * a.basin_share);
    }
    return search.attractors.empty() ? 1 : 0;
  } catch (const std::exception& e) {  // an unreadable or invalid case file
    std::fprintf(stderr, "paper_regime: %s\n", e.what());
    return 2;
  }
}
