// SPDX-License-Identifier: MIT
// Runs the built `vibroimpact` binary (VIBROIMPACT_CLI) on bad input: it must exit non-zero
// with a message naming the file, line and key, and never crash (no signal, no
// std::terminate text, no stack trace).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/cli_runner.hpp"
#include "support/test_helpers.hpp"

namespace vibroimpact {
namespace {

using testing::CliRun;
using testing::quoted;
using testing::read_text_file;
using testing::run_cli;
using testing::TempDir;

constexpr const char* kGood = R"(name = "cli test"
duration = "0.5 s"
[frame]
mass = "15960 kg"
[load]
law = "constant"
initial_mass = "5000 kg"
[support]
stiffness = "5280 kN/m"
damping = "127680 N*s/m"
[contact]
law = "kelvin_voigt"
stiffness = "2e7 N/m"
damping = "127680 N*s/m"
[excitation]
kind = "force"
amplitude = "293 kN"
frequency = "16 Hz"
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

void expect_clean_failure(const CliRun& r, const std::string& fragment) {
  EXPECT_FALSE(r.signalled) << r.err;
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("vibroimpact: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << "'" << fragment << "' not in: " << r.err;
  EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
}

// Writes the case text to case.toml and runs `simulate` on it.
CliRun simulate_text(const TempDir& dir, const std::string& text, const std::string& extra = "") {
  dir.write("case.toml", text);
  return run_cli(dir, "simulate case.toml --quiet --no-plots -o run " + extra);
}

TEST(CliBadInput, UnknownKeyNamesLineAndSuggestion) {
  TempDir dir;
  expect_clean_failure(simulate_text(dir, replace(kGood, "mass = \"15960 kg\"", "mas = \"15960 kg\"")),
                       "case.toml:4: key 'frame.mas': unknown key (did you mean 'frame.mass'?)");
}

TEST(CliBadInput, WrongType) {
  TempDir dir;
  expect_clean_failure(simulate_text(dir, replace(kGood, "frequency = \"16 Hz\"", "frequency = [16]")),
                       "case.toml:18: key 'excitation.frequency': expected a number");
}

TEST(CliBadInput, MissingRequiredValue) {
  TempDir dir;
  expect_clean_failure(simulate_text(dir, replace(kGood, "amplitude = \"293 kN\"\n", "")),
                       "case.toml:15: key 'excitation.amplitude': missing required value");
}

TEST(CliBadInput, NegativeMass) {
  TempDir dir;
  expect_clean_failure(simulate_text(dir, replace(kGood, "initial_mass = \"5000 kg\"", "initial_mass = -5000")),
                       "case.toml:7: key 'load.initial_mass': must be positive");
}

TEST(CliBadInput, ZeroFrequency) {
  TempDir dir;
  expect_clean_failure(simulate_text(dir, replace(kGood, "frequency = \"16 Hz\"", "frequency = \"0 Hz\"")),
                       "case.toml:18: key 'excitation.frequency': must be positive");
}

TEST(CliBadInput, NaN) {
  TempDir dir;
  expect_clean_failure(simulate_text(dir, replace(kGood, "stiffness = \"5280 kN/m\"", "stiffness = nan")),
                       "case.toml:9: key 'support.stiffness': must be a finite number");
}

TEST(CliBadInput, FinalMassAboveInitialMass) {
  TempDir dir;
  expect_clean_failure(
      simulate_text(dir, replace(kGood, "law = \"constant\"", "law = \"linear\"\nfinal_mass = 9000\nduration = 60")),
      "case.toml:7: key 'load.final_mass': final mass 9000 kg is above the initial mass 5000 kg");
}

TEST(CliBadInput, UnitOfWrongDimension) {
  TempDir dir;
  expect_clean_failure(simulate_text(dir, replace(kGood, "frequency = \"16 Hz\"", "frequency = \"16 mm\"")),
                       "case.toml:18: key 'excitation.frequency': \"16 mm\" has dimension length, expected frequency");
}

TEST(CliBadInput, TomlSyntaxError) {
  TempDir dir;
  expect_clean_failure(simulate_text(dir, replace(kGood, "[contact]", "[contact")), "case.toml:11: TOML syntax error");
}

TEST(CliBadInput, MissingCaseFile) {
  TempDir dir;
  expect_clean_failure(run_cli(dir, "simulate nowhere.toml --no-plots"), "nowhere.toml: cannot open the case file");
}

TEST(CliBadInput, BadOverride) {
  TempDir dir;
  expect_clean_failure(simulate_text(dir, kGood, "--set contact.stifness=1e7"),
                       "--set 'contact.stifness=1e7': key 'contact.stifness': unknown numeric key (did you mean "
                       "'contact.stiffness'?)");
  expect_clean_failure(simulate_text(dir, kGood, "--set 'frame.mass=-3 t'"),
                       "--set 'frame.mass=-3 t': key 'frame.mass': must be positive");
}

TEST(CliBadInput, BadMassTableCsv) {
  TempDir dir;
  dir.write("mass.csv", "t,m2\n0,5000\n1,4000\n0.5,3000\n");
  expect_clean_failure(simulate_text(dir, replace(kGood, "law = \"constant\"\ninitial_mass = \"5000 kg\"",
                                                  "law = \"table\"\ntable = \"mass.csv\"")),
                       "case.toml:7: key 'load.table': ");
  const CliRun r = run_cli(dir, "simulate case.toml --no-plots -o run");
  EXPECT_NE(r.err.find("mass.csv:4:1: column 't'"), std::string::npos) << r.err;
}

TEST(CliBadInput, UsageErrorsExitNonZeroWithoutCrashing) {
  TempDir dir;
  for (const char* args : {"", "frobnicate", "simulate", "simulate case.toml --bogus"}) {
    SCOPED_TRACE(args);
    dir.write("case.toml", kGood);
    const CliRun r = run_cli(dir, args);
    EXPECT_FALSE(r.signalled);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
  }
}

TEST(CliSimulate, GoodCaseWritesTheRunFolder) {
  TempDir dir;
  const CliRun r = simulate_text(dir, kGood, "--set excitation.frequency=15 --set 'support.damping=100 kN*s/m'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("status"), std::string::npos) << r.out;
  for (const char* file : {"timeseries.csv", "impacts.csv", "summary.json", "case.toml"})
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "run" / file)) << file;
  const std::string echo = read_text_file(dir.path() / "run" / "case.toml");
  EXPECT_NE(echo.find("frequency = 15"), std::string::npos) << echo;
  EXPECT_NE(echo.find("damping = 100000"), std::string::npos) << echo;
  EXPECT_EQ(read_text_file(dir.path() / "run" / "timeseries.csv").rfind("t_s,w1_m,w2_m,v1_mps,v2_mps,m2_kg,", 0), 0u);
}

// The one output-location rule: out/<case file stem>/<command>.
TEST(CliSimulate, DefaultOutputFolderIsOutCaseStemCommand) {
  TempDir dir;
  dir.write("my_case.toml", kGood);
  const CliRun r = run_cli(dir, "simulate my_case.toml --quiet --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / "my_case" / "simulate" / "summary.json"));
}

TEST(CliSimulate, RunThatDoesNotFinishExitsOne) {
  TempDir dir;
  // A divergence bound below the static deflection ends the run as "diverged".
  const CliRun r = simulate_text(dir, kGood, "--set 'solver.divergence_bound=1 um'");
  EXPECT_FALSE(r.signalled);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "run" / "summary.json"));
}

// A run that ends before its steady window has no samples of it: every sampled measure says
// "unknown" instead of a number (the accelerations printed "nan m/s^2 = nan g").
TEST(CliSimulate, EarlyEndPrintsUnknownForTheWindowsSampledMeasures) {
  TempDir dir;
  const CliRun r = simulate_text(dir, kGood, "--set duration=2s --set solver.max_steps=300");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  for (const char* row : {"steady frame amplitude", "grid acceleration", "load acceleration peak"}) {
    const std::size_t at = r.out.find(row);
    ASSERT_NE(at, std::string::npos) << row << "\n" << r.out;
    const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
    EXPECT_NE(line.find("unknown"), std::string::npos) << line;
  }
}

TEST(CliVersion, PrintsTheVersion) {
  TempDir dir;
  const CliRun r = run_cli(dir, "--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_FALSE(r.out.empty());
}

}  // namespace
}  // namespace vibroimpact

