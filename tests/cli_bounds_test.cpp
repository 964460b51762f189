// SPDX-License-Identifier: MIT
// Runs that would not end, allocations sized by an option, and inputs that are not what they
// seem, through the command line: each must end at once with a clear error (exit 2).
#include <gtest/gtest.h>

#include <string>

#include "support/cli_runner.hpp"
#include "support/test_helpers.hpp"

namespace vibroimpact {
namespace {

using testing::CliRun;
using testing::quoted;
using testing::run_cli;
using testing::TempDir;

void expect_clean_failure(const CliRun& r, const std::string& fragment) {
  EXPECT_FALSE(r.signalled) << r.err;
  EXPECT_EQ(r.exit_code, 2) << r.err;
  // The error is a line of its own (plausibility warnings on the same input may come first).
  EXPECT_TRUE(r.err.rfind("vibroimpact: error: ", 0) == 0 || r.err.find("\nvibroimpact: error: ") != std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << "'" << fragment << "' not in: " << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
}

std::string example(const char* name) { return quoted(std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/" + name); }

TEST(CliBounds, SimulateRefusesRunsWithoutABound) {
  TempDir dir;
  const std::string simulate = "simulate " + example("paper_constant_mass.toml") + " --quiet --no-plots -o run ";
  expect_clean_failure(run_cli(dir, simulate + "--set excitation.frequency=1e300"),
                       "excitation.frequency: gives a largest step of 2e-301 s (period / 5), below solver.min_step");
  expect_clean_failure(run_cli(dir, simulate + "--set 'output.sample_rate=5e17 Hz'"),
                       "output.sample_rate: 5e+17 Hz over 10 s asks for 5e+18 time-series rows");
  expect_clean_failure(run_cli(dir, simulate + "--set 'support.damping=1.3e13 N*s/m'"),
                       "support.damping: the fastest mode");
}

TEST(CliBounds, RegimeRefusesBudgetsBeyondTheirDomain) {
  TempDir dir;
  const std::string regime = "regime " + example("paper_constant_mass.toml") + " --quiet --no-plots -o r --starts 1 ";
  expect_clean_failure(run_cli(dir, regime + "--max-transient 2000000000"),
                       "--max-transient: must be in 1..10000000, got 2000000000");
  expect_clean_failure(run_cli(dir, regime + "--max-transient 99999999999"),
                       "--max-transient: must be a whole number in");
  expect_clean_failure(run_cli(dir, regime + "--analysis-periods 1000000000"),
                       "--analysis-periods: must be in 1..1000000");
  expect_clean_failure(run_cli(dir, regime + "--seed -1"), "--seed: must be a whole number in 0..");
  expect_clean_failure(run_cli(dir, regime + "--tolerance -1"), "--tolerance: must be positive, got -1");
  expect_clean_failure(run_cli(dir, regime + "--min-transient -1"), "--min-transient: must be in 0..10000000, got -1");
}

// A step budget that ends every start before its regime is found: the command has no answer,
// says which bound ended the starts, and exits 1 (it reported "finished" with exit 0 before,
// the table's only row a "failed" attractor). 2000 steps end each start at about t = 4.3 s, 68
// periods into a transient that settles later.
TEST(CliBounds, RegimeWhoseEveryStartHitsTheStepBudgetExitsOne) {
  TempDir dir;
  const CliRun r = run_cli(dir, "regime " + example("paper_dual_spring.toml") +
                                    " --quiet --no-plots -o r --starts 2 --set solver.max_steps=2000");
  EXPECT_FALSE(r.signalled) << r.err;
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("2 of 2 starts ended before their regime was found (max_steps_exceeded: solver.max_steps"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("no start found a regime"), std::string::npos) << r.err;
}

TEST(CliBounds, ThreadCountIsAWholeNumberForEveryCommand) {
  TempDir dir;
  const std::string c = example("paper_dual_spring.toml");
  for (const std::string& command :
       {"regime " + c + " --starts 1", "sweep " + c + " --vary support.offset=20mm:30mm:2",
        "basins " + c + " --plane delta,delta_v --grid 2x2"}) {
    expect_clean_failure(run_cli(dir, command + " --quiet --no-plots -o t --threads -1"),
                         "--threads: takes a thread count: 0 (all cores) or a positive whole number, not '-1'");
    expect_clean_failure(run_cli(dir, command + " --quiet --no-plots -o t --threads 2x"), "not '2x'");
  }
}

TEST(CliBounds, DirectoryAsInputFileSaysSo) {
  TempDir dir;
  dir.write("folder/keep.txt", "");
  expect_clean_failure(run_cli(dir, "simulate folder --quiet --no-plots -o run"),
                       "folder: cannot open the case file: it is a directory");
  expect_clean_failure(run_cli(dir, "simulate missing.toml --quiet --no-plots -o run"),
                       "missing.toml: cannot open the case file: No such file or directory");
}

}  // namespace
}  // namespace vibroimpact
