// SPDX-License-Identifier: MIT
// The grid of a study: point indices, their axis values and their validated cases.
#include <fmt/format.h>

#include "sweep_value_text.hpp"
#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_keys.hpp"

namespace vibroimpact {

std::size_t SweepDefinition::point_count() const {
  std::size_t n = axes.empty() ? 0 : 1;
  for (const auto& a : axes) n *= a.values.size();
  return n;
}

std::vector<std::size_t> SweepDefinition::axis_indices(std::size_t p) const {
  std::vector<std::size_t> idx;
  for (const auto& a : axes) {
    idx.push_back(p % a.values.size());
    p /= a.values.size();
  }
  return idx;
}

std::vector<double> SweepDefinition::point_values(std::size_t p) const {
  const auto idx = axis_indices(p);
  std::vector<double> v;
  for (std::size_t i = 0; i < axes.size(); ++i) v.push_back(axes[i].values[idx[i]]);
  return v;
}

CaseFile point_case(const CaseFile& base, const SweepDefinition& def, std::size_t p) {
  CaseFile c = base;
  const auto values = def.point_values(p);
  for (std::size_t i = 0; i < def.axes.size(); ++i) set_case_value(c, def.axes[i].key, values[i]);
  try {
    validate(c);
  } catch (const InvalidCase& e) {
    std::string at;
    for (std::size_t i = 0; i < def.axes.size(); ++i)
      at += fmt::format("{}{} = {}", i ? ", " : "", def.axes[i].key, axis_value_text(values[i]));
    throw InputError::about_text("sweep.axes", def.axes.back().spec,
                                 fmt::format("the case is not valid at {}: {}", at, e.what()));
  }
  return c;
}

void validate_sweep_points(const CaseFile& base, const SweepDefinition& def) {
  def.validate();
  for (std::size_t p = 0; p < def.point_count(); ++p) (void)point_case(base, def, p);
}

}  // namespace vibroimpact