namespace vibroimpact {
namespace {

// `continue` refuses a malformed or unknown --param with a message naming it.
TEST(CliBadInput, ContinueParamIsChecked) {
  TempDir dir;
  dir.write("case.toml", kGood);
  expect_clean_failure(run_cli(dir, "continue case.toml --quiet --no-plots -o c --param support.ofset=1mm:2mm"),
                       "'support.ofset' is not a numeric machine key");
  expect_clean_failure(run_cli(dir, "continue case.toml --quiet --no-plots -o c --param support.stiffness=5e6"),
                       "expected KEY=FROM:TO");
  expect_clean_failure(run_cli(dir, "continue case.toml --quiet --no-plots -o c --param support.stiffness=1:1"),
                       "FROM and TO must differ");
}

// A short continuation in the excitation amplitude runs and writes its files.
TEST(CliBadInput, ContinueWritesTheBranch) {
  TempDir dir;
  dir.write("case.toml", kGood);
  const CliRun r = run_cli(dir, "continue case.toml --quiet --no-plots -o c --max-points 5 "
                                "--param \"excitation.amplitude=293kN:280kN\"");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string branch = read_text_file(dir.path() / "c" / "branch.csv");
  EXPECT_EQ(branch.rfind("point,excitation.amplitude,w1_m", 0), 0u) << branch;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "c" / "bifurcations.csv"));
}

}  // namespace
}  // namespace vibroimpact
