// SPDX-License-Identifier: MIT
// Case-file reading, writing and error reporting. Reference for the values: the case files
// themselves (and the paper's parameters for the examples, section 2 of the paper).
#include "vibroimpact/formats/case_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "../src/formats/toml_document.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/formats/case_enum_names.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/formats/mass_table_csv.hpp"

namespace vibroimpact {
namespace {

using testing::TempDir;

// A minimal valid case; tests append or replace lines.
constexpr const char* kMinimal = R"(name = "minimal"
duration = "1 s"
[frame]
mass = "15960 kg"
[load]
law = "constant"
initial_mass = "5000 kg"
[support]
stiffness = "5280 kN/m"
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

// Expects parse_case_toml(text) to fail at `line` naming `key`, with `fragment` in the message.
void expect_case_error(const std::string& text, const std::string& key, long line, const std::string& fragment) {
  try {
    parse_case_toml(text, "case.toml");
    ADD_FAILURE() << "no error; expected key '" << key << "' at line " << line;
  } catch (const CaseFileError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    const std::string what = e.what();
    const std::string where = key.empty() ? "case.toml:" + std::to_string(line) + ": "
                                          : "case.toml:" + std::to_string(line) + ": key '" + key + "': ";
    EXPECT_EQ(what.rfind(where, 0), 0u) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << "'" << fragment << "' not in: " << what;
  }
}

TEST(CaseFile, ReadsThePaperExample) {
  const Case c = read_case_file(VIBROIMPACT_SOURCE_DIR "/examples/paper_constant_mass.toml").machine;
  EXPECT_EQ(c.name, "Paper machine, constant mass");
  EXPECT_DOUBLE_EQ(c.frame_mass_kg, 15960.0);
  EXPECT_DOUBLE_EQ(std::get<ConstantMass>(c.load_mass).mass_kg, 5000.0);
  EXPECT_DOUBLE_EQ(c.support.base_stiffness_n_per_m, 5.28e6);
  EXPECT_DOUBLE_EQ(c.support.damping_n_s_per_m, 127680.0);
  const auto& kv = std::get<KelvinVoigtContact>(c.contact);
  EXPECT_DOUBLE_EQ(kv.stiffness_n_per_m, 2e7);
  EXPECT_DOUBLE_EQ(kv.damping_n_s_per_m, 127680.0);
  EXPECT_DOUBLE_EQ(c.excitation.force_amplitude_n, 293e3);
  EXPECT_DOUBLE_EQ(c.excitation.frequency_hz, 16.0);
  EXPECT_DOUBLE_EQ(c.duration_s, 10.0);
  EXPECT_EQ(c.initial.kind, InitialConditionKind::Zero);
}

TEST(CaseFile, ReadsEveryExample) {
  for (const char* name :
       {"paper_constant_mass", "paper_linear_mass", "paper_piecewise_mass", "paper_energy_mass", "paper_dual_spring"}) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW(read_case_file(std::string(VIBROIMPACT_SOURCE_DIR "/examples/") + name + ".toml"));
  }
  const Case dual = read_case_file(VIBROIMPACT_SOURCE_DIR "/examples/paper_dual_spring.toml").machine;
  ASSERT_EQ(dual.support.extra_count, 1u);
  EXPECT_DOUBLE_EQ(dual.support.extra_stages[0].stiffness_n_per_m, 6 * 5.28e6);
  EXPECT_DOUBLE_EQ(dual.support.extra_stages[0].offset_m, 0.030);
  const Case piecewise = read_case_file(VIBROIMPACT_SOURCE_DIR "/examples/paper_piecewise_mass.toml").machine;
  const auto& law = std::get<PiecewiseLinearMassLoss>(piecewise.load_mass);
  EXPECT_DOUBLE_EQ(law.break_time_s, 20.0);
  EXPECT_DOUBLE_EQ(law.break_mass_kg, 3500.0);
}

TEST(CaseFile, AcceptsPlainSiNumbersAndUnits) {
  const Case c = parse_case_toml(replace(kMinimal, "mass = \"15960 kg\"", "mass = 15.96e3"), "case.toml").machine;
  EXPECT_DOUBLE_EQ(c.frame_mass_kg, 15960.0);
  const Case d =
      parse_case_toml(replace(kMinimal, "frequency = \"16 Hz\"", "frequency = \"960 rpm\"\nphase = \"90 deg\""),
                      "case.toml")
          .machine;
  EXPECT_DOUBLE_EQ(d.excitation.frequency_hz, 16.0);
  EXPECT_DOUBLE_EQ(d.excitation.phase_rad, std::numbers::pi / 2);
}

// Case files exercising law-dependent keys and run settings; round-tripped by the tests below.
std::vector<CaseFile> round_trip_cases() {
  std::vector<CaseFile> cases;
  Case base;
  base.name = "round \"trip\"\tcase";
  base.duration_s = 1.0 / 3.0;
  cases.push_back(CaseFile{base});

  Case c = base;
  c.load_mass = LinearMassLoss{5000.1, 2500.3, 119.7};
  c.contact = TaylorSeriesContact{};
  auto& t = std::get<TaylorSeriesContact>(c.contact);
  t.alpha[1][0] = 2e7;
  t.alpha[0][1] = 127680.0;
  t.alpha[2][0] = 0.1 + 0.2;
  t.alpha[1][2] = -3.5e-300;
  c.support = dual_spring(5.28e6, 6 * 5.28e6, 0.03, 12.5);
  c.excitation.ramp = {true, 2.0, 1.0 / 7.0};
  c.initial = {InitialConditionKind::Given, 1e-3, -0.2, std::numbers::pi, 4.0};
  c.reactive_term = ReactiveTerm::Meshchersky;
  c.fragment_velocity_mps = -0.25;
  CaseFile settings{c};
  settings.solver.method = IntegrationMethod::RungeKutta4;
  settings.solver.max_steps = 123456789012;
  settings.solver.guard_samples_per_step = 3;
  settings.solver.relative_tolerance = 1e-7 / 3.0;
  settings.solver.rk4_step_s = 1.0 / 7000.0;
  settings.output.sample_rate_hz = 1000.0 / 3.0;
  settings.output.timeseries = false;
  cases.push_back(settings);

  c = base;
  c.load_mass = PiecewiseLinearMassLoss{};
  c.contact = HuntCrossleyContact{3e9, 1.25, 0.3};
  c.support.extra_count = 3;
  c.support.extra_stages[0] = {1e6, 0.01};
  c.support.extra_stages[1] = {2e6, 0.02};
  c.support.extra_stages[2] = {3e6, -0.03};
  c.excitation.kind = ExcitationKind::UnbalancedMass;
  c.excitation.unbalance_kg_m = 10.0;
  cases.push_back(CaseFile{c});

  c = base;
  c.load_mass = EnergyDissipationMassLaw{4000.0, 2000.0, 1.5e-6};
  c.contact = HertzContact{7e9};
  c.excitation.kind = ExcitationKind::PrescribedMotion;
  c.excitation.motion_amplitude_m = 0.002;
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  cases.push_back(CaseFile{c});

  c = base;
  c.load_mass = TabulatedMass{{0.0, 1.5, 10.0}, {5000.0, 4000.0 + 1e-9, 2500.0}};
  c.contact = NewtonRestitutionContact{0.35, 2e-4};
  cases.push_back(CaseFile{c});
  return cases;
}

void expect_same_case(const CaseFile& fa, const CaseFile& fb) {
  const Case& a = fa.machine;
  const Case& b = fb.machine;
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.load_mass.index(), b.load_mass.index());
  EXPECT_EQ(a.contact.index(), b.contact.index());
  EXPECT_EQ(a.excitation.kind, b.excitation.kind);
  EXPECT_EQ(a.excitation.ramp.enabled, b.excitation.ramp.enabled);
  EXPECT_EQ(a.initial.kind, b.initial.kind);
  EXPECT_EQ(a.reactive_term, b.reactive_term);
  EXPECT_EQ(fa.solver.method, fb.solver.method);
  EXPECT_EQ(fa.output.timeseries, fb.output.timeseries);
  EXPECT_EQ(a.support.extra_count, b.support.extra_count);
  for (const KeyInfo& info : numeric_case_keys()) {
    ASSERT_EQ(case_key_applies(fa, info.key), case_key_applies(fb, info.key)) << info.key;
    if (!case_key_applies(fa, info.key)) continue;
    // Bit-for-bit: the writer prints the shortest representation that reads back exactly
    // (the machine keys and the [solver] / [output] settings alike).
    EXPECT_EQ(get_case_value(fa, info.key), get_case_value(fb, info.key)) << info.key;
  }
  if (const auto* ta = std::get_if<TabulatedMass>(&a.load_mass)) {
    const auto& tb = std::get<TabulatedMass>(b.load_mass);
    EXPECT_EQ(ta->time_s, tb.time_s);
    EXPECT_EQ(ta->mass_kg, tb.mass_kg);
  }
}

