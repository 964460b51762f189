// SPDX-License-Identifier: MIT
// Figure defects an engineer met (issue "what an engineer reads"), each with the test that
// failed before its fix: titles that ignore --set, a chaotic attractor drawn over one period
// with 24 of the 0-1 test's 1001 points, maps without the baseline design and with a stiffness
// axis in kN/m instead of multiples of C1, titles running off the figure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <regex>

#include "support/cli_runner.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/formats/sweep_axis.hpp"
#include "vibroimpact/output/design_report.hpp"
#include "vibroimpact/plot/render.hpp"
#include "vibroimpact/plot/simulation_figures.hpp"
#include "vibroimpact/plot/study_figures.hpp"

namespace vibroimpact {
namespace {

using testing::run_cli;
using testing::TempDir;

std::string example(const char* name) { return std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/" + name; }

const plot::Figure& named(const std::vector<plot::Figure>& figures, const std::string& name) {
  const auto it = std::find_if(figures.begin(), figures.end(), [&](const plot::Figure& f) { return f.name == name; });
  if (it == figures.end()) throw std::runtime_error("no figure " + name);
  return *it;
}

TEST(RegimeFigures, TitleNamesTheCaseThatRanWithItsSetValues) {
  TempDir dir;
  const auto run = run_cli(dir, "regime " + testing::quoted(example("paper_dual_spring.toml")) +
                                    " --set \"support.offset=22 mm\" --starts 2 -q -o r");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string svg = testing::read_text_file(dir.path() / "r" / "regime_phase_portraits.svg");
  EXPECT_NE(svg.find("support.offset = 22 mm"), std::string::npos) << "the title ignores --set";
  EXPECT_NE(run.out.find("(--set support.offset = 22 mm)"), std::string::npos) << run.out;
}

TEST(FigureTitle, TooLongForOneLineIsWrapped) {
  plot::Figure f;
  f.name = "t";
  f.title = "Phase portraits of the attractors — " + std::string(200, 'x').replace(100, 1, " ");
  plot::Panel p;
  p.series.push_back(plot::line("a", {0.0, 1.0}, {0.0, 1.0}, plot::colours::blue));
  f.panels = {p};
  const std::string script = plot::gnuplot_script(f, plot::PlotOptions{});
  // The multiplot title is a double-quoted string with a line break.
  EXPECT_TRUE(std::regex_search(script, std::regex("set multiplot title \"[^\"]*\\\\n"))) << script.substr(0, 2000);
}

TEST(RegimeFigures, ChaoticAttractorShowsEveryZeroOneSampleAndAPortraitOfTheWindow) {
  // Dual springs at 22 mm, C2 = 12 C1: chaotic in the paper's map (regime_detection_test).
  Case c = read_case_file(example("paper_dual_spring.toml")).machine;
  c.support.extra_stages[0].offset_m = 0.022;
  c.support.extra_stages[0].stiffness_n_per_m = 12 * c.support.base_stiffness_n_per_m;
  AttractorSearchOptions o;
  o.starts.random_starts = 0;
  o.starts.static_equilibrium = false;
  const AttractorSearch s = find_attractors(c, o);
  ASSERT_FALSE(s.attractors.empty());
  const RegimeReport& r = s.attractors[0].report;
  ASSERT_EQ(r.regime, RegimeClass::Chaotic) << r.method;
  // The 0-1 test's sample count as its method says ("on 1001 stroboscopic samples").
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.method, m, std::regex("on ([0-9]+) stroboscopic samples"))) << r.method;
  const std::size_t tested = std::stoul(m[1]);
  EXPECT_EQ(r.zero_one_samples.size(), tested);
  const std::vector<plot::Figure> figures = plot::regime_figures(c, s);
  const plot::Figure& strobe = named(figures, "regime_stroboscope");
  ASSERT_FALSE(strobe.panels.at(0).series.empty());
  EXPECT_EQ(strobe.panels[0].series[0].x.size(), tested + r.stroboscope.size());
  // The portrait covers the steady window (24 periods), not one period.
  const double periods = (r.t_s.back() - r.t_s.front()) * c.excitation.frequency_hz;
  EXPECT_NEAR(periods, r.window_periods, 0.01);
  EXPECT_GE(r.window_periods, 24);
  // The time-history titles say what is drawn: the steady window, with its period count taken
  // from the data's time span (not "one cycle of k periods", which a chaotic regime has not).
  const std::string window = "the steady window of " + std::to_string(std::lround(periods)) + " periods";
  for (const char* figure : {"regime_time_histories", "regime_impact_forces"}) {
    const plot::Figure& f = named(figures, figure);
    EXPECT_NE(f.title.find(window), std::string::npos) << f.title;
    EXPECT_EQ(f.title.find("one cycle"), std::string::npos) << f.title;
    EXPECT_EQ(f.panels.at(0).x.quantity, "time in the steady window");
  }
  // Beside a periodic attractor (the same report as a period-3 regime), the title names both.
  AttractorSearch mixed = s;
  mixed.attractors.push_back(s.attractors[0]);
  mixed.attractors.back().report.regime = RegimeClass::Periodic;
  mixed.attractors.back().report.multiplicity = 3;
  const std::vector<plot::Figure> mixed_figures = plot::regime_figures(c, mixed);
  const plot::Figure& both = named(mixed_figures, "regime_time_histories");
  EXPECT_NE(both.title.find("one cycle of k periods, or " + window + " for a regime without period"), std::string::npos)
      << both.title;
}

// The safe-region figure's two maps are over the same design variables: their plot areas
// share the left and right edges (every panel's margins are the same in the gnuplot script),
// so the current and recommended designs line up from one map to the other (issue 15).
TEST(DesignFigures, SafeRegionMapsShareTheirPlotAreaEdges) {
  DesignRecommendation r;
  r.variables = {DesignVariable{"support.offset", 0.020, 0.050, 4},
                 DesignVariable{"support.extra_stiffness", 1.056e7, 5.28e7, 3}};
  r.grid_shape = {4, 3};
  for (std::size_t j = 0; j < 3; ++j)
    for (std::size_t i = 0; i < 4; ++i) {
      DesignCandidate d;
      d.values = {design_grid_value(r.variables[0], i), design_grid_value(r.variables[1], j)};
      d.passes = i == 0 && j == 1;
      d.worst_code = i < 2 ? 3.0 : 1.0;
      d.max_impact_force_n = 1.1e5 + 1e4 * static_cast<double>(i + j);
      r.candidates.push_back(d);
    }
  r.current_values = {0.030, 3.168e7};
  r.recommended = 4;
  const Case c = read_case_file(example("paper_design_machine.toml")).machine;
  const std::vector<plot::Figure> figures = design_figures(c, DesignCheck{}, &r);
  const plot::Figure& f = named(figures, "design_safe_region");
  ASSERT_EQ(f.panels.size(), 2U);
  plot::PlotOptions both_formats;
  both_formats.png = true;
  const std::string script = plot::gnuplot_script(f, both_formats);
  for (const char* side : {"lmargin", "rmargin"}) {
    const std::regex margin(std::string("set ") + side + " at screen ([-0-9.e]+)");
    std::vector<std::string> values;
    for (auto it = std::sregex_iterator(script.begin(), script.end(), margin); it != std::sregex_iterator(); ++it)
      values.push_back((*it)[1]);
    // One per panel and terminal (PNG, SVG), all the same.
    ASSERT_EQ(values.size(), 2 * f.panels.size()) << side << "\n" << script.substr(0, 3000);
    for (const std::string& v : values) EXPECT_EQ(v, values.front()) << side;
  }
  // The colour bar sits right of the shared edge, inside the figure.
  std::smatch bar, right;
  ASSERT_TRUE(std::regex_search(script, bar, std::regex("set colorbox vertical user origin screen ([0-9.e]+)")));
  ASSERT_TRUE(std::regex_search(script, right, std::regex("set rmargin at screen ([0-9.e]+)")));
  EXPECT_GT(std::stod(bar[1]), std::stod(right[1]));
  EXPECT_LT(std::stod(bar[1]), 0.95);
}

TEST(SweepFigures, MapsMarkTheBaselineAndDrawTheSecondCoilInMultiplesOfC1) {
  const CaseFile base = read_case_file(example("paper_dual_spring.toml"));
  SweepDefinition def;
  def.axes = {parse_sweep_axis("support.offset=20mm:40mm:3", base),
              parse_sweep_axis("support.extra_stiffness=15840kN/m:31680kN/m:2", base)};
  SweepResults results = SweepResults::empty_for(def);
  for (std::size_t p = 0; p < def.point_count(); ++p) {
    SweepPointResult pt;
    pt.index = p;
    pt.values = def.point_values(p);
    SweepAttractor a;
    a.regime = RegimeClass::Periodic;
    a.multiplicity = 1;
    a.basin_share = 1.0;
    pt.attractors = {a};
    results.points[p] = pt;
  }
  const auto figures = plot::sweep_figures(base.machine, def, results, resolve_sigma(def, results));
  const plot::Panel& map = named(figures, "map_multiplicity").panels.at(0);
  EXPECT_NE(map.y.quantity.find("C₂ / C₁"), std::string::npos) << map.y.quantity;
  ASSERT_TRUE(map.heat_map);
  // 15840 and 31680 kN/m are 3 and 6 times C1 = 5280 kN/m.
  EXPECT_DOUBLE_EQ(map.heat_map->y_centres.front(), 3.0);
  EXPECT_DOUBLE_EQ(map.heat_map->y_centres.back(), 6.0);
  const auto marker = std::find_if(map.series.begin(), map.series.end(), [](const plot::Series& s) {
    return s.label.find("baseline") != std::string::npos;
  });
  ASSERT_NE(marker, map.series.end()) << "no baseline marker";
  EXPECT_DOUBLE_EQ(marker->x.at(0), 0.030);  // the case file's offset, 30 mm
  EXPECT_DOUBLE_EQ(marker->y.at(0), 6.0);    // C2 = 6 C1
}

// Two 16 Hz runs of 20 s (320 periods): drawn whole, each fills its band with one solid block
// and the two overplot. The whole-run panel draws each run's envelope (max and min per bin: at
// most 200 points a line, the upper one at the amplitude); later runs are dashed in both panels,
// as the key shows them.
TEST(CompareFigures, WholeRunIsAnEnvelopeAndDashesMatchTheKey) {
  std::vector<plot::LabelledRun> runs(2);
  for (std::size_t r = 0; r < 2; ++r) {
    runs[r].label = r ? "variable" : "constant";
    TimeSeries& s = runs[r].series;
    for (int i = 0; i <= 64000; ++i) {
      const double t = i * 20.0 / 64000;
      s.t_s.push_back(t);
      s.w1_m.push_back((r ? 1.0e-3 : 2.0e-3) * std::sin(2.0 * std::numbers::pi * 16.0 * t));
    }
  }
  const auto figures = plot::comparison_figures(runs);
  const plot::Figure& w1 = named(figures, "compare_w1");
  const plot::Panel& whole = w1.panels.at(0);
  const plot::Panel& zoom = w1.panels.at(1);
  ASSERT_EQ(whole.series.size(), 4u);  // upper and lower envelope of each run
  for (const plot::Series& s : whole.series) EXPECT_LE(s.x.size(), 200u);
  EXPECT_NEAR(*std::max_element(whole.series[0].y.begin(), whole.series[0].y.end()), 2.0e-3, 1e-6);
  EXPECT_NEAR(*std::min_element(whole.series[1].y.begin(), whole.series[1].y.end()), -2.0e-3, 1e-6);
  EXPECT_FALSE(whole.series[0].dashed);
  EXPECT_TRUE(whole.series[2].dashed && whole.series[3].dashed);
  EXPECT_TRUE(zoom.series.at(1).dashed);
  EXPECT_FALSE(zoom.series.at(1).decimate);
}

}  // namespace
}  // namespace vibroimpact
