// SPDX-License-Identifier: MIT
// The figures of a run and of a comparison, drawn from a synthetic SimulationResult (a growing
// 16 Hz sine for the displacements, a pulse train for the contact force, a linear mass loss),
// and the HTML report over them. Reference: the files themselves — PNG signature, IHDR size,
// decoded pixels (plot_image_checks.hpp), SVG well-formedness and root size.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>

#include "plot_image_checks.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/output/html_report.hpp"
#include "vibroimpact/plot/gnuplot.hpp"
#include "vibroimpact/plot/simulation_figures.hpp"

namespace vibroimpact::plot {
namespace {

using vibroimpact::testing::TempDir;

// PNG and SVG: the tests below read the raster's pixels too (the default is SVG only).
PlotOptions both_formats() {
  PlotOptions options;
  options.png = true;
  return options;
}

#define SKIP_WITHOUT_GNUPLOT()     \
  if (!find_executable("gnuplot")) \
  GTEST_SKIP() << "gnuplot not installed (apt-get install gnuplot-nox); figure tests skipped"

// A 120 s run at 2 kHz, the size of the paper's runs: 240 000 samples, 1920 impacts.
SimulationResult synthetic_result(double duration_s = 120.0, double rate_hz = 2000.0) {
  SimulationResult r;
  TimeSeries& ts = r.series;
  const double nu = 16.0, two_pi = 2.0 * std::numbers::pi;
  const auto n = static_cast<std::size_t>(duration_s * rate_hz) + 1;
  double energy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    const double envelope = 1.0 - std::exp(-t / 2.0);
    const double w1 = 2e-3 * envelope * std::sin(two_pi * nu * t);
    ts.t_s.push_back(t);
    ts.w1_m.push_back(w1);
    ts.w2_m.push_back(w1 - 0.5e-3 * envelope * (1.0 + std::cos(two_pi * nu * t)));
    ts.v1_mps.push_back(2e-3 * envelope * two_pi * nu * std::cos(two_pi * nu * t));
    ts.v2_mps.push_back(ts.v1_mps.back());
    ts.m2_kg.push_back(5000.0 - 1000.0 * t / duration_s);
    // One 3 ms pulse per period, its height varying from period to period.
    const double phase = std::fmod(t * nu, 1.0);
    const double period_index = std::floor(t * nu);
    const double height = 150e3 + 100e3 * std::sin(0.37 * period_index);
    const double pulse = phase < 0.048 ? height * std::sin(std::numbers::pi * phase / 0.048) : 0.0;
    ts.contact_force_n.push_back(pulse);
    ts.support_force_n.push_back(5.28e6 * w1 + 127680.0 * ts.v1_mps.back());
    energy += pulse * 1e-6;
    ts.dissipated_energy_j.push_back(energy);
  }
  for (double t = 0.0; t < duration_s; t += 1.0 / nu) {
    ImpactRecord impact;
    impact.onset_s = t;
    impact.release_s = t + 0.003;
    impact.peak_force_n = 150e3 + 100e3 * std::sin(0.37 * std::floor(t * nu + 0.5));
    r.impacts.push_back(impact);
  }
  return r;
}

Case synthetic_case() {
  Case c;
  c.name = "paper case: linear m2(t) — 'quoted' & <escaped> `not run`";
  c.duration_s = 120.0;
  c.load_mass = LinearMassLoss{5000.0, 2500.0, 120.0};
  return c;
}

void expect_valid_png(const std::filesystem::path& file, int width, int height) {
  SCOPED_TRACE(file.string());
  const std::string bytes = test::read_file_bytes(file);
  ASSERT_TRUE(test::has_png_signature(bytes));
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(test::be32(bytes, 16), static_cast<std::uint32_t>(width));   // IHDR width
  EXPECT_EQ(test::be32(bytes, 20), static_cast<std::uint32_t>(height));  // IHDR height
  const test::PngImage image = test::decode_png(bytes);
  const test::PixelStatistics stats = test::pixel_statistics(image);
  // Not blank: axes, text and curves in several colours, antialiased.
  EXPECT_GE(stats.distinct_colours, 20u);
  EXPECT_GT(stats.non_background_fraction, 0.01);
}

void expect_valid_svg(const std::filesystem::path& file, int width, int height) {
  SCOPED_TRACE(file.string());
  const test::XmlCheck xml = test::check_xml(test::read_file_bytes(file));
  ASSERT_TRUE(xml.well_formed) << xml.error;
  EXPECT_EQ(xml.root, "svg");
  EXPECT_EQ(xml.root_width, std::to_string(width));
  EXPECT_EQ(xml.root_height, std::to_string(height));
}

// Keeps a copy of the figures for a human to look at when VIBROIMPACT_PLOT_TEST_KEEP names a folder.
void keep_for_inspection(const std::filesystem::path& from, const std::string& name) {
  if (const char* keep = std::getenv("VIBROIMPACT_PLOT_TEST_KEEP")) {
    const auto to = std::filesystem::path(keep) / name;
    std::filesystem::create_directories(to);
    std::filesystem::copy(from, to,
                          std::filesystem::copy_options::overwrite_existing | std::filesystem::copy_options::recursive);
  }
}

TEST(SimulationFigures, EveryFigureIsAValidNonBlankPngAndSvg) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const Case c = synthetic_case();
  const PlotResult result = write_simulation_figures(c, synthetic_result(), dir.path(), both_formats());
  keep_for_inspection(dir.path(), "simulation");
  EXPECT_TRUE(result.warnings.empty()) << result.warnings.front();
  const std::vector<std::string> expected = {"displacements",  "load_mass",         "contact_force", "support_force",
                                             "phase_portrait", "dissipated_energy", "impact_peaks"};
  ASSERT_EQ(result.figures.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const WrittenFigure& f = result.figures[i];
    EXPECT_EQ(f.name, expected[i]);
    EXPECT_NE(f.title.find(c.name), std::string::npos) << "title carries the case name";
    const int width = f.name == "phase_portrait" ? 900 : 1200;
    expect_valid_png(f.png, width, 700);
    expect_valid_svg(f.svg, width, 700);
  }
  EXPECT_EQ(result.files.size(), 2 * expected.size());
}

