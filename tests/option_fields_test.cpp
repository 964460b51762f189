// SPDX-License-Identifier: MIT
// The field lists of the study options (analysis/study_option_fields.hpp): defaults read from
// the structs, bounds that name the field, a sweep identity that covers every field, docs
// tables equal to the code, and errors that name fields in the library and flags in the CLI.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "support/cli_runner.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/analysis/study_option_fields.hpp"
#include "vibroimpact/design/design_option_fields.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/formats/sweep_axis.hpp"
#include "vibroimpact/identification/identification_option_fields.hpp"

namespace vibroimpact {
namespace {

using testing::CliRun;
using testing::quoted;
using testing::read_text_file;
using testing::run_cli;
using testing::TempDir;

// The identity text as sweep_definition_text wrote it before the field lists existed (a frozen
// copy of that hand list): stores written then hold its hash, so the text must not change.
std::string identity_before_field_lists(const SweepDefinition& def) {
  std::string s;
  const RegimeOptions& r = def.search.regime;
  const InitialConditionSet& st = def.search.starts;
  auto line = [&s](std::string_view name, const auto& value) { s += fmt::format("{} = {}\n", name, value); };
  line("max multiplicity", r.max_multiplicity);
  line("min transient periods", r.min_transient_periods);
  line("max transient periods", r.max_transient_periods);
  line("settle window", r.settle_window);
  line("tolerance", r.tolerance);
  line("loose tolerance", r.loose_tolerance);
  line("analysis periods", r.analysis_periods);
  line("chaos test periods", r.chaos_test_periods);
  line("chaos threshold", r.chaos_threshold);
  line("lyapunov periods", r.lyapunov_periods);  // added with the Lyapunov exponents (issue 12)
  line("capture tolerance", r.capture_tolerance);
  line("extrapolation", r.extrapolate ? fmt::format("trigger {} max jump {} max multiplier {}", r.extrapolation_trigger,
                                                    r.max_extrapolation_jump, r.max_extrapolated_multiplier)
                                      : std::string("off"));
  line("stroboscope phase", r.stroboscope_phase_rad);
  line("mass handling", r.mass_handling == MassHandling::FrozenMass ? "frozen" : "drift-compensated");
  line("frozen mass", r.frozen_mass_kg ? fmt::format("{} kg", *r.frozen_mass_kg) : std::string("initial mass"));
  line("start zero", st.zero);
  line("start static equilibrium", st.static_equilibrium);
  line("random starts", st.random_starts);
  line("seed", st.seed);
  line("displacement box", st.displacement_box_m);
  line("velocity box", st.velocity_box_mps);
  // Added with the continuation starts (issue 13): stores from before, which had none, are
  // another study and are refused.
  line("continuation step", st.continuation_step);
  line("identity tolerance", def.search.identity_tolerance);
  line("reference force",
       def.search.reference_force_n ? fmt::format("{} N", *def.search.reference_force_n) : std::string("none"));
  // Added with sigma from the same point's harmonic orbit (issue 12): a study of before
  // (neighbouring-design sigma) does not resume as one of now.
  line("harmonic orbit reference", def.search.harmonic_orbit_reference);
  line("neighbour sigma reference", def.search.neighbour_sigma_reference);
  line("neighbour seeds", def.search.neighbour_seeds);
  line("irregular capture", def.search.irregular_capture);  // added with the irregular capture (issue 14)
  line("bifurcation", def.bifurcation.enabled);
  line("bifurcation sample periods", def.bifurcation.sample_periods);
  return s;
}

SweepDefinition one_axis_definition() {
  SweepDefinition def;
  def.axes.push_back(SweepAxis{"support.offset", {0.02, 0.025, 0.03}, "support.offset=20mm:30mm:3"});
  return def;
}

// Another valid value of the field: booleans flipped, numbers moved within their bounds,
// optionals set or unset, choices moved to the next one.
FieldValue another_value(const OptionField<SweepDefinition>& f, const FieldValue& v) {
  switch (f.kind) {
    case FieldKind::Boolean: return !std::get<bool>(v);
    case FieldKind::Choice: return (std::get<long long>(v) + 1) % static_cast<long long>(f.choices.size());
    case FieldKind::Integer: {
      const long long i = std::get<long long>(v);
      return f.bounds.max && static_cast<double>(i) + 1 > *f.bounds.max ? i - 1 : i + 1;
    }
    case FieldKind::OptionalReal: return std::holds_alternative<double>(v) ? FieldValue{} : FieldValue{1234.5};
    case FieldKind::Real: {
      const double d = std::get<double>(v);
      return f.bounds.max ? d * 0.5 + 0.5 * *f.bounds.max : d * 2.0 + 0.125;
    }
  }
  return v;
}

TEST(OptionFields, DefaultsAreReadFromTheStructs) {
  const RegimeOptions r;
  const auto& fields = regime_option_fields();
  const auto* k = find_field(fields, "regime.max_multiplicity");
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(std::get<long long>(k->get(r)), r.max_multiplicity);
  RegimeOptions changed;
  changed.max_multiplicity = 7;
  EXPECT_EQ(field_text(*k, changed), "7");
  // The docs table's default column is the default-constructed struct's value.
  const std::string table = markdown_table(fields);
  EXPECT_NE(table.find(fmt::format("| `regime.max_multiplicity` | {} |", r.max_multiplicity)), std::string::npos);
  EXPECT_NE(table.find(fmt::format("| `regime.tolerance` | {} |", r.tolerance)), std::string::npos);
  EXPECT_NE(table.find("| `regime.frozen_mass` | unset | kg |"), std::string::npos) << table;
}

TEST(OptionFields, DefaultsAreValidAndNamesAreUnique) {
  EXPECT_NO_THROW(RegimeOptions{}.validate());
  EXPECT_NO_THROW(InitialConditionSet{}.validate());
  EXPECT_NO_THROW(AttractorSearchOptions{}.validate());
  EXPECT_NO_THROW(BifurcationOptions{}.validate());
  EXPECT_NO_THROW(one_axis_definition().validate());
  const auto& all = sweep_definition_fields();
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = i + 1; j < all.size(); ++j) EXPECT_NE(all[i].name, all[j].name);
}

TEST(OptionFields, BoundsAreRejectedNamingTheField) {
  RegimeOptions r;
  r.max_multiplicity = 0;
  try {
    r.validate();
    ADD_FAILURE() << "max_multiplicity = 0 accepted";
  } catch (const InvalidOption& e) {
    EXPECT_EQ(e.key(), "regime.max_multiplicity");
    EXPECT_EQ(e.why(), "must be in 1..64, got 0");
    EXPECT_STREQ(e.what(), "regime.max_multiplicity: must be in 1..64, got 0");
  }
  r = RegimeOptions{};
  r.chaos_test_periods = 5;
  VIBROIMPACT_EXPECT_THROW_WITH(r.validate(), InvalidOption, "regime.chaos_test_periods: must be 0",
                                "or in 16..10000000, got 5");
  r = RegimeOptions{};
  r.tolerance = 0.0;
  VIBROIMPACT_EXPECT_THROW_WITH(r.validate(), InvalidOption, "regime.tolerance: must be positive, got 0");
  r = RegimeOptions{};
  r.min_transient_periods = 300;
  VIBROIMPACT_EXPECT_THROW_WITH(r.validate(), InvalidOption, "regime.min_transient_periods", "(300) is more than");
  InitialConditionSet s;
  s.velocity_box_mps = -1.0;
  VIBROIMPACT_EXPECT_THROW_WITH(s.validate(), InvalidOption, "starts.velocity_box: must not be negative");
  s = InitialConditionSet{};
  s.zero = s.static_equilibrium = false;
  s.random_starts = 0;
  VIBROIMPACT_EXPECT_THROW_WITH(s.validate(), InvalidOption, "starts.random", "no start");
  SweepDefinition def = one_axis_definition();
  def.bifurcation.sample_periods = 0;
  VIBROIMPACT_EXPECT_THROW_WITH(def.validate(), InvalidOption, "bifurcation.sample_periods: must be at least 1");
}

TEST(OptionFields, TextSetsFieldsWithUnitsAndChoices) {
  AttractorSearchOptions o;
  const auto& fields = attractor_search_option_fields();
  set_field_text(*find_field(fields, "regime.frozen_mass"), o, "3 t");
  EXPECT_EQ(o.regime.frozen_mass_kg, 3000.0);
  set_field_text(*find_field(fields, "regime.mass_handling"), o, "drift");
  EXPECT_EQ(o.regime.mass_handling, MassHandling::DriftCompensated);
  set_field_text(*find_field(fields, "starts.displacement_box"), o, "2 mm");
  EXPECT_DOUBLE_EQ(o.starts.displacement_box_m, 0.002);
  VIBROIMPACT_EXPECT_THROW_WITH(set_field_text(*find_field(fields, "regime.mass_handling"), o, "frozn"), InvalidOption,
                                "regime.mass_handling: unknown choice 'frozn'", "frozen");
  VIBROIMPACT_EXPECT_THROW_WITH(set_field_text(*find_field(fields, "regime.max_multiplicity"), o, "3.5"), InvalidOption,
                                "regime.max_multiplicity: expected a whole number");
  VIBROIMPACT_EXPECT_THROW_WITH(set_field_text(*find_field(fields, "search.reference_force"), o, "3 mm"), InvalidOption,
                                "search.reference_force:", "force");
}

// The identity text is complete by construction: every field is on a line of its own, on
// another field's line, or excluded with a reason; changing any field that is in it changes it.
TEST(SweepIdentity, EveryFieldIsInTheIdentityOrSaysWhyNot) {
  const auto& fields = sweep_definition_fields();
  for (const auto& f : fields) {
    const auto& id = f.identity;
    const int ways = !id.label.empty() + !id.covered_by.empty() + !id.excluded_because.empty();
    EXPECT_EQ(ways, 1) << f.name;
    if (!id.covered_by.empty()) {
      const auto* by = find_field(fields, id.covered_by);
      ASSERT_NE(by, nullptr) << f.name;
      EXPECT_FALSE(by->identity.label.empty()) << f.name;
    }
  }
  SweepDefinition base = one_axis_definition();
  base.search.regime.extrapolate = true;  // the extrapolation fields are on its line then
  const std::string before = sweep_definition_text(base);
  for (const auto& f : fields) {
    if (!f.identity.excluded_because.empty()) continue;
    SweepDefinition changed = base;
    f.set(changed, another_value(f, f.get(base)));
    EXPECT_NE(sweep_definition_text(changed), before) << f.name << " does not change the identity text";
  }
}

TEST(SweepIdentity, TextIsTheSameAsBeforeTheFieldLists) {
  SweepDefinition def = one_axis_definition();
  const std::string axes = "study format 1\nvary support.offset over 3 values: 0.02 0.025 0.03\n";
  EXPECT_EQ(sweep_definition_text(def), axes + identity_before_field_lists(def));
  def.search.regime.extrapolate = false;
  def.search.regime.frozen_mass_kg = 3000.0;
  def.search.regime.max_multiplicity = 5;
  def.search.starts.seed = 18446744073709551615ull;
  def.search.reference_force_n = 1.2e5;
  def.search.regime.chaos_test_periods = 0;
  def.bifurcation.enabled = true;
  EXPECT_EQ(sweep_definition_text(def), axes + identity_before_field_lists(def));
}

// ----- docs tables ----------------------------------------------------------------------

TEST(OptionFieldsDoc, StudyOptionTablesEqualTheCode) {
  const std::string doc = read_text_file(VIBROIMPACT_SOURCE_DIR "/docs/regimes-and-sweeps.md");
  ASSERT_FALSE(doc.empty());
  // The search's table has its own fields only: the regime and starts rows are tables of their own.
  OptionFieldList<AttractorSearchOptions> search_own;
  for (const auto& f : attractor_search_option_fields())
    if (f.name.starts_with("search.")) search_own.push_back(f);
  for (const std::string& table :
       {markdown_table(regime_option_fields()), markdown_table(initial_condition_set_fields()),
        markdown_table(search_own), markdown_table(bifurcation_option_fields())})
    EXPECT_NE(doc.find(table), std::string::npos) << "docs/regimes-and-sweeps.md lacks this table:\n" << table;
}

TEST(OptionFieldsDoc, DesignSpecTableEqualsTheCode) {
  const std::string doc = read_text_file(VIBROIMPACT_SOURCE_DIR "/docs/design.md");
  const std::string table = markdown_table(design_check_option_fields());
  EXPECT_NE(doc.find(table), std::string::npos) << "docs/design.md lacks this table:\n" << table;
}

TEST(CaseFileSchemaDoc, KeyTableNamesAndDefaultsEqualTheCode) {
  const std::string doc = read_text_file(VIBROIMPACT_SOURCE_DIR "/docs/case-file-schema.md");
  const std::string table = numeric_case_keys_markdown();
  EXPECT_NE(doc.find(table), std::string::npos) << "docs/case-file-schema.md lacks this table:\n" << table;
  // The published solver defaults, here from the registry (read from a default Case).
  EXPECT_EQ(find_case_key("solver.guard_samples")->default_value, 4.0);
  EXPECT_EQ(find_case_key("solver.max_step")->default_value, 0.0);
  EXPECT_NE(find_case_key("solver.max_step")->doc.find("period / 5"), std::string::npos);
}

// The [solver] example of the schema doc, "defaults shown": every value is the code's default.
TEST(CaseFileSchemaDoc, SolverExampleShowsTheCodeDefaults) {
  const std::string doc = read_text_file(VIBROIMPACT_SOURCE_DIR "/docs/case-file-schema.md");
  const auto begin = doc.find("[solver]");
  ASSERT_NE(begin, std::string::npos);
  const auto end = doc.find("\n\n", begin);
  const std::string block = doc.substr(begin, end - begin);
  int checked = 0;
  for (const KeyInfo& k : numeric_case_keys()) {
    if (!k.key.starts_with("solver.")) continue;
    const std::string name = k.key.substr(7);
    const auto at = block.find("\n" + name + " = ");
    ASSERT_NE(at, std::string::npos) << name << " missing from the [solver] example";
    std::string value = block.substr(at + name.size() + 4);
    value = value.substr(0, value.find_first_of("#\n"));
    while (!value.empty() && value.back() == ' ') value.pop_back();
    if (value.size() >= 2 && value.front() == '"') value = value.substr(1, value.size() - 2);
    EXPECT_EQ(parse_value_as(value, k.dimension), *k.default_value) << k.key;
    ++checked;
  }
  EXPECT_EQ(checked, 9);  // rtol .. divergence_bound, max_memory included
  // What 0 means is the registry's doc line, in the example too.
  EXPECT_NE(block.find("# 0: period / 5"), std::string::npos) << block;
}

// ----- errors: fields in the library, flags in the CLI ----------------------------------

TEST(UserErrors, EveryInputErrorIsAUserErrorWithItsParts) {
  const CaseFileError file_error("case.toml", 7, "frame.mass", "must be positive");
  const UserError& u = file_error;
  EXPECT_EQ(u.key(), "frame.mass");
  EXPECT_EQ(u.why(), "must be positive");
  EXPECT_EQ(u.file(), "case.toml");
  EXPECT_EQ(u.line(), 7);
  EXPECT_STREQ(u.what(), "case.toml:7: key 'frame.mass': must be positive");
  const InvalidCase invalid("support.stiffness", "must be positive");
  EXPECT_EQ(static_cast<const UserError&>(invalid).why(), "must be positive");
  const OutputError output("cannot write out/x.csv");
  EXPECT_EQ(static_cast<const UserError&>(output).why(), "cannot write out/x.csv");
}

// A caller without a command line (C++, later Python) is told the field, never a flag.
TEST(UserErrors, LibraryNamesFieldsNotFlags) {
  const CaseFile c;
  try {
    (void)parse_sweep_axis("support.ofset=1mm:2mm:3", c);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "sweep.axes");
    EXPECT_EQ(e.given(), "support.ofset=1mm:2mm:3");
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  SweepDefinition def = one_axis_definition();
  def.search.regime.max_multiplicity = 0;
  try {
    def.validate();
    ADD_FAILURE() << "accepted";
  } catch (const InvalidOption& e) {
    EXPECT_EQ(e.key(), "regime.max_multiplicity");
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  CaseFile d;
  VIBROIMPACT_EXPECT_THROW_WITH(apply_override(d, "frame.mas=3 t"), InputError, "case.overrides 'frame.mas=3 t'",
                                "key 'frame.mas': unknown numeric key");
  try {
    const std::vector<std::string> set{"frame.mass=-3 t"};
    apply_overrides(d, set);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "case.overrides");
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
}

TEST(UserErrors, CliNamesFlags) {
  TempDir dir;
  const std::string example = std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml";
  const std::string sweep = "sweep " + quoted(example) + " --vary support.offset=26mm:34mm:3 --quiet --no-plots -o s ";
  CliRun r = run_cli(dir, sweep + "--max-k 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("vibroimpact: error: --max-k: must be in 1..64, got 0"), std::string::npos) << r.err;
  r = run_cli(dir, sweep + "--chaos-periods 5");
  EXPECT_NE(r.err.find("--chaos-periods: must be 0 (test the transient's second half) or in 16..10000000, got 5"),
            std::string::npos)
      << r.err;
  r = run_cli(dir, sweep + "--capture-tolerance -1");  // a flag derived from its field name
  EXPECT_NE(r.err.find("--capture-tolerance: must not be negative, got -1"), std::string::npos) << r.err;
  r = run_cli(dir, sweep + "--bifurcation-periods 0 --bifurcation");
  EXPECT_NE(r.err.find("--bifurcation-periods: must be at least 1, got 0"), std::string::npos) << r.err;
  r = run_cli(dir,
              "sweep " + quoted(example) + " --vary support.offset=26mm:34mm:3 --vary support.offset=1mm:2mm:2 -q");
  EXPECT_NE(r.err.find("--vary: key 'support.offset' is varied twice"), std::string::npos) << r.err;
  r = run_cli(dir, sweep + "--box '-1 mm'");
  EXPECT_NE(r.err.find("--box: must not be negative, got -0.001"), std::string::npos) << r.err;
  r = run_cli(dir, sweep + "--seed x");
  EXPECT_NE(r.err.find("--seed: expected a whole number, got 'x'"), std::string::npos) << r.err;
  r = run_cli(dir, "regime " + quoted(example) + " --frozen-mass '2 m' -q --no-plots -o r");
  EXPECT_NE(r.err.find("--frozen-mass: "), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("regime.frozen_mass"), std::string::npos) << r.err;
}

// Every flag the study commands had before the field lists still exists.
TEST(UserErrors, TodaysStudyFlagsAllExist) {
  TempDir dir;
  for (const char* command : {"regime", "sweep"}) {
    const CliRun r = run_cli(dir, std::string(command) + " --help");
    for (const char* flag :
         {"--starts", "--seed", "--max-k", "--threads", "--min-transient", "--max-transient", "--analysis-periods",
          "--chaos-periods", "--tolerance", "--loose-tolerance", "--mass", "--frozen-mass", "--box", "--velocity-box",
          "--reference-force", "--quiet", "--no-plots", "--no-extrapolation"})
      EXPECT_NE(r.out.find(std::string(flag) + " "), std::string::npos) << command << " lacks " << flag;
  }
}

}  // namespace
}  // namespace vibroimpact

namespace vibroimpact {
namespace {

// IdentificationOptions::validate() enforces the list's bounds: every numeric field just
// outside them is rejected, naming the field.
TEST(IdentificationOptionFields, ListBoundsAreThoseValidateEnforces) {
  EXPECT_NO_THROW(IdentificationOptions{}.validate());
  EXPECT_NO_THROW(validate_fields(identification_option_fields(), IdentificationOptions{}));
  for (const auto& f : identification_option_fields()) {
    if (f.kind != FieldKind::Integer && f.kind != FieldKind::Real) continue;
    const FieldBounds& b = f.bounds;
    const bool integer = f.kind == FieldKind::Integer;
    auto value = [&](double x) { return integer ? FieldValue{static_cast<long long>(x)} : FieldValue{x}; };
    const double eps = integer ? 1.0 : 1e-9;
    if (b.min) {
      IdentificationOptions o;
      f.set(o, value(b.exclusive_min ? *b.min : *b.min - eps));
      VIBROIMPACT_EXPECT_THROW_WITH(o.validate(), InputError, f.name.substr(std::string("identification.").size()));
      EXPECT_THROW(validate_fields(identification_option_fields(), o), InvalidOption) << f.name;
    }
    if (b.max) {
      IdentificationOptions o;
      f.set(o, value(b.exclusive_max ? *b.max : *b.max + eps));
      VIBROIMPACT_EXPECT_THROW_WITH(o.validate(), InputError, f.name.substr(std::string("identification.").size()));
      EXPECT_THROW(validate_fields(identification_option_fields(), o), InvalidOption) << f.name;
    }
  }
}

TEST(OptionFieldsDoc, IdentificationTableEqualsTheCode) {
  const std::string doc = testing::read_text_file(VIBROIMPACT_SOURCE_DIR "/docs/identification.md");
  const std::string table = markdown_table(identification_option_fields());
  EXPECT_NE(doc.find(table), std::string::npos) << "docs/identification.md lacks this table:\n" << table;
}

}  // namespace
}  // namespace vibroimpact
