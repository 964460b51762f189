// SPDX-License-Identifier: MIT
// report.html (self-contained: figures embedded as base64, text escaped, only existing files
// linked) and the `vibroimpact plot --compare` command over two run folders.
// Reference for the embedding: decoding the data URI gives back the PNG file byte for byte.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>

#include "plot_image_checks.hpp"
#include "support/cli_runner.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/output/html_report.hpp"
#include "vibroimpact/plot/gnuplot.hpp"

namespace vibroimpact::plot {
namespace {

using vibroimpact::testing::read_text_file;
using vibroimpact::testing::TempDir;

std::string base64_decode(const std::string& text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  int buffer = 0, bits = 0;
  for (char c : text) {
    const int v = value(c);
    if (v < 0) break;  // '=' padding or the end
    buffer = (buffer << 6) | v;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((buffer >> bits) & 0xff);
    }
  }
  return out;
}

// Any bytes will do for the embedding; a few that need all base64 padding cases.
void write_fake_png(const std::filesystem::path& p, std::size_t extra) {
  std::ofstream out(p, std::ios::binary);
  out << "\x89PNG\r\n\x1a\n";
  for (std::size_t i = 0; i < 100 + extra; ++i) out << static_cast<char>(i * 37 % 256);
}

TEST(HtmlReport, EmbedsFiguresAsDataUrisThatDecodeToTheFile) {
  TempDir dir;
  for (std::size_t extra : {0u, 1u, 2u}) {
    const std::string name = "fig" + std::to_string(extra) + ".png";
    write_fake_png(dir.path() / name, extra);
    ReportContent content;
    content.figures.push_back({name, "caption"});
    const WrittenReport r = write_html_report(dir.path(), content);
    EXPECT_TRUE(r.warnings.empty());
    const std::string html = read_text_file(r.file);
    const std::string marker = "src=\"data:image/png;base64,";
    const auto at = html.find(marker);
    ASSERT_NE(at, std::string::npos);
    const auto begin = at + marker.size();
    const std::string encoded = html.substr(begin, html.find('"', begin) - begin);
    EXPECT_EQ(encoded.size() % 4, 0u);
    EXPECT_EQ(base64_decode(encoded), read_text_file(dir.path() / name)) << name;
  }
}

TEST(HtmlReport, EscapesTextAndShowsCaseSummaryAndWarnings) {
  TempDir dir;
  ReportContent content;
  content.title = "Run <b>\"x\"</b> & 'y'";
  content.case_toml_text = "name = \"a <tag>\"\n";
  content.summary = {{"max contact force", "167.5 kN"}, {"<key>", "v&v"}};
  content.warnings = {"gnuplot not found: install it with `apt-get install gnuplot-nox`"};
  const std::string html = read_text_file(write_html_report(dir.path(), content).file);
  EXPECT_NE(html.find("<title>Run &lt;b&gt;&quot;x&quot;&lt;/b&gt; &amp; &#39;y&#39;</title>"), std::string::npos);
  EXPECT_NE(html.find("name = &quot;a &lt;tag&gt;&quot;"), std::string::npos);
  EXPECT_NE(html.find("<th>max contact force</th><td>167.5 kN</td>"), std::string::npos);
  EXPECT_NE(html.find("<th>&lt;key&gt;</th><td>v&amp;v</td>"), std::string::npos);
  EXPECT_NE(html.find("gnuplot not found"), std::string::npos);
  EXPECT_EQ(html.find("<b>"), std::string::npos);
  const test::XmlCheck xml = test::check_xml(html.substr(html.find("<html")));
  EXPECT_TRUE(xml.well_formed) << xml.error;  // our own markup closes every element
}

TEST(HtmlReport, MissingOrOutsideFiguresAreNeverLinked) {
  TempDir dir;
  write_fake_png(dir.path().parent_path() / "outside.png", 0);
  ReportContent content;
  content.figures = {{"missing.png", "not there"}, {"../outside.png", "outside"}, {"/etc/passwd", "absolute"}};
  const WrittenReport r = write_html_report(dir.path(), content);
  EXPECT_EQ(r.warnings.size(), 3u);
  const std::string html = read_text_file(r.file);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_NE(html.find("No figures."), std::string::npos);
  std::filesystem::remove(dir.path().parent_path() / "outside.png");
}

TEST(HtmlReport, LinksTheSvgOnlyWhenItExists) {
  TempDir dir;
  write_fake_png(dir.path() / "a.png", 0);
  write_fake_png(dir.path() / "b.png", 0);
  dir.write("b.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\"/>");
  ReportContent content;
  content.figures = {{"a.png", "A"}, {"b.png", "B"}};
  const std::string html = read_text_file(write_html_report(dir.path(), content).file);
  EXPECT_EQ(html.find("href=\"a.svg\""), std::string::npos);
  EXPECT_NE(html.find("href=\"b.svg\""), std::string::npos);
}

// ---- the command ----

int run_cli(const TempDir& dir, const std::string& args, std::string* err = nullptr) {
  const vibroimpact::testing::CliRun r = vibroimpact::testing::run_cli(dir, args);
  if (err) *err = r.err;
  return r.exit_code;
}

void write_run(const TempDir& dir, const std::string& name, double amplitude) {
  std::string csv = "t_s,w1_m,w2_m,v1_mps,v2_mps,m2_kg,contact_force_n,support_force_n,dissipated_energy_j\n";
  for (int i = 0; i <= 4000; ++i) {
    const double t = i * 5e-4, s = std::sin(2 * 3.14159265 * 16 * t);
    csv += std::to_string(t) + "," + std::to_string(amplitude * s) + "," + std::to_string(amplitude * s * 0.9) +
           ",0,0," + std::to_string(5000 - 100 * t) + "," + std::to_string(s > 0.9 ? 1e5 * s : 0.0) + "," +
           std::to_string(5e6 * amplitude * s) + "," + std::to_string(10 * t) + "\n";
  }
  dir.write(name + "/timeseries.csv", csv);
  dir.write(name + "/case.toml", "name = \"" + name + "\"\n");
}

TEST(PlotCommand, ComparesTwoRunFoldersIntoFiguresAndAReport) {
  if (!find_executable("gnuplot")) GTEST_SKIP() << "gnuplot not installed (apt-get install gnuplot-nox)";
  TempDir dir;
  write_run(dir, "constant_mass", 2e-3);
  write_run(dir, "variable_mass", 2.2e-3);
  std::string err;
  ASSERT_EQ(run_cli(dir, "plot --compare constant_mass variable_mass -o cmp --size 1000x600 --figures png,svg", &err), 0) << err;
  for (const char* stem : {"compare_w1", "compare_w2", "compare_load_mass", "compare_contact_force",
                           "compare_support_force", "compare_dissipated_energy"}) {
    const std::string png = test::read_file_bytes(dir.path() / "cmp" / (std::string(stem) + ".png"));
    ASSERT_TRUE(test::has_png_signature(png)) << stem;
    EXPECT_EQ(test::be32(png, 16), 1000u);
    EXPECT_EQ(test::be32(png, 20), 600u);
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "cmp" / (std::string(stem) + ".svg")));
  }
  const std::string html = read_text_file(dir.path() / "cmp/report.html");
  EXPECT_NE(html.find("constant_mass/case.toml"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
}

TEST(PlotCommand, FolderWithoutTimeseriesIsBadInput) {
  TempDir dir;
  write_run(dir, "good", 1e-3);
  std::filesystem::create_directories(dir.path() / "empty");
  std::string err;
  EXPECT_EQ(run_cli(dir, "plot --compare good empty", &err), 2);
  EXPECT_NE(err.find("empty"), std::string::npos) << err;
  EXPECT_NE(err.find("timeseries.csv"), std::string::npos) << err;
  EXPECT_EQ(run_cli(dir, "plot --compare good --size big", &err), 2);
  EXPECT_NE(err.find("--size"), std::string::npos) << err;
  EXPECT_EQ(run_cli(dir, "plot", &err), 2);  // --compare is required
  EXPECT_EQ(run_cli(dir, "plot --compare good --figures jpg", &err), 2);
  EXPECT_NE(err.find("--figures"), std::string::npos) << err;
}

// --figures picks the formats of every command that draws; simulate stands for them (they share
// cli/figure_flags.cpp). The files are told apart by their signatures, not by their names.
TEST(FigureFormats, SimulateWritesOnlyTheFormatsAskedFor) {
  if (!find_executable("gnuplot")) GTEST_SKIP() << "gnuplot not installed (apt-get install gnuplot-nox)";
  TempDir dir;
  const std::string run = std::string("simulate ") + VIBROIMPACT_SOURCE_DIR +
                          "/examples/paper_constant_mass.toml --set duration=0.3s --quiet -o ";
  std::string err;
  const auto count = [&](const char* folder, const char* extension) {
    std::size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path() / folder))
      if (e.path().extension() == extension) ++n;
    return n;
  };
  ASSERT_EQ(run_cli(dir, run + "default", &err), 0) << err;
  EXPECT_EQ(count("default", ".png"), 0u);
  EXPECT_GE(count("default", ".svg"), 5u);
  EXPECT_NE(read_text_file(dir.path() / "default/report.html").find("data:image/svg+xml;base64,PD94bWwg"),
            std::string::npos);  // "<?xml " encoded: the SVG document itself is embedded

  ASSERT_EQ(run_cli(dir, run + "raster --figures png", &err), 0) << err;
  EXPECT_EQ(count("raster", ".svg"), 0u);
  ASSERT_EQ(count("raster", ".png"), count("default", ".svg"));
  for (const auto& e : std::filesystem::directory_iterator(dir.path() / "raster"))
    if (e.path().extension() == ".png") {
      EXPECT_TRUE(test::has_png_signature(test::read_file_bytes(e.path()))) << e.path();
    }

  ASSERT_EQ(run_cli(dir, run + "both --figures png,svg", &err), 0) << err;
  EXPECT_EQ(count("both", ".png"), count("both", ".svg"));

  EXPECT_EQ(run_cli(dir, run + "bad --figures svg,gif", &err), 2);
  EXPECT_NE(err.find("--figures"), std::string::npos) << err;
  EXPECT_NE(err.find("gif"), std::string::npos) << err;
}

}  // namespace
}  // namespace vibroimpact::plot