// A constant mass has no load-mass figure (it was drawn as an empty-looking flat line).
TEST(SimulationFigures, ConstantMassHasNoLoadMassFigure) {
  Case c = synthetic_case();
  c.load_mass = ConstantMass{5000.0};
  for (const Figure& f : simulation_figures(c, synthetic_result())) EXPECT_NE(f.name, "load_mass");
  bool contact_from_zero = false;
  for (const Figure& f : simulation_figures(c, synthetic_result()))
    if (f.name == "contact_force") contact_from_zero = f.panels.at(0).y.min == 0.0 && f.panels.at(1).y.min == 0.0;
  EXPECT_TRUE(contact_from_zero) << "a contact force never pulls: its axis starts at 0";
}

TEST(SimulationFigures, RequestedSizeIsHonoured) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  PlotOptions options;
  options.width_px = 800;
  options.height_px = 500;
  options.png = true;
  options.svg = false;
  const PlotResult result = write_simulation_figures(synthetic_case(), synthetic_result(10.0), dir.path(), options);
  ASSERT_FALSE(result.figures.empty());
  for (const WrittenFigure& f : result.figures) {
    EXPECT_TRUE(f.svg.empty());
    expect_valid_png(f.png, f.name == "phase_portrait" ? std::min(800, 500 * 8 / 7 + 100) : 800, 500);
  }
}

TEST(SimulationFigures, MissingGnuplotWarnsAndKeepsScripts) {
  TempDir dir;
  PlotOptions options;
  options.gnuplot_executable = (dir.path() / "no-such-gnuplot").string();
  const PlotResult result = write_simulation_figures(synthetic_case(), synthetic_result(2.0), dir.path(), options);
  EXPECT_FALSE(result.gnuplot_found);
  ASSERT_FALSE(result.warnings.empty());
  EXPECT_EQ(result.warnings.front(), "gnuplot not found: install it with `apt-get install gnuplot-nox`");
  EXPECT_TRUE(result.figures.empty());
  // The scripts are written, so the figures can be drawn later with `gnuplot NAME.gp`.
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "displacements.gp"));
}

TEST(SimulationFigures, EmptyResultGivesWarningNotFigures) {
  TempDir dir;
  const PlotResult result = write_simulation_figures(synthetic_case(), SimulationResult{}, dir.path());
  EXPECT_TRUE(result.figures.empty());
  ASSERT_EQ(result.warnings.size(), 1u);
  EXPECT_NE(result.warnings[0].find("no time series"), std::string::npos);
}

