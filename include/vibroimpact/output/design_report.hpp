// SPDX-License-Identifier: MIT
#pragma once
// What a design check leaves on disk (the `design` command writes exactly this):
//   design.json              verdict with every finding, the envelope points with their
//                            attractors, the start-up peaks, the loads (histograms, rainflow
//                            summary, Miner's damage), the design search with every candidate
//                            and the recommended design (schema in docs/design.md)
//   recommended_case.toml    the recommended design as a complete case (case_to_toml)
//   envelope_multiplicity    map of the worst multiplicity over load mass x frequency
//   envelope_sigma           map of sigma = Fmax(k) / Fmax(1) and of Fmax over the envelope
//   design_safe_region       the design grid: passes / fails, Fmax, current and recommended marked
//   startup                  run-up / run-down: frame displacement and support force against
//                            the excitation frequency, natural-frequency band shaded
//   loads                    impact-peak histogram and rainflow-range histograms
//   report.html              all of it on one page
// (figures as .svg, and .png when asked for). And the text summary for the terminal.
#include <filesystem>
#include <string>
#include <vector>

#include "vibroimpact/design/design_check.hpp"
#include "vibroimpact/design/design_recommendation.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/output/html_report.hpp"
#include "vibroimpact/plot/figure.hpp"
#include "vibroimpact/plot/render.hpp"

namespace vibroimpact {

/// The content of design.json. NaN and infinities are written as null.
std::string design_json(const Case& current, const DesignCheck& check, const DesignRecommendation* recommendation);

/// The figures listed above (the safe-region map only with a recommendation).
std::vector<plot::Figure> design_figures(const Case& current, const DesignCheck& check,
                                         const DesignRecommendation* recommendation);

/// A summary a designer can act on: the verdict, where and why it fails (grouped), the
/// extreme loads, the start-up peaks, the fatigue damage, and the recommended design with the
/// drop of Fmax. Lines end in '\n'.
std::string design_text_summary(const Case& current, const DesignCheck& check,
                                const DesignRecommendation* recommendation);

/// A design-variable value in engineering units: "40 mm", "31680 kN/m", "16 Hz".
std::string format_design_value(const std::string& key, double value_si);

using DesignOutputOptions = FigureOutputOptions;

/// Writes the files listed above into `dir` (created if missing). Throws OutputError when a
/// data file cannot be written; figure trouble ends up in the warnings. `current`: the case
/// file of the checked design; recommended_case.toml keeps its [solver] and [output].
WrittenOutput write_design_result(const std::filesystem::path& dir, const CaseFile& current, const DesignCheck& check,
                                  const DesignRecommendation* recommendation, const DesignOutputOptions& options = {});

}  // namespace vibroimpact
