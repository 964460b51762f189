// SPDX-License-Identifier: MIT
// Capture by a known quasi-periodic or chaotic attractor (RegimeOptions::capture_irregular,
// studies' search.irregular_capture), checked on the dual-spring machine of the paper at two
// points of the 16 x 16 map of README's issue 14 row (200 + 24 periods, rtol 1e-7). The
// independent reference is the same start run without capture to its own classification
// (the analysis of before): a start captured must be one whose full run the merge test
// (same_attractor) puts on that attractor; a start whose full run ends on a coexisting
// periodic orbit must not be captured.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <string>
#include <vector>

#include "support/sweep_thread_counts.hpp"
#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/output/study_output.hpp"

namespace vibroimpact {
namespace {

CaseFile point_of_map(const std::string& offset, const std::string& stiffness) {
  const CaseFile base = read_case_file(std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml");
  SweepDefinition def;
  def.axes.push_back(parse_sweep_axis("support.offset=" + offset, base));
  def.axes.push_back(parse_sweep_axis("support.extra_stiffness=" + stiffness, base));
  CaseFile c = point_case(base, def, 0);
  c.solver.relative_tolerance = 1e-7;
  c.solver.absolute_tolerance_m = 1e-9;
  return c;
}

/// The settings of the map row: 200 + 24 periods, the 0-1 test on the transient's second half.
RegimeOptions map_regime(const CaseFile& c) {
  RegimeOptions o;
  o.solver = c.solver;
  o.solver.relative_tolerance = 1e-7;
  o.solver.absolute_tolerance_m = 1e-9;
  o.max_transient_periods = 200;
  o.analysis_periods = 24;
  o.chaos_test_periods = 0;
  o.record_portrait = false;
  return o;
}

std::vector<MachineState> map_starts(const CaseFile& c, int random) {
  InitialConditionSet s;
  s.random_starts = random;
  return initial_states(c.machine, s);
}

bool irregular(const RegimeReport& r) {
  return r.regime == RegimeClass::Chaotic || r.regime == RegimeClass::QuasiPeriodic;
}

// Offset 25 mm, C2 = 86 944 kN/m (point 131 of the map): every start is irregular; the
// runs without capture, sampled for 200 periods after the transient, are the reference.
// Starts 1, 2 and 5 end on the chaotic set of start 0 (K > 0.99, the 200-period windows
// overlap), starts 3 and 4 on a coexisting torus (K < 0.2, Fmax 6 % lower). Starts 1 and 5
// are captured, early, and each captured start's full run is on the set; start 2 is not
// captured (its second window leaves the cloud), which costs time, not an attractor. The
// torus starts are not captured, so the torus is still found. (With the excitation's sine
// taken by std::sin before, start 3 stayed on the chaotic set for more than the 120 periods
// the capture watches and was taken for it: the limit of the method, docs/regimes-and-
// sweeps.md section 9. Which start is captured depends on rounding; what is checked here
// does not.)
TEST(IrregularCapture, StartOnAKnownChaoticSetIsCapturedAndItsFullRunAgrees) {
  const CaseFile c = point_of_map("25mm", "86944kN/m");
  const RegimeOptions plain = map_regime(c);
  RegimeOptions long_window = plain;
  long_window.analysis_periods = 200;
  RegimeOptions capture = plain;
  capture.capture_irregular = true;
  const std::vector<MachineState> starts = map_starts(c, 4);
  const RegimeReport first = analyse_regime(c.machine, starts[0], plain);
  ASSERT_EQ(first.regime, RegimeClass::Chaotic) << first.method;
  const RegimeReport first_long = analyse_regime(c.machine, starts[0], long_window);
  const double omega = 2.0 * std::numbers::pi * c.machine.excitation.frequency_hz;
  std::vector<int> captured;
  for (std::size_t i = 1; i < starts.size(); ++i) {
    const RegimeReport full = analyse_regime(c.machine, starts[i], long_window);
    const bool on_the_set = full.regime == RegimeClass::Chaotic && clouds_overlap(first_long.stroboscope, full.stroboscope, omega);
    if (i == 1 || i == 5) {
      EXPECT_TRUE(on_the_set) << "start " << i << ": " << full.method;
    }
    if (i == 3 || i == 4) {
      EXPECT_EQ(full.regime, RegimeClass::QuasiPeriodic) << "start " << i << ": " << full.method;
    }
    const RegimeReport r = analyse_regime(c.machine, starts[i], capture, {first});
    // Without the option no start is captured by a cloud (the old behaviour).
    EXPECT_LT(analyse_regime(c.machine, starts[i], plain, {first}).captured_by, 0);
    if (r.captured_by < 0) continue;
    captured.push_back(static_cast<int>(i));
    EXPECT_TRUE(on_the_set) << "start " << i << " captured, but its full run is " << to_string(full.regime);
    EXPECT_EQ(r.captured_by, 0);
    EXPECT_EQ(r.method, "capture by a known attractor");
    EXPECT_EQ(r.regime, RegimeClass::Chaotic);
    EXPECT_LE(r.transient_periods, 125) << r.detail;  // half the budget, in whole windows
  }
  EXPECT_EQ(captured, (std::vector<int>{1, 5}));
}

// Offset 31.67 mm, C2 = 148 192 kN/m (point 231 of the map): a chaotic attractor coexists
// with a slowly converging k = 3 orbit whose starts wander near the chaotic set first. Every
// start whose full run ends on the k = 3 orbit must end there with the capture on too: the
// two attractors are not merged.
TEST(IrregularCapture, CoexistingThirdSubharmonicIsNotTakenForTheChaoticSet) {
  const CaseFile c = point_of_map("31.666666666666668mm", "148192kN/m");
  RegimeOptions plain = map_regime(c);
  RegimeOptions capture = plain;
  capture.capture_irregular = true;
  const std::vector<MachineState> starts = map_starts(c, 6);
  std::vector<RegimeReport> full;
  for (const MachineState& s : starts) full.push_back(analyse_regime(c.machine, s, plain));
  const auto chaotic = std::find_if(full.begin(), full.end(), irregular);
  ASSERT_NE(chaotic, full.end());
  int periodic = 0;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    if (full[i].regime != RegimeClass::Periodic) continue;
    ++periodic;
    const RegimeReport r = analyse_regime(c.machine, starts[i], capture, {*chaotic});
    EXPECT_LT(r.captured_by, 0) << "start " << i << ": " << r.detail;
    EXPECT_EQ(r.regime, RegimeClass::Periodic) << "start " << i;
    EXPECT_EQ(r.multiplicity, full[i].multiplicity) << "start " << i;
  }
  EXPECT_GE(periodic, 1);
}

// Reference: the passes of sweep.hpp (as SweepDeterminism.NeighbourSeededMapSameForOneTwoAndThreeThreads)
// on a 3 x 3 map around the two points above, irregular capture on (the default): the same
// sweep.csv for 1, 2 and 3 threads.
TEST(IrregularCapture, MapWithCaptureSameForOneTwoAndThreeThreads) {
  CaseFile c = read_case_file(std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml");
  c.solver.relative_tolerance = 1e-7;  // the map row's solver (compute_sweep_point takes the case's)
  c.solver.absolute_tolerance_m = 1e-9;
  SweepDefinition def;
  def.axes.push_back(parse_sweep_axis("support.offset=25mm:31.666666666666668mm:3", c));
  def.axes.push_back(parse_sweep_axis("support.extra_stiffness=86944kN/m:148192kN/m:3", c));
  def.search.regime = map_regime(c);
  def.search.starts.random_starts = 2;
  def.search.irregular_capture = true;  // opt-in (--irregular-capture)
  const SweepResults first = testing::expect_same_sweep_for_one_two_and_three_threads(c, def);
  EXPECT_NE(sweep_csv(def, first).find(",chaotic,"), std::string::npos);
}

}  // namespace
}  // namespace vibroimpact
