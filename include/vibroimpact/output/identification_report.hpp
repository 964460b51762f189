// SPDX-License-Identifier: MIT
#pragma once
// What an identification leaves on disk (the `identify` command writes exactly this):
//   identify.json     fitted values, standard errors, correlations, residual RMS per channel,
//                     impacts in the window, warnings, solver counters (schema in
//                     docs/identification.md)
//   fitted_case.toml  the base case with the fitted values filled in (case_to_toml), so the
//                     next `simulate` uses them
//   fit.csv           t, and per channel measured, fitted, residual (SI)
//   identify_<ch>.svg/.png measured vs fitted motion and the residual, per channel
//   report.html       the above on one page
#include <filesystem>
#include <string>
#include <vector>

#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/identification/identify.hpp"
#include "vibroimpact/output/html_report.hpp"
#include "vibroimpact/plot/figure.hpp"
#include "vibroimpact/plot/render.hpp"

namespace vibroimpact {

/// The content of identify.json. Infinite or undefined numbers (the standard error of an
/// undetermined key, an absent bound) are written as null.
std::string identification_json(const IdentificationProblem& problem, const IdentificationResult& result);

/// One figure per compared channel, "identify_<ch>": measured and fitted motion over the
/// window and over its last 4 excitation periods (top row), residual fitted - measured with
/// the +-1 noise-std band (bottom).
std::vector<plot::Figure> identification_figures(const IdentificationResult& result);

using IdentificationOutputOptions = FigureOutputOptions;

/// Writes the files listed above into `dir` (created if missing). Throws OutputError when a
/// data file cannot be written; figure trouble (no gnuplot) ends up in the warnings.
/// `base_file`: the case file of problem.base_case; fitted_case.toml keeps its [solver] and
/// [output] settings.
WrittenOutput write_identification_result(const std::filesystem::path& dir, const IdentificationProblem& problem,
                                          const IdentificationResult& result, const CaseFile& base_file,
                                          const IdentificationOutputOptions& options = {});

}  // namespace vibroimpact