TEST(CaseToToml, ReadsBackToTheSameCase) {
  for (const CaseFile& c : round_trip_cases()) {
    SCOPED_TRACE(mass_law_name(c.machine.load_mass));
    const std::string text = case_to_toml(c);
    CaseFile back;
    ASSERT_NO_THROW(back = parse_case_toml(text, "echo.toml")) << text;
    expect_same_case(c, back);
    EXPECT_EQ(case_to_toml(back), text);
  }
}

TEST(CaseToToml, ExamplesRoundTrip) {
  const CaseFile c = read_case_file(VIBROIMPACT_SOURCE_DIR "/examples/paper_dual_spring.toml");
  expect_same_case(c, parse_case_toml(case_to_toml(c), "echo.toml"));
}

TEST(CaseFileErrors, UnknownKeySuggestsTheNearestKey) {
  expect_case_error(replace(kMinimal, "stiffness = \"2e7 N/m\"", "stifness = \"2e7 N/m\""), "contact.stifness", 12,
                    "unknown key (did you mean 'contact.stiffness'?)");
  expect_case_error(replace(kMinimal, "[frame]", "[frme]"), "frme.mass", 4, "did you mean 'frame.mass'?");
  expect_case_error(std::string(kMinimal) + "[solver]\nrtoll = 1e-6\n", "solver.rtoll", 19,
                    "did you mean 'solver.rtol'?");
}

