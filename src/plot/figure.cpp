// SPDX-License-Identifier: MIT
#include "vibroimpact/plot/figure.hpp"

#include <stdexcept>

namespace vibroimpact::plot {

DiscreteLegend multiplicity_legend(int max_k) {
  if (max_k < 1 || max_k > 12) throw std::invalid_argument("multiplicity_legend: max_k must be in 1..12");
  // Qualitative colours, k = 1 the familiar blue; neighbours in k differ strongly.
  static constexpr const char* k_colours[12] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                                                "#e377c2", "#bcbd22", "#17becf", "#393b79", "#e7ba52", "#843c39"};
  DiscreteLegend legend;
  for (int k = 1; k <= max_k; ++k)
    legend.classes.push_back({static_cast<double>(k), "k = " + std::to_string(k), k_colours[k - 1]});
  legend.classes.push_back({multiplicity_codes::no_period, "no period", "#a6a6a6"});
  // Tan: visible on the white page (the former #f2e6d9 was not).
  legend.classes.push_back({multiplicity_codes::no_impacts, "no impacts", "#c9a66b"});
  legend.classes.push_back({multiplicity_codes::diverged, "diverged", "#000000"});
  return legend;
}

}  // namespace vibroimpact::plot
