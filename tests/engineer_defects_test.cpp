// SPDX-License-Identifier: MIT
// Defects an engineer met (issue "what an engineer reads"), each with the test that failed
// before its fix: frozen mass on a constant mass, duplicate attractors under a drifting mass,
// hysteresis between two attractors of one k, mixed units in a --vary range, simulate --strict.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/cli_runner.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/formats/sweep_axis.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

using testing::CliRun;
using testing::run_cli;
using testing::TempDir;

std::string example(const char* name) { return std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/" + name; }

TEST(FrozenMass, RefusedOnAConstantMass) {
  const Case c = read_case_file(example("paper_constant_mass.toml")).machine;
  RegimeOptions o;
  o.frozen_mass_kg = 3000.0;
  try {
    (void)analyse_regime(c, initial_state(c), o);
    FAIL() << "a frozen mass on a constant-mass case was ignored (and recorded as used)";
  } catch (const InvalidOption& e) {
    EXPECT_EQ(e.key(), "regime.frozen_mass");
    EXPECT_NE(std::string(e.what()).find("load.initial_mass"), std::string::npos) << e.what();
  }
}

TEST(FrozenMass, CommandLineNamesTheFlag) {
  TempDir dir;
  const CliRun r = run_cli(dir, "regime " + testing::quoted(example("paper_constant_mass.toml")) +
                                    " --frozen-mass '3000 kg' --no-plots -q -o out");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--frozen-mass"), std::string::npos) << r.err;
}

// Reference: a linear mass loss over 120 s drifts slowly; every start reaches the same k = 1
// regime (Fmax 116.3-116.5 kN, within 0.2 %): one attractor, not one per start.
TEST(DriftingMass, EqualAttractorsAreMerged) {
  const Case c = read_case_file(example("paper_linear_mass.toml")).machine;
  AttractorSearchOptions o;
  o.regime.mass_handling = MassHandling::DriftCompensated;
  o.starts.random_starts = 2;
  const AttractorSearch s = find_attractors(c, o);
  ASSERT_EQ(s.attractors.size(), 1u) << "drifting-mass starts of one k = 1 regime listed apart";
  EXPECT_EQ(s.attractors[0].report.multiplicity, 1);
  EXPECT_DOUBLE_EQ(s.attractors[0].basin_share, 1.0);
}

TEST(DriftingMass, DifferentLoadsStayApart) {
  RegimeReport a;
  a.regime = RegimeClass::Periodic;
  a.multiplicity = 3;
  a.mass_drifts = true;
  a.max_impact_force_n = 140.8e3;
  a.frame_amplitude_m = 3.3e-3;
  a.stroboscope = {{0.03, 0.1, 0.031, 0.1}, {0.031, 0.2, 0.032, 0.2}, {0.029, 0.0, 0.03, 0.0}};
  RegimeReport b = a;
  b.stroboscope[0].w1 += 1e-3;  // another mass, other points
  EXPECT_TRUE(same_attractor(a, b, 1e-3));
  b.max_impact_force_n = 125.7e3;
  EXPECT_FALSE(same_attractor(a, b, 1e-3));
}

BifurcationStep step(std::size_t i, int k, double fmax) {
  BifurcationStep s;
  s.value_index = i;
  s.value = 14.0 + static_cast<double>(i);
  s.regime = RegimeClass::Periodic;
  s.multiplicity = k;
  s.max_impact_force_n = fmax;
  return s;
}

// Two k = 3 attractors (140.8 and 125.7 kN at 16 Hz) on the two branches are a hysteresis.
TEST(BifurcationBranches, DifferInForceAtOneK) {
  const std::vector<BifurcationStep> up = {step(0, 1, 117.6e3), step(1, 3, 140.8e3), step(2, 3, 150e3)};
  const std::vector<BifurcationStep> down = {step(2, 3, 150.5e3), step(1, 3, 125.7e3), step(0, 1, 117.6e3)};
  const auto d = branch_differences(up, down);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].value_index, 1u);
  EXPECT_FALSE(d[0].differs_in_regime);
  EXPECT_EQ(d[0].up, "k = 3, Fmax 140.8 kN");
  EXPECT_EQ(d[0].down, "k = 3, Fmax 125.7 kN");
  const auto k = branch_differences({step(0, 1, 1e5)}, {step(0, 3, 1e5)});
  ASSERT_EQ(k.size(), 1u);
  EXPECT_TRUE(k[0].differs_in_regime);
}

TEST(VaryRange, MixedUnitsAreRefused) {
  const CaseFile c = read_case_file(example("paper_dual_spring.toml"));
  EXPECT_THROW(parse_sweep_axis("support.offset=20mm:45:6", c), InputError);
  EXPECT_THROW(parse_sweep_axis("support.offset=0.02:45mm:6", c), InputError);
  EXPECT_NO_THROW(parse_sweep_axis("support.offset=0.02:0.045:6", c));
  EXPECT_NO_THROW(parse_sweep_axis("support.offset=20mm:4.5cm:6", c));
}

TEST(SimulateCommand, StrictTurnsAPlausibilityWarningIntoExit1) {
  TempDir dir;
  const std::string cmd = "simulate " + testing::quoted(example("paper_dual_spring.toml")) +
                          " --set duration=1 --set support.offset=33 --no-plots -q -o run";
  const CliRun lenient = run_cli(dir, cmd);
  EXPECT_EQ(lenient.exit_code, 0) << lenient.err;
  EXPECT_NE(lenient.err.find("key 'support.offset'"), std::string::npos) << lenient.err;
  EXPECT_NE(lenient.err.find("\"33 mm\""), std::string::npos) << lenient.err;
  const auto summary = nlohmann::json::parse(testing::read_text_file(dir.path() / "run" / "summary.json"));
  EXPECT_FALSE(summary.at("warnings").empty());
  EXPECT_TRUE(summary.at("steady_state").at("available").get<bool>());
  EXPECT_EQ(run_cli(dir, cmd + " --strict").exit_code, 1);
}

}  // namespace
}  // namespace vibroimpact