TEST(CaseFileErrors, WrongType) {
  expect_case_error(replace(kMinimal, "mass = \"15960 kg\"", "mass = true"), "frame.mass", 4,
                    "expected a number (SI, kg) or a quantity string");
  expect_case_error(replace(kMinimal, "law = \"constant\"", "law = 3"), "load.law", 6, "expected a string");
  expect_case_error(std::string(kMinimal) + "[output]\ntimeseries = \"yes\"\n", "output.timeseries", 19,
                    "expected true or false");
}

TEST(CaseFileErrors, UnknownChoiceSuggestsTheNearestName) {
  expect_case_error(replace(kMinimal, "law = \"kelvin_voigt\"", "law = \"kelvin-voigt\""), "contact.law", 11,
                    "unknown value \"kelvin-voigt\" (did you mean 'kelvin_voigt'?)");
}

TEST(CaseFileErrors, MissingRequiredValue) {
  expect_case_error(replace(kMinimal, "damping = \"127680 N*s/m\"\n", ""), "contact.damping", 10,
                    "missing required value (needed with contact.law = kelvin_voigt)");
  expect_case_error(replace(kMinimal, "law = \"constant\"", "law = \"linear\"\nfinal_mass = \"2500 kg\""),
                    "load.duration", 5, "missing required value");
  expect_case_error(replace(kMinimal, "duration = \"1 s\"\n", ""), "duration", 1, "missing required value");
}

TEST(CaseFileErrors, KeyThatDoesNotApplyToTheLaw) {
  expect_case_error(
      replace(kMinimal, "law = \"kelvin_voigt\"\nstiffness = \"2e7 N/m\"",
              "law = \"hertz\"\nstiffness = \"1e9 N/m^1.5\""),
      "contact.damping", 13,
      "does not apply to this case: it needs contact.law = kelvin_voigt, the case has contact.law = hertz");
}

TEST(CaseFileErrors, ContactStiffnessUnitFollowsTheLaw) {
  expect_case_error(replace(kMinimal, "law = \"kelvin_voigt\"\nstiffness = \"2e7 N/m\"\ndamping = \"127680 N*s/m\"",
                            "law = \"hertz\"\nstiffness = \"2e7 N/m\""),
                    "contact.stiffness", 12, "has dimension stiffness, expected Hertz stiffness (N/m^1.5)");
}

TEST(CaseFileErrors, NegativeMass) {
  expect_case_error(replace(kMinimal, "mass = \"15960 kg\"", "mass = \"-15960 kg\""), "frame.mass", 4,
                    "must be positive");
}

TEST(CaseFileErrors, ZeroFrequency) {
  expect_case_error(replace(kMinimal, "frequency = \"16 Hz\"", "frequency = 0"), "excitation.frequency", 17,
                    "must be positive, got 0");
}

