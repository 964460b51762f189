// SPDX-License-Identifier: MIT
// `vibroimpact plot --compare DIR1 DIR2 ... [-o DIR] [--zoom SECONDS] [--size WxH]`
// Overlays the same quantities of several run folders (their timeseries.csv), e.g. constant vs
// variable load mass as in the paper's figures 4-5, and writes report.html beside the figures.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "figure_flags.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/atomic_file.hpp"
#include "vibroimpact/output/html_report.hpp"
#include "vibroimpact/plot/simulation_figures.hpp"

namespace vibroimpact::cli {
namespace {

struct PlotCommandOptions {
  std::vector<std::filesystem::path> compare;
  std::filesystem::path output_dir = "out/comparison";
  double zoom_s = 0.5;
  std::string size = "1200x700";
  bool quiet = false;
  FigureFlags figures;  // only its formats: --figures
};

void parse_size(const std::string& text, plot::PlotOptions& options) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    throw InputError("--size: expected WIDTHxHEIGHT in pixels, e.g. 1200x700, got '" + text + "'");
  options.width_px = w;
  options.height_px = h;
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void run_plot(const PlotCommandOptions& o) {
  plot::PlotOptions options = plot_options(o.figures);
  options.comparison_zoom_s = o.zoom_s;
  parse_size(o.size, options);
  try {
    options.validate();
  } catch (const plot::InvalidFigure& e) {
    throw InputError(e.what());
  }
  for (const auto& dir : o.compare)
    if (!std::filesystem::is_regular_file(dir / "timeseries.csv"))
      throw InputError(dir.string() +
                       ": no timeseries.csv in this folder (is it the output folder of "
                       "`vibroimpact simulate`, run without --no-plots or with timeseries on?)");

  try {
    std::filesystem::create_directories(o.output_dir);
  } catch (const std::filesystem::filesystem_error& e) {
    throw OutputError("cannot create the output folder " + o.output_dir.string() + ": " + e.code().message());
  }
  const plot::PlotResult plots = plot::write_comparison_figures(o.compare, o.output_dir, options);
  if (plots.figures.empty() && plots.gnuplot_found) {
    std::string why;
    for (const auto& w : plots.warnings) why += "\n  " + w;
    throw InputError("nothing to compare:" + why);
  }

  ReportContent report;
  report.title = "Comparison of " + std::to_string(o.compare.size()) + " runs";
  for (std::size_t i = 0; i < o.compare.size(); ++i) {
    const auto& dir = o.compare[i];
    report.summary.push_back({"run " + std::to_string(i + 1), dir.string()});
    const auto case_file = dir / "case.toml";
    if (std::filesystem::is_regular_file(case_file))
      report.case_toml_text += "# ---- " + dir.string() + "/case.toml ----\n" + read_text(case_file) + "\n";
  }
  report.figures = report_figures(plots);
  report.warnings = plots.warnings;
  WrittenReport written;
  try {
    written = write_html_report(o.output_dir, report);
  } catch (const std::runtime_error& e) {
    throw OutputError(e.what());
  }

  for (const auto& w : plots.warnings) std::fprintf(stderr, "vibroimpact: warning: %s\n", w.c_str());
  for (const auto& w : written.warnings) std::fprintf(stderr, "vibroimpact: warning: %s\n", w.c_str());
  if (!o.quiet) {
    std::printf("compared %zu runs: %zu figures in %s\n", o.compare.size(), plots.figures.size(),
                o.output_dir.string().c_str());
    std::printf("  report  %s\n", written.file.string().c_str());
  }
}

}  // namespace

void add_plot_command(CLI::App& app) {
  auto options = std::make_shared<PlotCommandOptions>();
  CLI::App* command = app.add_subcommand("plot", "Draw figures from run folders (compare several runs)");
  command->footer(
      "Example: vibroimpact plot --compare out/constant_mass out/variable_mass -o out/mass_comparison\n"
      "Overlays w1, w2, m2, contact force, support force and dissipated energy of the runs (each\n"
      "folder's timeseries.csv), whole run beside a zoom on the last --zoom seconds, as PNG and SVG,\n"
      "plus report.html. Needs gnuplot (apt-get install gnuplot-nox); without it the gnuplot\n"
      "scripts are written instead. Exit status: 0 done; 2 bad input or unwritable output.");
  command->add_option("--compare", options->compare, "Run folders to overlay (each with timeseries.csv)")
      ->required()
      ->expected(1, -1);
  command->add_option("-o,--output", options->output_dir, "Output folder (default: out/comparison)");
  command->add_option("--zoom", options->zoom_s, "Length of the zoom on the end of the runs, s (default 0.5)")
      ->check(CLI::PositiveNumber);
  command->add_option("--size", options->size, "Figure size in pixels, WIDTHxHEIGHT (default 1200x700)");
  command->add_flag("-q,--quiet", options->quiet, "Print only warnings and errors");
  add_figure_format_option(*command, options->figures.formats);
  command->callback([options] { run_plot(*options); });
}

}  // namespace vibroimpact::cli