TEST(SimulationFigures, FiguresUseDisplayUnitsAndTheZoomWindow) {
  PlotOptions options;
  const auto figures = simulation_figures(synthetic_case(), synthetic_result(10.0), options);
  ASSERT_FALSE(figures.empty());
  const Figure& d = figures[0];
  ASSERT_EQ(d.panels.size(), 2u);
  EXPECT_EQ(d.panels[0].y.unit, DisplayUnit::Millimetre);
  EXPECT_EQ(d.panels[0].x.unit, DisplayUnit::Second);
  // Zoom: the last 5 periods of 1/16 s.
  ASSERT_TRUE(d.panels[1].x.min && d.panels[1].x.max);
  EXPECT_NEAR(*d.panels[1].x.max - *d.panels[1].x.min, 5.0 / 16.0, 1e-12);
  const std::string script = gnuplot_script(d, options);
  EXPECT_NE(script.find("set ylabel 'displacement w (positive down), mm'"), std::string::npos);
  EXPECT_NE(script.find("set xlabel 'time t, s'"), std::string::npos);
}

void write_csv(const std::filesystem::path& dir, const TimeSeries& ts) {
  std::filesystem::create_directories(dir);
  std::ofstream out(dir / "timeseries.csv");
  out << "t_s,w1_m,w2_m,v1_mps,v2_mps,m2_kg,contact_force_n,support_force_n,dissipated_energy_j\n";
  out.precision(10);
  for (std::size_t i = 0; i < ts.size(); ++i)
    out << ts.t_s[i] << ',' << ts.w1_m[i] << ',' << ts.w2_m[i] << ',' << ts.v1_mps[i] << ',' << ts.v2_mps[i] << ','
        << ts.m2_kg[i] << ',' << ts.contact_force_n[i] << ',' << ts.support_force_n[i] << ','
        << ts.dissipated_energy_j[i] << '\n';
}

TEST(ReadTimeseriesCsv, ReadsColumnsByName) {
  TempDir dir;
  dir.write("a/timeseries.csv", "# comment\nw1_m,t_s,extra\n0.001,0,7\n0.002,0.5,8\r\n");
  const TimeSeries ts = read_timeseries_csv(dir.path() / "a/timeseries.csv");
  ASSERT_EQ(ts.size(), 2u);
  EXPECT_EQ(ts.t_s[1], 0.5);
  EXPECT_EQ(ts.w1_m[1], 0.002);
  EXPECT_TRUE(ts.m2_kg.empty());
}

TEST(ReadTimeseriesCsv, BadInputThrowsWithFileAndLine) {
  TempDir dir;
  dir.write("bad.csv", "t_s,w1_m\n0,1\n0.1,x\n");
  VIBROIMPACT_EXPECT_THROW_WITH(read_timeseries_csv(dir.path() / "bad.csv"), std::runtime_error, "bad.csv:3", "'x'");
  dir.write("short.csv", "t_s,w1_m\n0\n");
  VIBROIMPACT_EXPECT_THROW_WITH(read_timeseries_csv(dir.path() / "short.csv"), std::runtime_error, "short.csv:2");
  dir.write("no_t.csv", "w1_m\n0\n");
  VIBROIMPACT_EXPECT_THROW_WITH(read_timeseries_csv(dir.path() / "no_t.csv"), std::runtime_error, "t_s");
  VIBROIMPACT_EXPECT_THROW_WITH(read_timeseries_csv(dir.path() / "missing.csv"), std::runtime_error, "cannot open");
}

TEST(ComparisonFigures, OverlaysRunsFromTheirFolders) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  SimulationResult constant = synthetic_result(20.0, 1000.0), variable = constant;
  for (auto& m : constant.series.m2_kg) m = 5000.0;
  for (auto& w : variable.series.w1_m) w *= 1.1;
  write_csv(dir.path() / "constant_mass", constant.series);
  write_csv(dir.path() / "variable_mass", variable.series);
  const auto out = dir.path() / "comparison";
  const PlotResult result = write_comparison_figures(
      {dir.path() / "constant_mass", dir.path() / "variable_mass", dir.path() / "missing"}, out, both_formats());
  keep_for_inspection(out, "comparison");
  ASSERT_EQ(result.warnings.size(), 1u);  // the missing folder
  EXPECT_NE(result.warnings[0].find("missing"), std::string::npos);
  ASSERT_EQ(result.figures.size(), 6u);
  for (const WrittenFigure& f : result.figures) {
    expect_valid_png(f.png, 1200, 700);
    expect_valid_svg(f.svg, 1200, 700);
  }
  const std::string script = gnuplot_script(
      comparison_figures({{"constant_mass", constant.series}, {"variable_mass", variable.series}})[0], PlotOptions{});
  EXPECT_NE(script.find("title 'constant_mass'"), std::string::npos);
  EXPECT_NE(script.find("title 'variable_mass'"), std::string::npos);
}