TEST(CaseFileErrors, NaN) {
  expect_case_error(replace(kMinimal, "amplitude = \"293 kN\"", "amplitude = nan"), "excitation.amplitude", 16,
                    "must be a finite number");
  expect_case_error(replace(kMinimal, "amplitude = \"293 kN\"", "amplitude = \"inf kN\""), "excitation.amplitude", 16,
                    "must be a finite number");
}

TEST(CaseFileErrors, FinalMassAboveInitialMass) {
  expect_case_error(
      replace(kMinimal, "law = \"constant\"", "law = \"linear\"\nfinal_mass = \"6000 kg\"\nduration = \"100 s\""),
      "load.final_mass", 7, "final mass 6000 kg is above the initial mass 5000 kg");
}

TEST(CaseFileErrors, UnitOfWrongDimension) {
  expect_case_error(replace(kMinimal, "frequency = \"16 Hz\"", "frequency = \"16 mm\""), "excitation.frequency", 17,
                    "\"16 mm\" has dimension length, expected frequency");
  expect_case_error(replace(kMinimal, "stiffness = \"5280 kN/m\"", "stiffness = \"5280 kNm\""), "support.stiffness", 9,
                    "unknown unit 'kNm'");
}

TEST(CaseFileErrors, TomlSyntaxError) {
  expect_case_error(replace(kMinimal, "[support]", "[support"), "", 8, "TOML syntax error");
  expect_case_error(replace(kMinimal, "initial_mass = \"5000 kg\"", "initial_mass = \"5000 kg"), "", 7,
                    "TOML syntax error");
}

// A table header that cannot begin with a key made toml++ 3.3 abort on an assertion (found by
// the case-file fuzzer, tests/fuzz/findings): it must be an ordinary syntax error with its line.
TEST(CaseFileErrors, MalformedTableHeaderIsASyntaxError) {
  for (const char* header : {"[/support]", "[.support]", "[#]", "[+x]", "[=x]", "[,x]", "[[ /x]]"})
    expect_case_error(replace(kMinimal, "[support]", header), "", 8, "TOML syntax error");
}

// The scan that finds such headers must not mistake brackets inside values, strings or
// comments for headers (valid TOML that toml++ parses).
TEST(TomlDocument, BracketsInValuesAreNotHeaders) {
  EXPECT_EQ(first_malformed_table_header("a = [\n  [ # nested array\n    +1 ],\n  [-2],\n]\n[b]\n"), 0);
  EXPECT_EQ(first_malformed_table_header("s = \"\"\"\n[/x]\n\"\"\"\"\nt = '''\n[.y]\n'''\n"), 0);
  EXPECT_EQ(first_malformed_table_header("# [/x]\nk = \"[/x]\" # [.z]\n[ 'q' ]\n"), 0);
  EXPECT_EQ(first_malformed_table_header("a = 1\n\n  [/x]\n"), 3);
  EXPECT_NO_THROW(parse_toml_document("a = [\n  [ # c\n    +1 ],\n]\n", "t.toml"));
}

// A non-ASCII character outside a string made toml++ 3.3 reach __builtin_unreachable in its
// whitespace test (U+0119 at a line start; UBSan in the case-file fuzzer): TOML 1.0 allows such
// characters only in strings and comments, so it is a syntax error with its line, and strings
// and comments keep them.
TEST(TomlDocument, NonAsciiOutsideStringsIsASyntaxError) {
  EXPECT_EQ(first_non_ascii_outside_strings("a = 1\n\xc4\x99M\n"), 2);
  // A quote right after a value opens no string for toml++ (it reads on through the token).
  EXPECT_EQ(first_non_ascii_outside_strings("a = 0\"x\xc2\xb0\"\n"), 1);
  EXPECT_EQ(first_non_ascii_outside_strings("k = [\"\xc2\xb0\", '\xc2\xb0']\nt = { a.\"\xc2\xb0\" = 1 }\n"), 0);
  EXPECT_EQ(first_non_ascii_outside_strings("name = \"Azovmash \xc4\x99\" # \xc3\xa9t\xc3\xa9\nt = '''\n\xc4\x99\n'''\n"), 0);
  EXPECT_THROW(parse_toml_document("\xc4\x99M\n", "t.toml"), CaseFileError);
  EXPECT_NO_THROW(parse_toml_document("name = \"\xc4\x99\" # \xc4\x99\n", "t.toml"));
}

