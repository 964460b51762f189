// SPDX-License-Identifier: MIT
// The design-spec file: the example spec reads to the documented values, every error names
// file, line and key, and the `design` command end to end (design.json, the recommended case
// file, which passes the check when read back on its own).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "support/test_helpers.hpp"
#include "vibroimpact/design/design_spec.hpp"
#include "vibroimpact/design/envelope_check.hpp"
#include "vibroimpact/formats/case_file.hpp"

namespace vibroimpact {
namespace {

const std::filesystem::path kExamples = std::filesystem::path(VIBROIMPACT_SOURCE_DIR) / "examples";

TEST(DesignSpec, PaperExampleReadsToTheDocumentedValues) {
  const auto case_file = design_spec_case_file(kExamples / "paper_design.toml");
  ASSERT_TRUE(case_file.has_value());
  EXPECT_EQ(case_file->filename(), "paper_design_machine.toml");
  const Case c = read_case_file(*case_file).machine;
  const DesignSpec s = read_design_spec(kExamples / "paper_design.toml", c);
  EXPECT_DOUBLE_EQ(*s.check.envelope.min_mass_kg, 2500.0);
  EXPECT_DOUBLE_EQ(*s.check.envelope.max_mass_kg, 5000.0);
  EXPECT_EQ(s.check.envelope.mass_points, 16);
  EXPECT_DOUBLE_EQ(s.check.envelope.frequency_tolerance_hz, 0.5);
  EXPECT_EQ(s.check.envelope.frequency_points, 5);
  EXPECT_EQ(s.check.envelope_check.search.starts.random_starts, 2);
  EXPECT_DOUBLE_EQ(*s.check.limits.max_impact_force_n, 150e3);
  EXPECT_DOUBLE_EQ(s.check.startup.rate_hz_per_s, 1.0);
  ASSERT_TRUE(s.check.loads.springs.has_value());
  EXPECT_DOUBLE_EQ(s.check.loads.springs->stress_per_load, 1194.0);
  EXPECT_DOUBLE_EQ(s.check.loads.springs->reference_range, 300e6);
  EXPECT_DOUBLE_EQ(s.check.loads.grid->exponent, 3.0);
  ASSERT_TRUE(s.search.has_value());
  EXPECT_EQ(s.search->choice, RecommendationChoice::NearestToCurrent);
  ASSERT_EQ(s.search->variables.size(), 2u);
  EXPECT_EQ(s.search->variables[0].key, "support.offset");
  EXPECT_DOUBLE_EQ(s.search->variables[0].min, 0.020);
  EXPECT_DOUBLE_EQ(s.search->variables[1].max, 52.8e6);
  // The search envelope inherits [envelope] and overrides the given keys.
  EXPECT_EQ(s.search->envelope.mass_points, 6);
  EXPECT_EQ(s.search->envelope.frequency_points, 3);
  EXPECT_DOUBLE_EQ(s.search->envelope.frequency_tolerance_hz, 0.5);
  ASSERT_TRUE(s.search->starts.has_value());
  EXPECT_EQ(s.search->starts->random_starts, 1);
}

TEST(DesignSpec, ErrorsNameFileLineAndKey) {
  const Case c;
  auto parse = [&](const std::string& text) { return parse_design_spec_toml(text, "spec.toml", c); };
  VIBROIMPACT_EXPECT_THROW_WITH(parse("[envelope]\nmass_point = 3\n"), CaseFileError,
                                "spec.toml:2:", "envelope.mass_point", "did you mean 'envelope.mass_points'");
  VIBROIMPACT_EXPECT_THROW_WITH(parse("[limits]\n\nmax_impact_force = \"150 mm\"\n"), CaseFileError,
                                "spec.toml:3:", "limits.max_impact_force", "expected force");
  VIBROIMPACT_EXPECT_THROW_WITH(parse("[envelope]\nmass_points = \"many\"\n"), CaseFileError,
                                "spec.toml:2:", "expected an integer");
  VIBROIMPACT_EXPECT_THROW_WITH(parse("[envelope]\nfrequency_tolerance = \"20 Hz\"\n"), CaseFileError,
                                "spec.toml:2:", "envelope.frequency_tolerance", "16 Hz");
  VIBROIMPACT_EXPECT_THROW_WITH(parse("[fatigue.springs]\nreference_range = \"300 MPa\"\n"), CaseFileError,
                                "fatigue.springs.reference_range", "stress_per_load");
  VIBROIMPACT_EXPECT_THROW_WITH(parse("[fatigue.grid]\nexponent = 3\n"), CaseFileError,
                                "spec.toml:2:", "fatigue.grid.reference_range", "required");
  VIBROIMPACT_EXPECT_THROW_WITH(parse("[design]\nchoice = \"largest_margin\"\n"), CaseFileError,
                                "spec.toml:2:", "[[design.variable]]");
  VIBROIMPACT_EXPECT_THROW_WITH(parse("[[design.variable]]\nkey = \"support.ofset\"\nmin = 0.02\nmax = 0.05\n"),
                                CaseFileError, "spec.toml:2:", "did you mean 'support.offset'");
  // The default case has a single spring: the offset does not apply.
  VIBROIMPACT_EXPECT_THROW_WITH(parse("\n[[design.variable]]\nkey = \"support.offset\"\nmin = 0.02\nmax = 0.05\n"),
                                CaseFileError, "spec.toml:2:", "does not apply");
  VIBROIMPACT_EXPECT_THROW_WITH(parse("[startup]\nrate = \"-1 Hz/s\"\n"), CaseFileError,
                                "spec.toml:2:", "startup.rate");
  VIBROIMPACT_EXPECT_THROW_WITH(parse("[envelope\n"), CaseFileError, "spec.toml:1:");
}

TEST(DesignSpec, VariableRangesTakeTheKeysUnits) {
  Case c;
  c.support = dual_spring(5.28e6, 31.68e6, 0.03, 127680.0);
  const DesignSpec s = parse_design_spec_toml(
      "[[design.variable]]\nkey = \"support.extra_stiffness\"\nmin = \"10 MN/m\"\nmax = \"50 MN/m\"\npoints = 3\n"
      "[[design.variable]]\nkey = \"excitation.frequency\"\nmin = \"15 Hz\"\nmax = 17\n",
      "spec.toml", c);
  ASSERT_EQ(s.search->variables.size(), 2u);
  EXPECT_DOUBLE_EQ(s.search->variables[0].min, 10e6);
  EXPECT_EQ(s.search->variables[0].points, 3);
  EXPECT_DOUBLE_EQ(s.search->variables[1].max, 17.0);
  EXPECT_THROW(
      parse_design_spec_toml("[[design.variable]]\nkey = \"support.extra_stiffness\"\nmin = \"10 mm\"\nmax = 1\n",
                             "spec.toml", c),
      CaseFileError);
}

/// The k = 3 window machine of design_envelope_test (C2 = 10 C1 at `offset`) and a design spec
/// over its offset, 36..46 mm in 3 points, without start-up or load checks; returns the spec.
std::filesystem::path write_window_machine_study(testing::TempDir& dir, const std::string& offset) {
  dir.write("machine.toml", R"(name = "window machine"
duration = "10 s"
[frame]
mass = "15960 kg"
[load]
law = "linear"
initial_mass = "4500 kg"
final_mass = "1500 kg"
duration = "120 s"
[support]
stiffness = "5280 kN/m"
damping = "127680 N*s/m"
extra_stiffness = "52800 kN/m"
offset = ")" + offset + R"("
[contact]
law = "kelvin_voigt"
stiffness = "2e7 N/m"
damping = "127680 N*s/m"
[excitation]
kind = "force"
amplitude = "293 kN"
frequency = "16 Hz"
)");
  return dir.write("spec.toml", R"(case = "machine.toml"
[envelope]
mass_points = 4
[envelope.starts]
random = 0
[startup]
enabled = false
[loads]
enabled = false
[design]
choice = "nearest_to_current"
[[design.variable]]
key = "support.offset"
min = "36 mm"
max = "46 mm"
points = 3
)");
}

TEST(DesignCommand, WritesTheVerdictAndARecommendedCaseThatPasses) {
  // The k = 3 window machine of design_envelope_test: C2 = 10 C1 at 36 mm fails from 3500 kg.
  testing::TempDir dir;
  const auto spec = write_window_machine_study(dir, "36 mm");
  const auto out = dir.path() / "out";
  const std::string cmd = std::string(VIBROIMPACT_CLI) + " design " + spec.string() + " --no-plots -q -o " +
                          out.string() + " > " + (dir.path() / "stdout.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << testing::read_text_file(dir.path() / "stdout.txt");
  const std::string summary = testing::read_text_file(dir.path() / "stdout.txt");
  EXPECT_NE(summary.find("NOT SAFE"), std::string::npos) << summary;
  EXPECT_NE(summary.find("regime k = 3"), std::string::npos) << summary;
  EXPECT_NE(summary.find("support.offset = 41 mm"), std::string::npos) << summary;
  const auto j = nlohmann::json::parse(testing::read_text_file(out / "design.json"));
  EXPECT_FALSE(j["verdict"]["safe"].get<bool>());
  EXPECT_EQ(j["envelope"]["failing_points"].get<int>(), 2);
  EXPECT_EQ(j["recommendation"]["recommended"]["index"].get<int>(), 1);
  EXPECT_TRUE(j["recommendation"]["verification"]["verdict"]["safe"].get<bool>());
  EXPECT_GT(j["recommendation"]["fmax_drop"]["relative"].get<double>(), 0.1);
  // The recommended case file, read back and checked on its own, passes.
  const Case recommended = read_case_file(out / "recommended_case.toml").machine;
  EXPECT_DOUBLE_EQ(recommended.support.extra_stages[0].offset_m, 0.041);
  OperatingEnvelope e;
  e.mass_points = 4;
  EnvelopeCheckOptions o;
  o.search.starts.random_starts = 0;
  EXPECT_TRUE(check_envelope(recommended, e, DesignLimits{}, o).passes);
  // --strict turns "not safe" into exit status 1.
  const std::string strict = std::string(VIBROIMPACT_CLI) + " design " + spec.string() +
                             " --no-plots --no-recommend --strict -q -o " + out.string() + " > /dev/null 2>&1";
  const int status = std::system(strict.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status;
}

// A --set value of a design variable is not carried into the recommended case's name: the
// name describes the recommended design (issue 15: a stale "--set support.offset = 36 mm" on
// a case whose offset is 41 mm). The value in the name is the one in the written file.
TEST(DesignCommand, RecommendedCaseIsNamedAfterItsOwnDesign) {
  testing::TempDir dir;
  const auto spec = write_window_machine_study(dir, "40 mm");
  const auto out = dir.path() / "out";
  // The file's 40 mm is overridden to the failing 36 mm; a second --set (a key that is no design
  // variable, the file's own value) stays in the name.
  const std::string cmd = std::string(VIBROIMPACT_CLI) + " design " + spec.string() +
                          " --set \"support.offset=36 mm\" --set \"frame.mass=15960 kg\" --no-plots -q -o " +
                          out.string() + " > " + (dir.path() / "stdout.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << testing::read_text_file(dir.path() / "stdout.txt");
  const Case recommended = read_case_file(out / "recommended_case.toml").machine;
  ASSERT_DOUBLE_EQ(recommended.support.extra_stages[0].offset_m, 0.041) << "the design_envelope_test window moved";
  EXPECT_EQ(recommended.name, "window machine (--set frame.mass = 15960 kg) (recommended support.offset = 41 mm)");
  EXPECT_EQ(recommended.name.find("36 mm"), std::string::npos) << recommended.name;
}

TEST(DesignCommand, BadSpecIsAnInputError) {
  testing::TempDir dir;
  const auto spec = dir.write("spec.toml", "[envelope]\nmass_points = 0\n");
  const std::string cmd = std::string(VIBROIMPACT_CLI) + " design " + spec.string() + " --case " +
                          (kExamples / "paper_design_machine.toml").string() + " -q > " +
                          (dir.path() / "err.txt").string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status;
  const std::string err = testing::read_text_file(dir.path() / "err.txt");
  EXPECT_NE(err.find("spec.toml:2: key 'envelope.mass_points'"), std::string::npos) << err;
}

}  // namespace
}  // namespace vibroimpact
