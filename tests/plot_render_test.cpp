// SPDX-License-Identifier: MIT
// The generic figure renderer: escaping of user strings, validation, units, heat maps with a
// discrete legend and with a colour bar, multi-panel layouts, and the gnuplot process driver.
// Reference for the images: their decoded pixels and XML structure (plot_image_checks.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "plot_image_checks.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/plot/gnuplot.hpp"
#include "vibroimpact/plot/render.hpp"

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

Figure simple_figure(std::string title = "simple") {
  Figure f;
  f.name = "simple";
  f.title = std::move(title);
  Panel p;
  p.x = time_axis();
  p.y = axis("w₁", DisplayUnit::Millimetre);
  std::vector<double> t, w;
  for (int i = 0; i <= 200; ++i) {
    t.push_back(i * 0.01);
    w.push_back(1e-3 * std::sin(i * 0.2));
  }
  p.series.push_back(line("frame", t, w));
  f.panels.push_back(p);
  return f;
}

void expect_png(const std::filesystem::path& file, int width, int height) {
  SCOPED_TRACE(file.string());
  const std::string bytes = test::read_file_bytes(file);
  ASSERT_TRUE(test::has_png_signature(bytes));
  const test::PngImage image = test::decode_png(bytes);
  EXPECT_EQ(image.width, static_cast<std::uint32_t>(width));
  EXPECT_EQ(image.height, static_cast<std::uint32_t>(height));
  const auto stats = test::pixel_statistics(image);
  EXPECT_GE(stats.distinct_colours, 10u);
  EXPECT_GT(stats.non_background_fraction, 0.01);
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

void expect_svg(const std::filesystem::path& file) {
  const test::XmlCheck xml = test::check_xml(test::read_file_bytes(file));
  ASSERT_TRUE(xml.well_formed) << file << ": " << xml.error;
  EXPECT_EQ(xml.root, "svg");
}

TEST(GnuplotStringLiteral, DoublesQuotesAndDropsControlCharacters) {
  EXPECT_EQ(gnuplot_string_literal("plain"), "'plain'");
  EXPECT_EQ(gnuplot_string_literal("it's"), "'it''s'");
  EXPECT_EQ(gnuplot_string_literal("a\nb\tc\rd"), "'a b c d'");
  EXPECT_EQ(gnuplot_string_literal("back\\slash `cmd` @macro"), "'back\\slash `cmd` @macro'");
}

TEST(GnuplotScript, UserStringsCannotEscapeTheirLiteral) {
  Figure f = simple_figure("x'\nsystem 'touch pwned'\n'");
  const std::string script = gnuplot_script(f, {});
  EXPECT_EQ(script.find("\nsystem"), std::string::npos);
  EXPECT_NE(script.find("title 'x'' system ''touch pwned'' '''"), std::string::npos);
}

TEST(GnuplotScript, DataIsConvertedToDisplayUnits) {
  Figure f = simple_figure();
  f.panels[0].series[0] = line("F", {0.0, 1.0}, {250e3, 125e3});
  f.panels[0].y = axis("F", DisplayUnit::Kilonewton);
  const std::string script = gnuplot_script(f, {});
  EXPECT_NE(script.find("\n0 250\n1 125\n"), std::string::npos);
  EXPECT_NE(script.find("set ylabel 'F, kN'"), std::string::npos);
}

// The data rows hold each number as C's printf("%.9g") writes it (the reference here is
// snprintf itself; the script is written with std::to_chars), and a gap as NaN.
TEST(GnuplotScript, DataNumbersArePrintfNineSignificantDigits) {
  const std::vector<double> y{1.0 / 3.0, -2.5e-7, 123456789.5, 1e20, 6.02214076e23, 5e-324,
                              0.1 + 0.2, 1e-5,    99999.99995, -0.0, 1.5e15,        std::nan("")};
  std::vector<double> x(y.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.1 * static_cast<double>(i);
  Figure f = simple_figure();
  f.panels[0].series[0] = line("y", x, y);
  f.panels[0].x = axis("x", DisplayUnit::None);
  f.panels[0].y = axis("y", DisplayUnit::None);
  const std::string script = gnuplot_script(f, {});
  std::string rows;
  for (std::size_t i = 0; i < x.size(); ++i) {
    char row[80];
    if (std::isfinite(y[i])) std::snprintf(row, sizeof row, "%.9g %.9g\n", x[i], y[i]);
    else std::snprintf(row, sizeof row, "%.9g NaN\n", x[i]);
    rows += row;
  }
  EXPECT_NE(script.find("<< EOD\n" + rows + "EOD\n"), std::string::npos) << rows << "\nnot in\n" << script;
}

TEST(GnuplotScript, MalformedFiguresThrowNamingTheProblem) {
  Figure bad_name = simple_figure();
  bad_name.name = "../escape";
  VIBROIMPACT_EXPECT_THROW_WITH(gnuplot_script(bad_name, {}), InvalidFigure, "file stem");
  Figure bad_colour = simple_figure();
  bad_colour.panels[0].series[0].colour = "red'; system 'x";
  VIBROIMPACT_EXPECT_THROW_WITH(gnuplot_script(bad_colour, {}), InvalidFigure, "#rrggbb");
  Figure bad_sizes = simple_figure();
  bad_sizes.panels[0].series[0].y.pop_back();
  VIBROIMPACT_EXPECT_THROW_WITH(gnuplot_script(bad_sizes, {}), InvalidFigure, "differ in length");
  Figure no_panels = simple_figure();
  no_panels.panels.clear();
  VIBROIMPACT_EXPECT_THROW_WITH(gnuplot_script(no_panels, {}), InvalidFigure, "no panels");
  Figure bad_map = simple_figure();
  bad_map.panels[0].heat_map = HeatMap{{1, 2}, {1, 2}, {1, 2, 3}, ColourBar{}};
  VIBROIMPACT_EXPECT_THROW_WITH(gnuplot_script(bad_map, {}), InvalidFigure, "x_centres.size() * y_centres.size()");
  PlotOptions bad_options;
  bad_options.width_px = 5;
  VIBROIMPACT_EXPECT_THROW_WITH(gnuplot_script(simple_figure(), bad_options), InvalidFigure, "width_px");
}

TEST(WriteFigure, BackquotesInTitlesAreNotExecuted) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const auto marker = dir.path() / "pwned";
  const PlotResult r = write_figure(simple_figure("`touch " + marker.string() + "` @x"), dir.path(), both_formats());
  ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_FALSE(std::filesystem::exists(marker));
  expect_png(dir.path() / "simple.png", 1200, 700);
}

TEST(WriteFigure, MultiPanelFigureWithCustomSize) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  Figure f = simple_figure();
  f.panels.push_back(f.panels[0]);
  f.panels.push_back(f.panels[0]);
  f.panels[1].y.log = true;    // negative half not drawable on a log axis: dropped, not an error
  f.panels[2].series.clear();  // an empty panel says "no data"
  f.columns = 2;
  f.size = {900, 600};
  const PlotResult r = write_figure(f, dir.path(), both_formats());
  keep_for_inspection(dir.path(), "multipanel");
  ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
  ASSERT_EQ(r.figures.size(), 1u);
  expect_png(r.figures[0].png, 900, 600);
  expect_svg(r.figures[0].svg);
}

