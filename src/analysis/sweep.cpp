// SPDX-License-Identifier: MIT
// The identity of a study: its validation and its canonical text. The grid, the scheduler,
// the bifurcation branches and the sigma reference are in sweep_*.cpp and bifurcation_branch.cpp.
#include "vibroimpact/analysis/sweep.hpp"

#include <fmt/format.h>

#include "vibroimpact/analysis/study_option_fields.hpp"
#include "vibroimpact/errors.hpp"

namespace vibroimpact {

void SweepDefinition::validate() const {
  if (axes.empty())
    throw InvalidOption("sweep.axes", "give one or two keys to vary (e.g. support.offset=20mm:45mm:26)");
  if (axes.size() > 2)
    throw InvalidOption("sweep.axes", fmt::format("at most two keys can be varied, got {}", axes.size()));
  for (const auto& a : axes)
    if (a.values.empty()) throw InputError::about_text("sweep.axes", a.spec, "no values");
  if (axes.size() == 2 && axes[0].key == axes[1].key)
    throw InvalidOption("sweep.axes", fmt::format("key '{}' is varied twice", axes[0].key));
  if (bifurcation.enabled && axes.size() != 1)
    throw InvalidOption("bifurcation.enabled", "needs exactly one axis (a 1-D study)");
  search.regime.validate();
  search.starts.validate();
  validate_fields(sweep_definition_fields(), *this);
}

std::string sweep_definition_text(const SweepDefinition& def) {
  // One setting per line, numbers in shortest round-trip form (exact), so that a refused
  // resume can quote the lines that changed.
  std::string s = "study format 1\n";
  for (const auto& a : def.axes) {
    // The values, not the option text: "20mm:30mm:3" and "0.02:0.03:3" are the same study.
    s += fmt::format("vary {} over {} values:", a.key, a.values.size());
    for (double v : a.values) s += fmt::format(" {}", v);
    s += '\n';
  }
  // Every field of the list, in its order (identity_text): the lines of a given study are
  // those written before the list existed, so stores started then still resume.
  s += identity_text(sweep_definition_fields(), def);
  return s;
}

}  // namespace vibroimpact
