// SPDX-License-Identifier: MIT
#pragma once
// The options `regime` and `sweep` share: how the attractor search runs (starts, transient,
// tolerances, mass handling) and how many threads it uses.
#include <string>

#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/model/case.hpp"

namespace CLI {
class App;
}

namespace vibroimpact::cli {

struct StudyCommandOptions {
  int starts = 4;                   // zero, static equilibrium, starts - 2 random
  std::uint64_t seed = 1;
  int max_k = 12;
  unsigned threads = 0;             // 0: all cores
  int min_transient = -1;           // -1: RegimeOptions default
  int max_transient = -1;
  int analysis_periods = -1;
  int chaos_periods = -1;
  double tolerance = -1.0;
  double loose_tolerance = -1.0;
  std::string mass = "frozen";      // frozen | drift
  std::string frozen_mass;          // quantity text, e.g. "3000 kg"
  std::string box;                  // displacement box of the random starts, e.g. "5 mm"
  std::string velocity_box;         // e.g. "0.1 m/s"
  std::string reference_force;      // sigma reference if no harmonic regime coexists
  bool quiet = false;
  bool no_plots = false;
  bool no_extrapolation = false;
};

/// Adds --starts, --seed, --max-k, --threads, --min-transient, --max-transient,
/// --analysis-periods, --chaos-periods, --tolerance, --loose-tolerance, --mass, --frozen-mass,
/// --box, --velocity-box, --reference-force, --quiet, --no-plots.
void add_study_options(CLI::App& command, StudyCommandOptions& options);

/// The search options they describe. Throws InputError naming the option for bad values.
AttractorSearchOptions attractor_search_options(const StudyCommandOptions& options);

}  // namespace vibroimpact::cli
