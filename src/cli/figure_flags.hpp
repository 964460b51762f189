// SPDX-License-Identifier: MIT
#pragma once
// --no-plots and --figures: the two flags of every command that draws figures. The formats'
// default is PlotOptions' (SVG only: docs/plotting.md says why).
#include <string>
#include <vector>

#include "vibroimpact/plot/render.hpp"

namespace CLI {
class App;
}

namespace vibroimpact::cli {

struct FigureFlags {
  bool no_plots = false;
  std::vector<std::string> formats;  // --figures png,svg; empty: PlotOptions' default
};

/// Adds `--figures FORMAT[,FORMAT]` (png, svg), CLI11 checking each name.
void add_figure_format_option(CLI::App& command, std::vector<std::string>& formats);

/// Adds `--no-plots` (with `no_plots_help`) and `--figures`.
void add_figure_flags(CLI::App& command, FigureFlags& flags, const std::string& no_plots_help);

/// PlotOptions{} with the formats given by --figures.
plot::PlotOptions plot_options(const FigureFlags& flags);

}  // namespace vibroimpact::cli
