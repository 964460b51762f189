// SPDX-License-Identifier: MIT
#pragma once
// report.html: one self-contained page per output folder that opens offline — the case as
// run, the summary table, the figures and the warnings. Each figure is embedded as a base64
// data URI (so the file can be mailed alone): its PNG when there is one, else its SVG; the SVG
// file is linked when it exists.
// No scripts, no external style sheets, fonts or images.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "vibroimpact/plot/render.hpp"

namespace vibroimpact {

struct ReportFigure {
  std::string file;  // PNG or SVG file name relative to the report's folder, e.g. "displacements.svg"
  std::string caption;
};

struct ReportContent {
  std::string title;                                         // page title and heading
  std::string case_toml_text;                                // the case as run (after defaults)
  std::vector<std::pair<std::string, std::string>> summary;  // key/value rows, in order
  std::vector<ReportFigure> figures;
  std::vector<std::string> warnings;
};

/// ReportFigures for the figures of a PlotResult (file names relative to their folder: the PNG
/// when it was written, else the SVG).
std::vector<ReportFigure> report_figures(const plot::PlotResult& plots);

struct WrittenReport {
  std::filesystem::path file;         // <dir>/report.html
  std::vector<std::string> warnings;  // e.g. a figure file that does not exist (not linked)
};

/// What an output writer wrote, and what went wrong without stopping it (e.g. no gnuplot).
struct WrittenOutput {
  std::vector<std::filesystem::path> files;  // everything written
  std::vector<std::string> warnings;
};

/// Options of every writer that can draw figures.
struct FigureOutputOptions {
  bool plots = true;  // draw the figures and report.html
  plot::PlotOptions plot{};
};

/// Draws `figures` into `dir`, then writes report.html with them; the figures' warnings are
/// added to the report's. Files and warnings are appended to `out`. Neither a figure nor a
/// report that cannot be written throws: both become warnings.
void write_figures_and_report(const std::filesystem::path& dir, const std::vector<plot::Figure>& figures,
                              const plot::PlotOptions& options, ReportContent report, WrittenOutput& out);

/// Writes <dir>/report.html. Figures whose file does not exist are listed as missing, never
/// linked. Throws std::runtime_error when the file cannot be written.
WrittenReport write_html_report(const std::filesystem::path& dir, const ReportContent& content);

}  // namespace vibroimpact
