// SPDX-License-Identifier: MIT
#pragma once
// The options `regime` and `sweep` share: how the attractor search runs (starts, transient,
// tolerances, mass handling) and how many threads it uses. The flags of the search's fields
// are generated from attractor_search_option_fields() (analysis/study_option_fields.hpp),
// spelled as field_flags.hpp says; only --starts, --threads, --no-extrapolation, --quiet and
// --no-plots are written here.
#include <map>
#include <string>

#include "figure_flags.hpp"
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/model/case.hpp"

namespace CLI {
class App;
}

namespace vibroimpact::cli {

struct StudyCommandOptions {
  int starts = 4;                                  // zero, static equilibrium, starts - 2 random
  unsigned threads = 0;                            // 0: all cores
  std::map<std::string, std::string> field_texts;  // field name -> the text given for its flag
  bool quiet = false;
  FigureFlags figures;  // --no-plots, --figures
  bool no_extrapolation = false;
};

/// Adds --starts, --threads, one flag per field of the search (--seed, --max-k,
/// --min-transient, --max-transient, --analysis-periods, --chaos-periods, --tolerance,
/// --loose-tolerance, --mass, --frozen-mass, --box, --velocity-box, --reference-force, and
/// the derived ones: --settle-window, --capture-tolerance, ...), --no-extrapolation, --quiet,
/// --no-plots, --figures.
void add_study_options(CLI::App& command, StudyCommandOptions& options);

/// The search options they describe, validated. Throws InvalidOption naming the field (the
/// CLI reports it by its flag) or InputError naming the flag for bad values.
AttractorSearchOptions attractor_search_options(const StudyCommandOptions& options);

}  // namespace vibroimpact::cli
