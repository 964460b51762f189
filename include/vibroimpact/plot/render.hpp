// SPDX-License-Identifier: MIT
#pragma once
// Rendering Figures (figure.hpp) to PNG (pngcairo) and SVG files with gnuplot.
//
// One gnuplot process per figure, started without a shell (gnuplot.hpp); the script and the
// data (inline data blocks, already converted to display units and decimated to the pixel
// width) go through its standard input. Nothing of the user's strings reaches a command line:
// titles and labels are single-quoted gnuplot string literals (gnuplot_string_literal()).
//
// Errors: a malformed Figure (bad name, bad colour, size mismatch) throws InvalidFigure.
// A missing gnuplot or a failed gnuplot run are *not* exceptions: they are reported in
// PlotResult::warnings and the caller goes on (its data files are already written).
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "vibroimpact/plot/figure.hpp"

namespace vibroimpact::plot {

/// A Figure that cannot be drawn (programming error of the caller, or bad user strings).
class InvalidFigure : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct PlotOptions {
  int width_px = 1200;  // default figure size, px (PNG) / SVG px
  int height_px = 700;
  // Formats: SVG by default. gnuplot's pngcairo costs about 20 times the CPU of its svg
  // terminal (PNG encoding is most of it; docs/plotting.md), and report.html embeds either.
  bool png = false;                  // write <name>.png (pngcairo)
  bool svg = true;                   // write <name>.svg
  std::string font = "DejaVu Sans";  // font family (cairo / SVG)
  int font_size_pt = 11;
  /// gnuplot program: a name looked up in PATH, or a path containing '/'.
  std::string gnuplot_executable = "gnuplot";
  bool keep_scripts = false;         // also write <name>.gp (self-contained, re-runnable)
  double gnuplot_timeout_s = 120.0;  // a gnuplot run longer than this is killed

  // Simulation figures (simulation_figures.hpp):
  double zoom_periods = 5.0;       // zoom panels show the last this many excitation periods
  double steady_fraction = 0.2;    // phase portrait: the last this fraction of the run
  double mass_zoom_s = 1.0;        // load mass: second panel shows [0, mass_zoom_s], s
  double comparison_zoom_s = 0.5;  // comparison zoom: the last this many seconds, s

  /// Throws InvalidFigure naming the offending field.
  void validate() const;
};

/// What one figure became on disk.
struct WrittenFigure {
  std::string name;  // Figure::name
  std::string title;
  std::string caption;             // Figure::caption
  std::filesystem::path png, svg;  // empty when not written
};

/// Outcome of writing a set of figures: what exists now, and what went wrong.
struct PlotResult {
  std::vector<WrittenFigure> figures;        // figures with at least one file written
  std::vector<std::filesystem::path> files;  // every file written (png, svg, gp)
  std::vector<std::string> warnings;         // e.g. "gnuplot not found: install it with ..."
  bool gnuplot_found = true;

  /// Appends another result (figures, files, warnings; gnuplot_found is and-ed).
  void append(PlotResult other);
};

/// The message used when gnuplot cannot be found.
inline constexpr const char* gnuplot_missing_message =
    "gnuplot not found: install it with `apt-get install gnuplot-nox`";

/// `text` as a gnuplot single-quoted string literal: quotes doubled, control characters
/// (newlines, tabs, ...) replaced by spaces. Inside single quotes gnuplot expands neither
/// backslash escapes, nor `backquote` commands, nor @macros.
std::string gnuplot_string_literal(std::string_view text);

/// The complete gnuplot script that draws `figure` to `<name>.png` / `<name>.svg` in gnuplot's
/// working directory (the output folder). Throws InvalidFigure.
std::string gnuplot_script(const Figure& figure, const PlotOptions& options);

/// Draws the figures into `dir` (created if missing). Throws InvalidFigure for a malformed
/// figure (before anything is drawn) and std::filesystem::filesystem_error when `dir` cannot
/// be created; everything else ends up in PlotResult::warnings.
PlotResult write_figures(std::span<const Figure> figures, const std::filesystem::path& dir,
                         const PlotOptions& options = {});
PlotResult write_figure(const Figure& figure, const std::filesystem::path& dir, const PlotOptions& options = {});

}  // namespace vibroimpact::plot