// The same defect reached through a malformed header whose quotes toml++ reads its own way
// (`["""...`, the fuzzer's reproducer in tests/fuzz/findings), past the pre-check. It is mended
// where toml++ is compiled (src/formats/toml_implementation.cpp). Every code point of the
// defective block U+00A1..U+0499 put in place of the reproducer's U+00B7 must give a syntax
// error; without the mend the sanitizer build stops here ("unreachable program point").
TEST(TomlDocument, NonAsciiInsideAMalformedHeaderIsASyntaxError) {
  const std::string reproducer =
      testing::read_text_file(std::string(VIBROIMPACT_SOURCE_DIR) + "/tests/fuzz/findings/toml_non_ascii_unreachable_in_header");
  const std::size_t middle_dot = reproducer.find("\xc2\xb7");
  ASSERT_NE(middle_dot, std::string::npos);
  for (char32_t code_point = 0xA1; code_point <= 0x499; ++code_point) {
    std::string document = reproducer;
    const char utf8[2] = {static_cast<char>(0xC0 | (code_point >> 6)), static_cast<char>(0x80 | (code_point & 0x3F))};
    document.replace(middle_dot, 2, utf8, 2);
    EXPECT_THROW(parse_toml_document(document, "t.toml"), CaseFileError) << "U+" << std::hex << unsigned(code_point);
  }
}

// A closing brace where an array expects a value tripped toml++ 3.3's assertion
// `!is_value_terminator(*cp)` in parse_value() (the case-file fuzzer, tests/fuzz/findings): an
// abort where assertions are on, an assumption that is false under clang's NDEBUG. With the
// assertions compiled out (src/formats/toml_implementation.cpp) it is a syntax error with its line.
TEST(TomlDocument, BraceWhereAnArrayExpectsAValueIsASyntaxError) {
  for (const char* document : {"m = [}\n", "m = [[[}]]]\n", "a = 1\nm = [[[[[[[[[[[[[[[[[[[[[}[[[[[[[n\n"})
    EXPECT_THROW(parse_toml_document(document, "t.toml"), CaseFileError) << document;
  const std::string reproducer =
      testing::read_text_file(std::string(VIBROIMPACT_SOURCE_DIR) + "/tests/fuzz/findings/toml_assert_value_terminator_in_array");
  EXPECT_THROW(parse_toml_document(reproducer, "t.toml"), CaseFileError);
}

TEST(CaseFileErrors, ImpossibleValuesNameTheirKey) {
  expect_case_error(replace(kMinimal, "law = \"kelvin_voigt\"\nstiffness = \"2e7 N/m\"\ndamping = \"127680 N*s/m\"",
                            "law = \"restitution\"\nrestitution = 1.5"),
                    "contact.restitution", 12, "must lie in [0, 1]");
  expect_case_error(replace(kMinimal, "law = \"constant\"",
                            "law = \"piecewise_linear\"\nfinal_mass = 2500\nduration = 100\nbreak_time = 150\n"
                            "break_mass = 3000"),
                    "load.break_time", 9, "must lie inside (0, load.duration = 100 s)");
  expect_case_error(replace(kMinimal, "law = \"constant\"",
                            "law = \"piecewise_linear\"\nfinal_mass = 2500\nduration = 100\nbreak_time = 50\n"
                            "break_mass = 6000"),
                    "load.break_mass", 10, "must lie in [final mass 2500 kg, initial mass 5000 kg]");
  expect_case_error(std::string(kMinimal) + "[solver]\nrtol = 0\n", "solver.rtol", 19, "must be positive");
  expect_case_error(replace(kMinimal, "stiffness = \"5280 kN/m\"", "stiffness = \"5280 kN/m\"\ndamping = \"-1 N*s/m\""),
                    "support.damping", 10, "must not be negative");
}

TEST(CaseFileErrors, DualSpringShorthandErrorsUseTheShorthandKey) {
  expect_case_error(replace(kMinimal, "stiffness = \"5280 kN/m\"",
                            "stiffness = \"5280 kN/m\"\nextra_stiffness = \"-1 N/m\"\noffset = \"30 mm\""),
                    "support.extra_stiffness", 10, "must not be negative");
  expect_case_error(replace(kMinimal, "stiffness = \"5280 kN/m\"", "stiffness = \"5280 kN/m\"\noffset = \"30 mm\""),
                    "support.extra_stiffness", 8, "missing required value");
}

