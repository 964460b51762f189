// SPDX-License-Identifier: MIT
// The run-cost estimate made before a run (simulation/run_cost.hpp) and the bounds it
// enforces: stiff machines, an excitation too fast for the step limits, unbounded output.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/physics_helpers.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/simulation/run_cost.hpp"
#include "vibroimpact/simulation/simulate.hpp"

using namespace vibroimpact;
using namespace vibroimpact::testing;

// Reference: the modes of the paper machine by hand. Frame on its support: m1 = 15960 kg,
// C = 5.28e6 N/m, H = 127680 N s/m, underdamped (H^2 < 4 m1 C): |s| = sqrt(C / m1) = 18.19 1/s.
// Load on the grid (Kelvin-Voigt k = 2e7 N/m, c = 127680 N s/m) with the reduced mass
// mu = m1 m2 / (m1 + m2) = 3807.3 kg: underdamped, |s| = sqrt(k / mu) = 72.48 1/s, the fastest.
TEST(RunCost, PaperMachineModesByHand) {
  const Case c;  // the paper machine's defaults
  const RunCostEstimate cost = estimate_run_cost(c, SolverOptions{}, 10.0);
  const double mu = 15960.0 * 5000.0 / 20960.0;
  EXPECT_NEAR(cost.fastest.rate_per_s, std::sqrt(2e7 / mu), 1e-9 * std::sqrt(2e7 / mu));
  EXPECT_EQ(cost.fastest.key, "contact.stiffness");
  // Not stiff: the period sets the step (period / 5 at 16 Hz), 800 steps over 10 s.
  EXPECT_NEAR(cost.largest_step_s, 1.0 / 80.0, 1e-15);
  EXPECT_NEAR(cost.estimated_steps, 800.0, 1e-9);
  EXPECT_NO_THROW(check_run_cost(c, SolverOptions{}, 10.0));
}

// Reference: the stability limit of Dormand-Prince 5(4) on an overdamped mode, measured. A
// contact damping of 1e9 N s/m on a 10 kg load has a real root c / m = 1e8 1/s: the explicit
// method needs about duration * 1e8 / 3.3 steps whatever the tolerance. The estimate must be
// within a factor 3 of the steps the run really takes.
TEST(RunCost, EstimateMatchesTheStepsOfAStiffRun) {
  Case c = quiet_machine_case(9.81);
  c.contact = KelvinVoigtContact{1e6, 1e9};
  c.load_mass = ConstantMass{10.0};
  c.duration_s = 2e-3;
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  SimulateOptions so;
  so.output.timeseries = false;
  const RunCostEstimate cost = estimate_run_cost(c, so.solver, c.duration_s);
  const SimulationResult r = simulate(c, so);
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
  const double taken = static_cast<double>(r.stats.steps + r.stats.rejected_steps);
  std::printf("[ measured ] stiff contact: estimated %.3g steps, taken %.3g\n", cost.estimated_steps, taken);
  EXPECT_EQ(cost.fastest.key, "contact.damping");
  EXPECT_GT(taken, cost.estimated_steps / 3.0);
  EXPECT_LT(taken, cost.estimated_steps * 3.0);
}

TEST(RunCost, StiffMachineBeyondTheStepBudgetIsRefusedNamingTheKey) {
  Case c;
  c.frame_mass_kg = 1.6e-4;  // with H = 127680 N s/m: a rate of 8e8 1/s
  c.duration_s = 10.0;
  VIBROIMPACT_EXPECT_THROW_WITH(simulate(c), InvalidCase, "support.damping: the fastest mode");
  c = Case{};
  c.contact = KelvinVoigtContact{2e7, 1e15};
  VIBROIMPACT_EXPECT_THROW_WITH(simulate(c), InvalidCase, "more than solver.max_steps = 200000000");
}

TEST(RunCost, ExcitationTooFastForTheStepLimitsIsRefused) {
  Case c;
  c.excitation.frequency_hz = 1e300;
  VIBROIMPACT_EXPECT_THROW_WITH(simulate(c), InvalidCase,
                                "excitation.frequency: gives a largest step of 2e-301 s (period / 5), below "
                                "solver.min_step");
}

TEST(RunCost, UnboundedTimeSeriesIsRefused) {
  Case c;
  SimulateOptions so;
  so.output.sample_rate_hz = 5e17;
  VIBROIMPACT_EXPECT_THROW_WITH(simulate(c, so), InvalidCase, "output.sample_rate: 5e+17 Hz over 10 s asks for");
}

TEST(RunCost, Rk4StepBeyondStabilityIsRefused) {
  Case c;
  c.contact = KelvinVoigtContact{2e12, 0.0};  // sqrt(k / mu) = 2.3e4 1/s
  SolverOptions s;
  s.method = IntegrationMethod::RungeKutta4;
  s.rk4_step_s = 1e-3;
  VIBROIMPACT_EXPECT_THROW_WITH(check_run_cost(c, s, 1.0), InvalidCase, "solver.rk4_step: RK4's step");
}