Figure multiplicity_map_figure(bool log_x) {
  // A 40 x 30 parameter map of multiplicities in bands, with the special codes in a corner.
  HeatMap map;
  for (int i = 0; i < 40; ++i) map.x_centres.push_back(log_x ? 1e-3 * std::pow(1.1, i) : 1e-3 * (1 + i));
  for (int j = 0; j < 30; ++j) map.y_centres.push_back(1e6 * (1 + j));
  for (int j = 0; j < 30; ++j)
    for (int i = 0; i < 40; ++i) {
      double k = 1 + (i / 8 + j / 10) % 5;
      if (i < 3 && j < 3) k = multiplicity_codes::no_period;
      if (i < 3 && j > 26) k = multiplicity_codes::diverged;
      if (i > 37 && j < 2) k = multiplicity_codes::no_impacts;
      if (i == 20 && j == 15) k = std::nan("");
      if (i == 21 && j == 15) k = 57;  // no class: drawn as "other"
      map.values.push_back(k);
    }
  map.legend = multiplicity_legend();
  Panel p;
  p.title = "multiplicity k";
  p.x = axis("offset Δ", DisplayUnit::Millimetre, log_x);
  p.y = axis("stiffness C₂", DisplayUnit::KilonewtonPerMetre);
  p.heat_map = map;
  p.series.push_back(points("paper's case", {5e-3}, {5.28e6}, colours::black));
  Figure f;
  f.name = log_x ? "multiplicity_log" : "multiplicity";
  f.title = "Multiplicity map — test";
  f.panels.push_back(p);
  return f;
}