TEST(CaseFile, ReadsSupportStages) {
  const Case c = parse_case_toml(std::string(kMinimal) +
                                     "[[support.stage]]\nstiffness = \"1 MN/m\"\noffset = \"10 mm\"\n"
                                     "[[support.stage]]\nstiffness = \"2 MN/m\"\noffset = \"20 mm\"\n",
                                 "case.toml")
                     .machine;
  ASSERT_EQ(c.support.extra_count, 2u);
  EXPECT_DOUBLE_EQ(get_case_value(c, "support.stage.3.offset"), 0.02);
  EXPECT_DOUBLE_EQ(get_case_value(c, "support.stage.2.stiffness"), 1e6);
  expect_case_error(std::string(kMinimal) +
                        "[[support.stage]]\nstiffness = \"1 MN/m\"\noffset = \"10 mm\"\n"
                        "[[support.stage]]\nstiffnes = \"2 MN/m\"\n",
                    "support.stage.3.stiffnes", 22, "did you mean 'support.stage.3.stiffness'?");
}

TEST(CaseFile, ReadsTheMassTableRelativeToTheCaseFile) {
  TempDir dir;
  dir.write("data/mass.csv", "# measured\nt,m2\n0,5000\n60, 3000\n120,2500\n");
  const auto path = dir.write("data/case.toml", replace(kMinimal, "law = \"constant\"\ninitial_mass = \"5000 kg\"",
                                                        "law = \"table\"\ntable = \"mass.csv\""));
  const Case c = read_case_file(path).machine;
  const auto& t = std::get<TabulatedMass>(c.load_mass);
  EXPECT_EQ(t.time_s, (std::vector<double>{0, 60, 120}));
  EXPECT_EQ(t.mass_kg, (std::vector<double>{5000, 3000, 2500}));
}

TEST(MassTableCsv, ErrorsNameFileLineAndColumn) {
  VIBROIMPACT_EXPECT_THROW_WITH(parse_mass_table_csv("t,m2\n0,5000\n1,abc\n", "m.csv"), InputError,
                                "m.csv:3:3: column 'm2': 'abc' is not a number");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_mass_table_csv("t,m2\n0,5000\nnan,4000\n", "m.csv"), InputError,
                                "m.csv:3:1: column 't': 'nan' is not a finite number");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_mass_table_csv("t,m2\n0,5000\n2,4000\n1,3000\n", "m.csv"), InputError,
                                "m.csv:4:1: column 't': time 1 s does not increase");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_mass_table_csv("time,mass\n0,5000\n", "m.csv"), InputError,
                                "m.csv:1:1: expected the header 't,m2'");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_mass_table_csv("t,m2\n0,5000,1\n1,2\n", "m.csv"), InputError,
                                "m.csv:2:8: expected 2 fields");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_mass_table_csv("t,m2\r\n0,5000\r\n1,-2\r\n", "m.csv"), InputError,
                                "m.csv:3:3: column 'm2': mass -2 kg must be positive");
}

TEST(MassTableCsv, CaseFileErrorNamesTheKeyAndTheCsvPlace) {
  TempDir dir;
  dir.write("mass.csv", "t,m2\n0,5000\n1,x\n");
  const auto path = dir.write("case.toml", replace(kMinimal, "law = \"constant\"\ninitial_mass = \"5000 kg\"",
                                                   "law = \"table\"\ntable = \"mass.csv\""));
  VIBROIMPACT_EXPECT_THROW_WITH(read_case_file(path), CaseFileError,
                                "case.toml:7: key 'load.table': ", "mass.csv:3:3: column 'm2'");
}

TEST(ApplyOverride, SetsNumericKeysWithUnits) {
  CaseFile f = parse_case_toml(kMinimal, "case.toml");
  apply_override(f, "support.stiffness=6000 kN/m");
  EXPECT_DOUBLE_EQ(f.machine.support.base_stiffness_n_per_m, 6e6);
  apply_override(f, " excitation.frequency = 12 ");
  EXPECT_DOUBLE_EQ(f.machine.excitation.frequency_hz, 12.0);
  apply_override(f, "frame.mass=\"16 t\"");
  EXPECT_DOUBLE_EQ(f.machine.frame_mass_kg, 16000.0);
  // Run settings are set in the file's settings, not in the machine.
  apply_override(f, "solver.rtol=1e-7");
  EXPECT_DOUBLE_EQ(f.solver.relative_tolerance, 1e-7);
  apply_override(f, "output.sample_rate=500 Hz");
  EXPECT_DOUBLE_EQ(f.output.sample_rate_hz, 500.0);
}

