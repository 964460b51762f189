// SPDX-License-Identifier: MIT
// A Case is the machine only: how it is run (solver, output) comes with the run call's
// options, and a case file carries those settings beside the machine (CaseFile).
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "support/test_helpers.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/model/run_settings.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

Case short_paper_run() {
  Case c;  // the paper's machine
  c.duration_s = 0.5;
  return c;
}

TEST(RunSettings, TheSameCaseRunsWithTheSolverOfTheOptions) {
  const Case c = short_paper_run();
  SimulateOptions loose, tight;
  loose.solver.relative_tolerance = 1e-5;
  loose.solver.absolute_tolerance_m = 1e-7;
  tight.solver.relative_tolerance = 1e-10;
  tight.solver.absolute_tolerance_m = 1e-12;
  const SimulationResult a = simulate(c, loose);
  const SimulationResult b = simulate(c, tight);
  ASSERT_EQ(a.status, RunStatus::Finished) << a.status_message;
  ASSERT_EQ(b.status, RunStatus::Finished) << b.status_message;
  EXPECT_LT(a.stats.steps, b.stats.steps);
  // And again with the loose settings: the case holds no state of its own.
  EXPECT_EQ(simulate(c, loose).stats.steps, a.stats.steps);
}

TEST(RunSettings, TheOutputOfTheOptionsDecidesTheTimeSeries) {
  const Case c = short_paper_run();
  SimulateOptions none, at_200_hz;
  none.output.timeseries = false;
  at_200_hz.output.sample_rate_hz = 200.0;
  EXPECT_EQ(simulate(c, none).series.size(), 0u);
  // Rows at t = 0, 1/200, ..., 0.5 s.
  EXPECT_EQ(simulate(c, at_200_hz).series.size(), 101u);
}

TEST(RunSettings, ValidationNamesTheCaseFileKey) {
  SolverOptions s;
  s.relative_tolerance = 2.0;
  VIBROIMPACT_EXPECT_THROW_WITH(validate(s), InvalidCase, "solver.rtol: must be below 1");
  s = {};
  s.max_steps = 0;
  VIBROIMPACT_EXPECT_THROW_WITH(validate(s), InvalidCase, "solver.max_steps");
  OutputOptions o;
  o.sample_rate_hz = -1.0;
  VIBROIMPACT_EXPECT_THROW_WITH(validate(o), InvalidCase, "output.sample_rate: must not be negative");
  // simulate() checks the settings it is given.
  SimulateOptions bad;
  bad.solver.absolute_tolerance_m = 0.0;
  VIBROIMPACT_EXPECT_THROW_WITH(simulate(short_paper_run(), bad), InvalidCase, "solver.atol");
}

// Reference: the names of docs/case-file-schema.md; each method is written under its name
// and read back as itself.
TEST(RunSettings, EveryMethodNameRoundTripsThroughTheCaseFile) {
  const std::pair<IntegrationMethod, const char*> methods[] = {{IntegrationMethod::DormandPrince54, "dopri5"},
                                                               {IntegrationMethod::RungeKutta4, "rk4"},
                                                               {IntegrationMethod::Rosenbrock, "rosenbrock"},
                                                               {IntegrationMethod::Auto, "auto"},
                                                               {IntegrationMethod::DormandPrince853, "dop853"},
                                                               {IntegrationMethod::ExactFlight, "exact_flight"}};
  for (const auto& [method, name] : methods) {
    CaseFile f;
    f.machine.name = "methods";
    f.solver.method = method;
    const std::string text = case_to_toml(f);
    EXPECT_NE(text.find(std::string("method = \"") + name + "\""), std::string::npos) << text;
    EXPECT_EQ(parse_case_toml(text, "methods.toml").solver.method, method) << name;
  }
}

TEST(RunSettings, CaseFileRoundTripsItsSolverAndOutputTablesBitForBit) {
  CaseFile f;
  f.machine.name = "settings";
  f.solver.method = IntegrationMethod::RungeKutta4;
  f.solver.relative_tolerance = 1.0 / 3.0 * 1e-6;
  f.solver.absolute_tolerance_m = 0.1 + 0.2;
  f.solver.max_step_s = 1.0 / 97.0;
  f.solver.rk4_step_s = 1.0 / 7001.0;
  f.solver.min_step_s = 3e-15;
  f.solver.max_steps = 987654321;
  f.solver.guard_samples_per_step = 7;
  f.solver.divergence_bound_m = 2.5;
  f.output.sample_rate_hz = 1000.0 / 3.0;
  f.output.timeseries = false;
  const std::string text = case_to_toml(f);
  EXPECT_NE(text.find("\n[solver]\nmethod = \"rk4\""), std::string::npos) << text;
  EXPECT_NE(text.find("\n[output]\n"), std::string::npos) << text;
  const CaseFile back = parse_case_toml(text, "settings.toml");
  EXPECT_EQ(back.solver.method, f.solver.method);
  EXPECT_EQ(back.solver.relative_tolerance, f.solver.relative_tolerance);
  EXPECT_EQ(back.solver.absolute_tolerance_m, f.solver.absolute_tolerance_m);
  EXPECT_EQ(back.solver.max_step_s, f.solver.max_step_s);
  EXPECT_EQ(back.solver.rk4_step_s, f.solver.rk4_step_s);
  EXPECT_EQ(back.solver.min_step_s, f.solver.min_step_s);
  EXPECT_EQ(back.solver.max_steps, f.solver.max_steps);
  EXPECT_EQ(back.solver.guard_samples_per_step, f.solver.guard_samples_per_step);
  EXPECT_EQ(back.solver.divergence_bound_m, f.solver.divergence_bound_m);
  EXPECT_EQ(back.output.sample_rate_hz, f.output.sample_rate_hz);
  EXPECT_EQ(back.output.timeseries, f.output.timeseries);
  EXPECT_EQ(case_to_toml(back), text);
}

TEST(RunSettings, ACaseFileWithoutSettingsTablesGetsTheDefaults) {
  CaseFile f;
  f.solver.relative_tolerance = 1e-6;
  f.output.timeseries = false;
  std::string text = case_to_toml(f);
  text = text.substr(0, text.find("\n[solver]\n")) + "\n";  // the tables come last
  const CaseFile back = parse_case_toml(text, "machine.toml");
  EXPECT_EQ(back.solver.relative_tolerance, SolverOptions{}.relative_tolerance);
  EXPECT_EQ(back.output.timeseries, OutputOptions{}.timeseries);
  EXPECT_EQ(back.machine.name, f.machine.name);
}

}  // namespace
}  // namespace vibroimpact