TEST(WriteFigure, MultiplicityMapWithDiscreteLegend) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const Figure linear = multiplicity_map_figure(false), logarithmic = multiplicity_map_figure(true);
  const std::string script = gnuplot_script(linear, both_formats());
  EXPECT_NE(script.find("rgbimage"), std::string::npos);  // regular grid: an image in the PNG
  for (const char* entry : {"'k = 1'", "'k = 5'", "'no period'", "'no impacts'", "'diverged'", "'other'"})
    EXPECT_NE(script.find(entry), std::string::npos) << entry;
  EXPECT_EQ(script.find("'k = 6'"), std::string::npos);  // absent classes are not in the key
  EXPECT_NE(gnuplot_script(logarithmic, {}).find("boxxyerror"), std::string::npos);  // log axis: boxes
  const std::vector<Figure> figures = {linear, logarithmic};
  const PlotResult r = write_figures(figures, dir.path(), both_formats());
  keep_for_inspection(dir.path(), "maps");
  ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
  ASSERT_EQ(r.figures.size(), 2u);
  for (const auto& f : r.figures) {
    expect_png(f.png, 1200, 700);
    expect_svg(f.svg);
  }
}

TEST(WriteFigure, SigmaMapWithColourBar) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  HeatMap map;
  for (int i = 0; i < 50; ++i) map.x_centres.push_back(10.0 + 0.2 * i);
  for (int j = 0; j < 40; ++j) map.y_centres.push_back(100e3 + 10e3 * j);
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 50; ++i) map.values.push_back(std::sin(0.1 * i) * std::cos(0.15 * j));
  map.legend = ColourBar{axis("σ", DisplayUnit::None)};
  Panel p;
  p.x = axis("excitation frequency ν", DisplayUnit::Hertz);
  p.y = axis("force amplitude A", DisplayUnit::Kilonewton);
  p.heat_map = map;
  Figure f;
  f.name = "sigma";
  f.title = "σ map";
  f.panels = {p};
  const PlotResult r = write_figure(f, dir.path(), both_formats());
  keep_for_inspection(dir.path(), "maps");
  ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
  expect_png(dir.path() / "sigma.png", 1200, 700);
  expect_svg(dir.path() / "sigma.svg");
}

// A colour-bar map drawn as boxes (a log axis: boxes in the PNG too) spans the palette from its
// lowest to its highest value. Independent check: the decoded PNG's pixels. gnuplot leaves boxes
// that reach past the plot range (every edge cell's, widened by a hair) out of the colour
// autoscale; before the colour range was set from the data, both cells came out the teal of
// the default [-10:10]'s middle.
TEST(WriteFigure, BoxedColourMapSpansThePaletteFromLowestToHighestValue) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  HeatMap map;
  map.x_centres = {2500.0, 5000.0};
  map.y_centres = {15.5, 16.5};
  map.values = {1.0, 1.4, 1.4, 1.0};
  map.legend = ColourBar{axis("σ", DisplayUnit::None)};
  Panel p;
  p.x = axis("load mass m₂", DisplayUnit::Kilogram);
  p.x.log = true;
  p.y = axis("excitation frequency ν", DisplayUnit::Hertz);
  p.heat_map = map;
  Figure f;
  f.name = "two_by_two";
  f.panels = {p};
  const PlotResult r = write_figure(f, dir.path(), both_formats());
  keep_for_inspection(dir.path(), "maps");
  ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
  const test::PngImage image = test::decode_png(test::read_file_bytes(dir.path() / "two_by_two.png"));
  ASSERT_GE(image.channels, 3);
  const auto pixels_near = [&](int red, int green, int blue) {
    std::size_t n = 0;
    for (std::size_t at = 0; at + 2 < image.pixels.size(); at += static_cast<std::size_t>(image.channels))
      if (std::abs(image.pixels[at] - red) < 12 && std::abs(image.pixels[at + 1] - green) < 12 &&
          std::abs(image.pixels[at + 2] - blue) < 12)
        ++n;
    return n;
  };
  // Two cells each of the palette's ends (#440154, #fde725), far more than the colour bar holds.
  EXPECT_GT(pixels_near(0x44, 0x01, 0x54), 40000u);
  EXPECT_GT(pixels_near(0xfd, 0xe7, 0x25), 40000u);
}