TEST(ApplyOverride, ReportsBadOverrides) {
  CaseFile c = parse_case_toml(kMinimal, "case.toml");
  VIBROIMPACT_EXPECT_THROW_WITH(apply_override(c, "contact.stifness=1"), InputError,
                                "case.overrides 'contact.stifness=1': key 'contact.stifness': unknown numeric key",
                                "did you mean 'contact.stiffness'?");
  VIBROIMPACT_EXPECT_THROW_WITH(apply_override(c, "contact.restitution=0.5"), InputError,
                                "key 'contact.restitution': does not apply");
  VIBROIMPACT_EXPECT_THROW_WITH(apply_override(c, "excitation.frequency=16 mm"), InputError,
                                "has dimension length, expected frequency");
  VIBROIMPACT_EXPECT_THROW_WITH(apply_override(c, "contact.law=hertz"), InputError, "only numeric keys");
  VIBROIMPACT_EXPECT_THROW_WITH(apply_override(c, "frame.mass"), InputError, "expected key=value");
  const std::vector<std::string> overrides = {"frame.mass=-1 kg"};
  VIBROIMPACT_EXPECT_THROW_WITH(apply_overrides(c, overrides), InputError,
                                "case.overrides 'frame.mass=-1 kg': key 'frame.mass': must be positive");
}

TEST(CaseKeys, RegistryGetSetAndErrors) {
  Case c;
  set_case_value(c, "contact.stiffness", 3e7);
  EXPECT_DOUBLE_EQ(get_case_value(c, "contact.stiffness"), 3e7);
  VIBROIMPACT_EXPECT_THROW_WITH(set_case_value(c, "contact.exponent", 1.5), InvalidCase,
                                "contact.exponent: does not apply to this case: it needs contact.law = hunt_crossley",
                                "the case has contact.law = kelvin_voigt");
  VIBROIMPACT_EXPECT_THROW_WITH(get_case_value(c, "suport.stiffness"), InvalidCase,
                                "did you mean 'support.stiffness'?");
  CaseFile f;
  VIBROIMPACT_EXPECT_THROW_WITH(set_case_value(f, "solver.max_steps", 1.5), InvalidCase, "must be an integer");
  // A Case is the machine: the run settings are not among its keys.
  EXPECT_TRUE(is_run_setting_key("solver.rtol"));
  EXPECT_FALSE(is_run_setting_key("contact.stiffness"));
  EXPECT_FALSE(case_key_applies(c, "solver.rtol"));
  EXPECT_TRUE(case_key_applies(f, "solver.rtol"));
  VIBROIMPACT_EXPECT_THROW_WITH(get_case_value(c, "solver.rtol"), InvalidCase, "solver.rtol: is a run setting");
  set_case_value(f, "output.sample_rate", 250.0);
  EXPECT_DOUBLE_EQ(f.output.sample_rate_hz, 250.0);
  set_case_value(f, "contact.stiffness", 4e7);
  EXPECT_DOUBLE_EQ(get_case_value(f.machine, "contact.stiffness"), 4e7);
  c.contact = HuntCrossleyContact{};
  std::get<HuntCrossleyContact>(c.contact).exponent = 2.0;
  EXPECT_TRUE(case_key_dimension(c, "contact.stiffness").same_as(Dimension{1, -1, -2}));
  for (const KeyInfo& info : numeric_case_keys()) {
    EXPECT_FALSE(info.doc.empty()) << info.key;
    EXPECT_FALSE(info.unit.empty()) << info.key;
  }
}

TEST(CaseFileSchemaDoc, NamesEveryNumericKey) {
  const std::string doc = testing::read_text_file(VIBROIMPACT_SOURCE_DIR "/docs/case-file-schema.md");
  ASSERT_FALSE(doc.empty());
  for (const KeyInfo& info : numeric_case_keys()) {
    if (info.key.starts_with("support.stage.") && !info.key.starts_with("support.stage.2.")) continue;
    EXPECT_NE(doc.find("`" + info.key + "`"), std::string::npos) << info.key << " is missing from the schema doc";
  }
}

}  // namespace
}  // namespace vibroimpact
