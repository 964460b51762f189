// SPDX-License-Identifier: MIT
#include "vibroimpact/output/html_report.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace vibroimpact {
namespace {

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += ch;
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out(bytes.size() / 3 * 4, '\0');
  std::size_t i = 0;
  for (char* o = out.data(); i + 2 < bytes.size(); i += 3, o += 4) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    o[0] = alphabet[(v >> 18) & 63];
    o[1] = alphabet[(v >> 12) & 63];
    o[2] = alphabet[(v >> 6) & 63];
    o[3] = alphabet[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += alphabet[(v >> 18) & 63];
    out += alphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? alphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// The whole file in one read (a character iterator costs about 18 instructions a byte).
std::string read_binary(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary | std::ios::ate);
  std::string bytes(static_cast<std::size_t>(std::max<std::streamoff>(0, in.tellg())), '\0');
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  return bytes;
}

// A relative file name inside the report's folder (no "..", not absolute).
bool is_local_name(const std::string& file) {
  const std::filesystem::path p(file);
  if (file.empty() || p.is_absolute()) return false;
  for (const auto& part : p)
    if (part == "..") return false;
  return true;
}

constexpr const char* style_sheet = R"css(
body { font-family: "DejaVu Sans", "Segoe UI", Helvetica, Arial, sans-serif; color: #1d1d1d;
       max-width: 1260px; margin: 2em auto; padding: 0 1.2em; line-height: 1.45; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.2em; margin-top: 2em; border-bottom: 1px solid #ddd; padding-bottom: 0.2em; }
table.summary { border-collapse: collapse; }
table.summary td, table.summary th { padding: 0.25em 1em 0.25em 0; border-bottom: 1px solid #eee;
       text-align: left; vertical-align: top; }
table.summary th { font-weight: 600; color: #444; white-space: nowrap; }
table.summary td { font-variant-numeric: tabular-nums; }
ul.warnings li { color: #8a4b00; }
p.none { color: #777; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #e5e5e5; }
figcaption { color: #444; font-size: 0.95em; margin-top: 0.3em; }
figcaption a { color: #1f5fa8; }
nav a { margin-right: 1em; color: #1f5fa8; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; font-size: 0.9em; border: 1px solid #e5e5e5; }
details summary { cursor: pointer; }
)css";

}  // namespace

std::vector<ReportFigure> report_figures(const plot::PlotResult& plots) {
  std::vector<ReportFigure> out;
  for (const plot::WrittenFigure& f : plots.figures)
    if (const std::filesystem::path& file = f.png.empty() ? f.svg : f.png; !file.empty())
      out.push_back({file.filename().string(), f.caption.empty() ? f.title : f.caption});
  return out;
}

WrittenReport write_html_report(const std::filesystem::path& dir, const ReportContent& content) {
  WrittenReport report;
  report.file = dir / "report.html";
  std::ostringstream html;
  const std::string title = content.title.empty() ? "vibroimpact report" : content.title;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\" />\n"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\" />\n"
       << "<title>" << html_escape(title) << "</title>\n<style>" << style_sheet << "</style>\n</head>\n<body>\n";
  html << "<h1>" << html_escape(title) << "</h1>\n";
  html << "<nav><a href=\"#summary\">Summary</a><a href=\"#warnings\">Warnings</a>"
       << "<a href=\"#figures\">Figures</a><a href=\"#case\">Case</a></nav>\n";

  html << "<h2 id=\"summary\">Summary</h2>\n";
  if (content.summary.empty()) {
    html << "<p class=\"none\">No summary.</p>\n";
  } else {
    html << "<table class=\"summary\">\n";
    for (const auto& [key, value] : content.summary)
      html << "<tr><th>" << html_escape(key) << "</th><td>" << html_escape(value) << "</td></tr>\n";
    html << "</table>\n";
  }

  // Figures are gathered first: missing ones become warnings of the report itself.
  std::ostringstream figures;
  for (const ReportFigure& f : content.figures) {
    const std::filesystem::path file = dir / f.file;
    std::error_code ec;
    if (!is_local_name(f.file) || !std::filesystem::is_regular_file(file, ec)) {
      report.warnings.push_back("figure file " + f.file + " does not exist in " + dir.string() + ": not shown");
      continue;
    }
    const std::string bytes = read_binary(file);
    std::string mime = "image/png";
    if (file.extension() == ".svg") mime = "image/svg+xml";
    figures << "<figure>\n<img alt=\"" << html_escape(f.caption) << "\" src=\"data:" << mime << ";base64,"
            << base64(bytes) << "\" />\n<figcaption>" << html_escape(f.caption);
    // The vector version, linked only when it is there (to open it alone, zoomed).
    std::filesystem::path svg = file;
    svg.replace_extension(".svg");
    if (std::filesystem::is_regular_file(svg, ec)) {
      std::filesystem::path svg_name(f.file);
      svg_name.replace_extension(".svg");
      figures << " <a href=\"" << html_escape(svg_name.generic_string()) << "\">SVG</a>";
    }
    figures << "</figcaption>\n</figure>\n";
  }

  std::vector<std::string> warnings = content.warnings;
  warnings.insert(warnings.end(), report.warnings.begin(), report.warnings.end());
  html << "<h2 id=\"warnings\">Warnings</h2>\n";
  if (warnings.empty()) {
    html << "<p class=\"none\">None.</p>\n";
  } else {
    html << "<ul class=\"warnings\">\n";
    for (const auto& w : warnings) html << "<li>" << html_escape(w) << "</li>\n";
    html << "</ul>\n";
  }

  html << "<h2 id=\"figures\">Figures</h2>\n";
  const std::string figure_html = figures.str();
  html << (figure_html.empty() ? "<p class=\"none\">No figures.</p>\n" : figure_html);

  html << "<h2 id=\"case\">Case</h2>\n";
  if (content.case_toml_text.empty()) html << "<p class=\"none\">No case text.</p>\n";
  else html << "<pre>" << html_escape(content.case_toml_text) << "</pre>\n";
  html << "</body>\n</html>\n";

  std::filesystem::create_directories(dir);
  std::ofstream out(report.file, std::ios::binary);
  out << html.str();
  out.close();
  if (!out) throw std::runtime_error("cannot write " + report.file.string());
  return report;
}

void write_figures_and_report(const std::filesystem::path& dir, const std::vector<plot::Figure>& figures,
                              const plot::PlotOptions& options, ReportContent report, WrittenOutput& out) {
  plot::PlotResult plots;
  if (!figures.empty()) plots = plot::write_figures(figures, dir, options);
  out.files.insert(out.files.end(), plots.files.begin(), plots.files.end());
  out.warnings.insert(out.warnings.end(), plots.warnings.begin(), plots.warnings.end());
  report.figures = report_figures(plots);
  report.warnings.insert(report.warnings.end(), plots.warnings.begin(), plots.warnings.end());
  try {
    const WrittenReport written = write_html_report(dir, report);
    out.files.push_back(written.file);
    out.warnings.insert(out.warnings.end(), written.warnings.begin(), written.warnings.end());
  } catch (const std::exception& e) {
    out.warnings.push_back(fmt::format("report.html not written: {}", e.what()));
  }
}

}  // namespace vibroimpact
