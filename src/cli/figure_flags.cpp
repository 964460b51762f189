// SPDX-License-Identifier: MIT
#include "figure_flags.hpp"

#include <algorithm>

#include <CLI/CLI.hpp>

namespace vibroimpact::cli {

void add_figure_format_option(CLI::App& command, std::vector<std::string>& formats) {
  command
      .add_option("--figures", formats,
                  "Figure formats, comma-separated: svg (default; vector, embedded in report.html), png "
                  "(pngcairo raster: about 20 times gnuplot's CPU of svg), or png,svg")
      ->delimiter(',')
      ->check(CLI::IsMember({"png", "svg"}));
}

void add_figure_flags(CLI::App& command, FigureFlags& flags, const std::string& no_plots_help) {
  command.add_flag("--no-plots", flags.no_plots, no_plots_help);
  add_figure_format_option(command, flags.formats);
}

plot::PlotOptions plot_options(const FigureFlags& flags) {
  plot::PlotOptions options;
  if (!flags.formats.empty()) {
    const auto given = [&](const char* format) {
      return std::find(flags.formats.begin(), flags.formats.end(), format) != flags.formats.end();
    };
    options.png = given("png");
    options.svg = given("svg");
  }
  return options;
}

}  // namespace vibroimpact::cli