// The axes of a map span exactly its grid points, on linear and log axes alike: the outer
// cells end there. Independent check: the grid's own first and last values (a 2 x 2 design
// grid whose cells, extended by half a cell, reached a negative spring stiffness).
TEST(WriteFigure, MapAxesSpanExactlyTheGridPoints) {
  HeatMap map;
  map.x_centres = {20.0, 50.0};         // mm
  map.y_centres = {10560.0, 52800.0};  // kN/m
  map.values = {1.0, 2.0, 2.0, 1.0};
  map.legend = ColourBar{axis("Fmax", DisplayUnit::None)};
  Panel p;
  p.x = axis("support.offset", DisplayUnit::None);
  p.y = axis("support.extra_stiffness", DisplayUnit::None);
  p.heat_map = map;
  Figure f;
  f.name = "design_grid";
  f.panels = {p};
  const std::string linear = gnuplot_script(f, both_formats());
  EXPECT_NE(linear.find("set xrange [20:50]"), std::string::npos) << linear;
  EXPECT_NE(linear.find("set yrange [10560:52800]"), std::string::npos) << linear;
  f.panels[0].y.log = true;  // log axis: boxes, the same span
  const std::string logarithmic = gnuplot_script(f, both_formats());
  EXPECT_NE(logarithmic.find("set yrange [10560:52800]"), std::string::npos) << logarithmic;
}

TEST(WriteFigure, BifurcationDiagramWithTwoSweeps) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  Series up = points("sweep up", {}, {}, colours::blue), down = points("sweep down", {}, {}, colours::red);
  for (int i = 0; i < 400; ++i) {
    const double nu = 10.0 + 0.025 * i;
    for (int k = 0; k < 3; ++k) {
      up.x.push_back(nu);
      up.y.push_back(1e-3 * (1 + 0.1 * k * (nu > 14)));
      down.x.push_back(nu);
      down.y.push_back(1e-3 * (1.05 + 0.1 * k * (nu > 13)));
    }
  }
  Panel p;
  p.x = axis("excitation frequency ν", DisplayUnit::Hertz);
  p.y = axis("stroboscopic w₁", DisplayUnit::Millimetre);
  p.series = {up, down};
  Figure f;
  f.name = "bifurcation";
  f.title = "Bifurcation diagram";
  f.panels = {p};
  const PlotResult r = write_figure(f, dir.path(), both_formats());
  keep_for_inspection(dir.path(), "maps");
  ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
  expect_png(dir.path() / "bifurcation.png", 1200, 700);
}

TEST(WriteFigure, GnuplotErrorsBecomeWarnings) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  PlotOptions options;
  options.font = "DejaVu Sans";
  // A gnuplot that fails: /bin/false stands in for a broken installation.
  options.gnuplot_executable = "/bin/false";
  const PlotResult r = write_figure(simple_figure(), dir.path(), options);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("gnuplot failed"), std::string::npos);
  EXPECT_TRUE(r.figures.empty());
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "simple.png"));
}

TEST(FindExecutable, FindsByPathOrName) {
  EXPECT_TRUE(find_executable("sh").has_value());
  EXPECT_TRUE(find_executable("/bin/sh").has_value());
  EXPECT_FALSE(find_executable("/nonexistent/gnuplot").has_value());
  EXPECT_FALSE(find_executable("").has_value());
}

TEST(RunGnuplot, CollectsErrorOutputAndExitCode) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const auto gnuplot = find_executable("gnuplot");
  const GnuplotRun ok = run_gnuplot(*gnuplot, "print 1+1\n", dir.path());
  EXPECT_TRUE(ok.ok());
  EXPECT_NE(ok.error_output.find("2"), std::string::npos);
  const GnuplotRun bad = run_gnuplot(*gnuplot, "plot no_such_function(x)\n", dir.path());
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.error_output.find("undefined function"), std::string::npos);
}

TEST(RunGnuplot, LargeScriptsDoNotDeadlock) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  // Lots of output while we are still writing: stdin and stdout pipes are served together.
  std::string script;
  for (int i = 0; i < 20000; ++i) script += "print 'line " + std::to_string(i) + " of chatter'\n";
  const GnuplotRun run = run_gnuplot(*find_executable("gnuplot"), script, dir.path(), 60.0);
  EXPECT_TRUE(run.ok());
  EXPECT_FALSE(run.timed_out);
  EXPECT_GT(run.error_output.size(), 60000u);
}

}  // namespace
}  // namespace vibroimpact::plot