TEST(ComparisonFigures, NoReadableRunGivesWarning) {
  TempDir dir;
  const PlotResult result = write_comparison_figures({dir.path() / "nothing"}, dir.path() / "out");
  EXPECT_TRUE(result.figures.empty());
  EXPECT_EQ(result.warnings.size(), 2u);
}

TEST(SimulationReport, DefaultFiguresAreSvgOnlyAndTheReportEmbedsThem) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const Case c = synthetic_case();
  const PlotResult plots = write_simulation_figures(c, synthetic_result(10.0), dir.path());
  ASSERT_FALSE(plots.figures.empty());
  for (const WrittenFigure& f : plots.figures) {
    EXPECT_TRUE(f.png.empty()) << f.name;
    EXPECT_TRUE(std::filesystem::exists(f.svg)) << f.name;
  }
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) EXPECT_NE(e.path().extension(), ".png");
  const WrittenReport report =
      write_html_report(dir.path(), ReportContent{"svg", "", {}, report_figures(plots), {}});
  EXPECT_TRUE(report.warnings.empty());
  const std::string html = vibroimpact::testing::read_text_file(report.file);
  // Each figure's SVG document ("<?xml " encoded) is embedded, and its file linked.
  std::size_t embedded = 0;
  for (std::size_t at = 0; (at = html.find("src=\"data:image/svg+xml;base64,PD94bWwg", at)) != std::string::npos; ++at)
    ++embedded;
  EXPECT_EQ(embedded, plots.figures.size());
  for (const WrittenFigure& f : plots.figures)
    EXPECT_NE(html.find("href=\"" + f.svg.filename().string() + "\""), std::string::npos) << f.name;
}

TEST(SimulationReport, EmbedsEveryFigureAndReferencesOnlyExistingFiles) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const Case c = synthetic_case();
  const PlotResult plots = write_simulation_figures(c, synthetic_result(10.0), dir.path(), both_formats());
  ReportContent content{"Simulation — " + c.name,
                        "name = \"paper\"\n[load]\nmass_kg = 5000\n",
                        {{"frame amplitude", "1.00 mm"}, {"impacts", "160"}},
                        report_figures(plots),
                        {"a <warning> & more"}};
  content.figures.push_back({"not_there.png", "missing figure"});
  const WrittenReport report = write_html_report(dir.path(), content);
  keep_for_inspection(dir.path(), "report");
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("not_there.png"), std::string::npos);
  const std::string html = vibroimpact::testing::read_text_file(report.file);
  // Every PNG embedded, every SVG linked next to it; the missing one neither.
  std::size_t embedded = 0;
  for (std::size_t at = 0; (at = html.find("src=\"data:image/png;base64,iVBORw0KGgo", at)) != std::string::npos; ++at)
    ++embedded;
  EXPECT_EQ(embedded, plots.figures.size());
  EXPECT_EQ(html.find("not_there.png\""), std::string::npos);
  // Every href / src that is not a data URI or a fragment names a file that exists.
  for (const std::string attribute : {"href=\"", "src=\""}) {
    for (std::size_t at = 0; (at = html.find(attribute, at)) != std::string::npos;) {
      at += attribute.size();
      const std::string target = html.substr(at, html.find('"', at) - at);
      if (target.rfind("data:", 0) == 0 || target.rfind("#", 0) == 0) continue;
      EXPECT_TRUE(std::filesystem::exists(dir.path() / target)) << target;
    }
  }
  // Escaped user text; no external resources.
  EXPECT_NE(html.find("&lt;escaped&gt;"), std::string::npos);
  EXPECT_NE(html.find("a &lt;warning&gt; &amp; more"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

}  // namespace
}  // namespace vibroimpact::plot
