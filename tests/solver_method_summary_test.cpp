// SPDX-License-Identifier: MIT
// `simulate` says which integration method it used: summary.json's solver.method, and with
// solver.method = "auto" the choice and its reason (simulation/run_cost.hpp). The paper's
// machine stays on dopri5; the same machine with a support damping of 1.3e13 N s/m is stiff
// and gets rosenbrock. Reference for the fastest mode's rate: the heavily overdamped frame,
// m1 s^2 + c s + k = 0 with c^2 >> 4 m1 k, has its fast root at s = -c / m1 (to k / c).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli_runner.hpp"

namespace vibroimpact {
namespace {

using testing::read_text_file;
using testing::run_cli;
using testing::TempDir;

const std::string kExample = std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_constant_mass.toml";

/// The example with solver.method = `method` and a short duration.
std::string case_with_method(const std::string& method) {
  std::string text = read_text_file(kExample);
  text.replace(text.find("duration = \"10 s\""), 17, "duration = \"0.2 s\"");
  return text + "\n[solver]\nmethod = \"" + method + "\"\n";
}

nlohmann::json summary_of(const TempDir& dir, const std::string& case_text, const std::string& flags) {
  dir.write("case.toml", case_text);
  const auto r = run_cli(dir, "simulate case.toml -o out --quiet " + flags);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(read_text_file(dir.path() / "out" / "summary.json"));
}

TEST(SolverMethodSummary, AutoSaysWhatItChoseAndWhy) {
  TempDir dir;
  const nlohmann::json plain = summary_of(dir, case_with_method("auto"), "--no-plots")["solver"];
  EXPECT_EQ(plain["method"], "dopri5");
  EXPECT_EQ(plain["method_requested"], "auto");
  const std::string reason = plain["method_choice"]["reason"];
  EXPECT_EQ(reason.rfind("dopri5: the fastest mode (", 0), 0u) << reason;
  EXPECT_NE(reason.find("not more than 1e+06"), std::string::npos) << reason;

  // The stiff mutant: support damping 1.3e13 N s/m on the 15960 kg frame.
  const nlohmann::json stiff =
      summary_of(dir, case_with_method("auto"), "--no-plots --set support.damping=1.3e13")["solver"];
  EXPECT_EQ(stiff["method"], "rosenbrock");
  const nlohmann::json& choice = stiff["method_choice"];
  EXPECT_EQ(choice["fastest_mode_key"], "support.damping");
  EXPECT_NEAR(choice["fastest_mode_rate_per_s"].get<double>(), 1.3e13 / 15960.0, 1e-6 * 1.3e13 / 15960.0);
  const std::string stiff_reason = choice["reason"];
  EXPECT_EQ(stiff_reason.rfind("rosenbrock: the fastest mode (the frame on its support", 0), 0u) << stiff_reason;

  // A method given by name is reported as such, with no choice to explain.
  const nlohmann::json given = summary_of(dir, case_with_method("dopri5"), "--no-plots")["solver"];
  EXPECT_EQ(given["method"], "dopri5");
  EXPECT_EQ(given["method_requested"], "dopri5");
  EXPECT_FALSE(given.contains("method_choice"));
}

TEST(SolverMethodSummary, TheReportHasTheSameSentence) {
  TempDir dir;
  const nlohmann::json summary = summary_of(dir, case_with_method("auto"), "");
  const std::string report = read_text_file(dir.path() / "out" / "report.html");
  EXPECT_NE(report.find("solver method"), std::string::npos);
  EXPECT_NE(report.find("solver.method = auto chose dopri5: the fastest mode"), std::string::npos);
  EXPECT_EQ(summary["solver"]["method"], "dopri5");
}

}  // namespace
}  // namespace vibroimpact
