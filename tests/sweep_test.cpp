// SPDX-License-Identifier: MIT
// Parameter studies: grid parsing, determinism across thread counts, the sigma reference
// along the first key, store records, and continuation on a linear oscillator whose steady
// amplitude is known in closed form.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>

#include <fmt/format.h>

#include "support/cli_runner.hpp"
#include "support/sweep_thread_counts.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/output/study_output.hpp"
#include "vibroimpact/output/sweep_store.hpp"

namespace vibroimpact {
namespace {

using testing::CliRun;
using testing::near_relative;
using testing::quoted;
using testing::read_text_file;
using testing::run_cli;
using testing::TempDir;

CaseFile paper_dual_spring() {
  return read_case_file(std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml");
}

/// Short transients and windows: enough to classify, fast enough for a unit test.
AttractorSearchOptions quick_search() {
  AttractorSearchOptions o;
  o.regime.min_transient_periods = 10;
  o.regime.max_transient_periods = 60;
  o.regime.analysis_periods = 8;
  o.regime.chaos_test_periods = 64;
  o.starts.random_starts = 1;
  return o;
}

// ----- grid parsing -----

TEST(SweepAxisParsing, RangeWithUnits) {
  const CaseFile c = paper_dual_spring();
  const SweepAxis a = parse_sweep_axis("support.offset=20mm:45mm:6", c);
  EXPECT_EQ(a.key, "support.offset");
  ASSERT_EQ(a.values.size(), 6u);
  EXPECT_DOUBLE_EQ(a.values[0], 0.020);
  EXPECT_DOUBLE_EQ(a.values[1], 0.025);
  EXPECT_DOUBLE_EQ(a.values[5], 0.045);  // the end point exactly
  EXPECT_EQ(a.values[5], 0.045);
}

TEST(SweepAxisParsing, StiffnessInKilonewtonPerMetreAndDescendingRange) {
  const CaseFile c = paper_dual_spring();
  const SweepAxis a = parse_sweep_axis("support.extra_stiffness = 158400 kN/m : 5280 kN/m : 3", c);
  ASSERT_EQ(a.values.size(), 3u);
  EXPECT_DOUBLE_EQ(a.values[0], 30 * 5.28e6);
  EXPECT_DOUBLE_EQ(a.values[2], 5.28e6);
  EXPECT_GT(a.values[0], a.values[1]);
}

TEST(SweepAxisParsing, ListWithUnitsAndBareSiNumbers) {
  const CaseFile c = paper_dual_spring();
  const SweepAxis a = parse_sweep_axis("excitation.frequency=12 Hz, 14Hz,16", c);
  ASSERT_EQ(a.values.size(), 3u);
  EXPECT_EQ(a.values[0], 12.0);
  EXPECT_EQ(a.values[1], 14.0);
  EXPECT_EQ(a.values[2], 16.0);
  const SweepAxis m = parse_sweep_axis("load.initial_mass=2.5 t,5000kg", c);
  EXPECT_EQ(m.values[0], 2500.0);
  EXPECT_EQ(m.values[1], 5000.0);
}

// The library names the field ("sweep.axes") and quotes the text; the CLI says "--vary".
TEST(SweepAxisParsing, BadInputNamesTheField) {
  const CaseFile c = paper_dual_spring();
  VIBROIMPACT_EXPECT_THROW_WITH(parse_sweep_axis("support.offset", c), InputError, "sweep.axes 'support.offset'",
                                "KEY=FROM:TO:COUNT");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_sweep_axis("support.ofset=1mm:2mm:3", c), InputError,
                                "sweep.axes 'support.ofset=1mm:2mm:3'", "support.offset");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_sweep_axis("support.offset=20Hz:30Hz:3", c), InputError,
                                "sweep.axes 'support.offset=20Hz:30Hz:3'", "FROM '20Hz'", "length");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_sweep_axis("support.offset=20mm:30mm:many", c), InputError,
                                "COUNT 'many' is not a whole number");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_sweep_axis("support.offset=20mm:30mm:0", c), InputError,
                                "COUNT must be at least 1");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_sweep_axis("support.offset=20mm:30mm", c), InputError, "FROM:TO:COUNT");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_sweep_axis("support.offset=20mm:30mm:1", c), InputError,
                                "COUNT = 1 needs FROM = TO");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_sweep_axis("support.offset=20mm,30mm,20mm", c), InputError, "repeats a value");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_sweep_axis("support.offset=20mm,,30mm", c), InputError, "empty value");
  // A key that does not apply: the case's mass law is constant.
  VIBROIMPACT_EXPECT_THROW_WITH(parse_sweep_axis("load.ke=1e-5:2e-5:2", c), InputError,
                                "sweep.axes 'load.ke=1e-5:2e-5:2'", "load.law");
}

TEST(SweepDefinition, InvalidPointNamesFieldAndValue) {
  const CaseFile c = paper_dual_spring();
  SweepDefinition def;
  def.axes.push_back(parse_sweep_axis("frame.mass=-1000kg:1000kg:3", c));
  VIBROIMPACT_EXPECT_THROW_WITH(validate_sweep_points(c, def), InputError, "sweep.axes 'frame.mass=-1000kg:1000kg:3'",
                                "frame.mass = -1000");
}

TEST(SweepDefinition, ShapeRules) {
  const CaseFile c = paper_dual_spring();
  SweepDefinition def;
  VIBROIMPACT_EXPECT_THROW_WITH(def.validate(), InputError, "sweep.axes: give one or two keys");
  def.axes.push_back(parse_sweep_axis("support.offset=20mm:30mm:3", c));
  def.axes.push_back(parse_sweep_axis("support.offset=20mm:30mm:2", c));
  VIBROIMPACT_EXPECT_THROW_WITH(def.validate(), InputError, "varied twice");
  def.axes[1] = parse_sweep_axis("support.extra_stiffness=1e7,2e7", c);
  def.bifurcation.enabled = true;
  VIBROIMPACT_EXPECT_THROW_WITH(def.validate(), InputError, "bifurcation.enabled", "exactly one");
  def.bifurcation.enabled = false;
  def.validate();
  // Axis 0 varies fastest.
  ASSERT_EQ(def.point_count(), 6u);
  EXPECT_EQ(def.point_values(4), (std::vector<double>{0.025, 2e7}));
  EXPECT_EQ(def.axis_indices(4), (std::vector<std::size_t>{1, 1}));
}

// ----- sigma reference -----

SweepAttractor attractor(RegimeClass r, int k, double fmax, int starts = 1) {
  SweepAttractor a;
  a.regime = r;
  a.multiplicity = k;
  a.max_impact_force_n = fmax;
  a.starts_reached = starts;
  a.impacts_per_cycle = k;
  return a;
}

// The neighbouring-design reference is used only when asked for (the point's own harmonic orbit
// is the default, computed in the search): this test asks for it.
TEST(SweepSigma, NearestHarmonicPointAlongFirstKeySameRow) {
  SweepDefinition def;
  def.search.neighbour_sigma_reference = true;
  def.axes = {SweepAxis{"support.offset", {0.020, 0.021, 0.022, 0.023, 0.024}, "a"},
              SweepAxis{"support.extra_stiffness", {1.0, 2.0}, "b"}};
  SweepResults r = SweepResults::empty_for(def);
  auto put = [&](std::size_t p, std::vector<SweepAttractor> as, std::optional<double> harmonic) {
    SweepPointResult pt;
    pt.index = p;
    pt.values = def.point_values(p);
    pt.attractors = std::move(as);
    pt.harmonic_force_n = harmonic;
    r.points[p] = pt;
  };
  // Row 0: harmonic at offsets 20 and 24 mm (100 kN, 200 kN); period 3 in between.
  put(0, {attractor(RegimeClass::Periodic, 1, 100e3)}, 100e3);
  put(1, {attractor(RegimeClass::Periodic, 3, 112e3)}, std::nullopt);
  put(2, {attractor(RegimeClass::Periodic, 3, 150e3)}, std::nullopt);  // equidistant: lower index wins
  put(3, {attractor(RegimeClass::Periodic, 3, 220e3)}, std::nullopt);
  put(4, {attractor(RegimeClass::Periodic, 1, 200e3), attractor(RegimeClass::Periodic, 4, 214e3)}, 200e3);
  // Row 1: no harmonic regime anywhere (row 0 must not be used).
  for (std::size_t p = 5; p < 10; ++p) put(p, {attractor(RegimeClass::Periodic, 3, 120e3)}, std::nullopt);

  const auto s = resolve_sigma(def, r);
  EXPECT_DOUBLE_EQ(s[0][0].sigma, 1.0);
  EXPECT_EQ(s[0][0].reference, "coexisting harmonic regime (k = 1)");
  EXPECT_DOUBLE_EQ(s[1][0].sigma, 1.12);
  EXPECT_EQ(s[1][0].reference_point, 0u);
  EXPECT_NE(s[1][0].reference.find("nearest along support.offset"), std::string::npos) << s[1][0].reference;
  EXPECT_EQ(s[2][0].reference_point, 0u);
  EXPECT_DOUBLE_EQ(s[2][0].sigma, 1.5);
  EXPECT_EQ(s[3][0].reference_point, 4u);
  EXPECT_DOUBLE_EQ(s[3][0].sigma, 1.1);
  EXPECT_DOUBLE_EQ(s[4][1].sigma, 1.07);
  for (std::size_t p = 5; p < 10; ++p) {
    EXPECT_TRUE(std::isnan(s[p][0].sigma));
    EXPECT_NE(s[p][0].reference.find("none"), std::string::npos);
  }
  // The CSV says the same.
  const std::string csv = sweep_csv(def, r);
  // Free text is written without commas or quotes, so that numpy.genfromtxt splits it right.
  EXPECT_NE(csv.find(",warning: another design's reference: no harmonic regime or orbit here; harmonic regime of "
                     "point 0 (support.offset = 0.02); nearest along support.offset"),
            std::string::npos)
      << csv;
  EXPECT_EQ(csv.find('"'), std::string::npos) << csv;
  EXPECT_NE(csv.find(",nan,none: no harmonic regime here nor anywhere along support.offset,"), std::string::npos)
      << csv;
}

// ----- determinism -----

TEST(SweepDeterminism, SameResultsForOneAndTwoThreads) {
  const CaseFile c = paper_dual_spring();
  SweepDefinition def;
  def.axes.push_back(parse_sweep_axis("support.offset=24mm:36mm:4", c));
  def.axes.push_back(parse_sweep_axis("support.extra_stiffness=15840kN/m,31680kN/m", c));
  def.search = quick_search();
  SweepRunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const SweepResults a = run_sweep(c, def, SweepResults::empty_for(def), one);
  const SweepResults b = run_sweep(c, def, SweepResults::empty_for(def), two);
  ASSERT_TRUE(a.complete(def));
  ASSERT_TRUE(b.complete(def));
  EXPECT_EQ(sweep_csv(def, a), sweep_csv(def, b));
}

// Reference: the passes of sweep.hpp. A map of 5 x 3 points has pass 0 at even (i0, i1);
// every other point is seeded by its pass-0 neighbours within one step, and its results, like
// every point's, are the same for 1, 2 and 3 threads (the seeds are fixed before its pass).
TEST(SweepDeterminism, NeighbourSeededMapSameForOneTwoAndThreeThreads) {
  const CaseFile c = paper_dual_spring();
  SweepDefinition def;
  def.axes.push_back(parse_sweep_axis("support.offset=24mm:36mm:5", c));
  def.axes.push_back(parse_sweep_axis("support.extra_stiffness=15840kN/m,31680kN/m,52800kN/m", c));
  def.search = quick_search();
  ASSERT_TRUE(def.search.neighbour_seeds);  // the default
  ASSERT_EQ(seed_passes(def), 2);
  EXPECT_EQ(seed_pass(def, 0), 0);
  EXPECT_EQ(seed_pass(def, 2), 0);
  EXPECT_EQ(seed_pass(def, 1), 1);
  EXPECT_EQ(seed_sources(def, 1), (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(seed_sources(def, 6), (std::vector<std::size_t>{0, 2, 10, 12}));  // (1, 1): the four diagonals
  EXPECT_EQ(seed_sources(def, 5), (std::vector<std::size_t>{0, 10}));         // (0, 1): above and below
  const SweepResults first = testing::expect_same_sweep_for_one_two_and_three_threads(c, def);
  ASSERT_TRUE(first.complete(def));
  // Seeding took place: a pass-1 point has seeds (at most one per attractor of its sources),
  // and its record keeps its own end states and harmonic orbit for later resumes.
  const SearchSeeds seeds = neighbour_seeds(def, first, 6);
  std::size_t source_attractors = 0;
  for (std::size_t q : seed_sources(def, 6)) source_attractors += first.points[q]->attractors.size();
  EXPECT_GE(seeds.starts.size(), 1u);
  EXPECT_LE(seeds.starts.size(), source_attractors);
  EXPECT_FALSE(seeds.harmonic_guesses.empty());
  for (const auto& a : first.points[6]->attractors) EXPECT_TRUE(a.end_state.has_value());
  // Without seeds there is one pass and no seed source.
  def.search.neighbour_seeds = false;
  EXPECT_EQ(seed_passes(def), 1);
  EXPECT_TRUE(seed_sources(def, 6).empty());
}

/// The k = 3 rows of point `p` of a 1-D sweep.csv: (Fmax, basin_share) each.
std::vector<std::pair<double, double>> third_subharmonics(const std::string& csv, int p) {
  std::vector<std::pair<double, double>> out;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header: point,<key>,attractor,regime,k,basin_share,impacts,Fmax,...
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells.size() > 7 && std::stoi(cells[0]) == p && cells[3] == "periodic" && cells[4] == "3")
      out.emplace_back(std::stod(cells[7]), std::stod(cells[5]));
  }
  return out;
}

// Reference: issue 13's observation (tests/attractor_starts_test.cpp): at offset 30 mm,
// C2 = 6 C1, 16 Hz a second k = 3 attractor (Fmax 125.2 kN) coexists with the 140.8 kN one that
// the starts near the static equilibrium reach; a downward frequency sweep lands on it. In a
// sweep over 15.84, 16, 16.16 Hz the 16 Hz point is of the seeded pass: its own starts (no
// continuation probes) reach only the 140.8 kN attractor, and the 15.84 Hz neighbour's k = 3
// attractor (154.6 kN there), continued down to 16 Hz as a seed, lands on the 125.2 kN one.
// It is listed with basin share 0: no start of the box reached it.
TEST(SweepSeeds, CoexistingThirdSubharmonicReachedOnlyFromTheNeighboursAttractor) {
  TempDir dir;
  const std::string example = std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml";
  const std::string common =
      "sweep " + quoted(example) + " --vary excitation.frequency=15.84Hz:16.16Hz:3 --quiet --no-plots";
  const CliRun seeded = run_cli(dir, common + " -o seeded");
  ASSERT_EQ(seeded.exit_code, 0) << seeded.err;
  const CliRun alone = run_cli(dir, common + " --no-neighbour-seeds --continuation-step 0 -o alone");
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  const auto with_seeds = third_subharmonics(read_text_file(dir.path() / "seeded" / "sweep.csv"), 1);
  const auto own_only = third_subharmonics(read_text_file(dir.path() / "alone" / "sweep.csv"), 1);
  ASSERT_EQ(own_only.size(), 1u);
  EXPECT_NEAR(own_only[0].first, 140.8e3, 0.001 * 140.8e3);
  ASSERT_EQ(with_seeds.size(), 2u);
  EXPECT_NEAR(with_seeds[0].first, 125.2e3, 0.01 * 125.2e3);  // settled within the default budget: 1 %
  EXPECT_EQ(with_seeds[0].second, 0.0);
  EXPECT_NEAR(with_seeds[1].first, 140.8e3, 0.001 * 140.8e3);
  EXPECT_EQ(with_seeds[1].second, 1.0);
}

TEST(SweepDeterminism, CliCsvFilesByteIdenticalForOneAndTwoThreads) {
  TempDir dir;
  const std::string example = std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml";
  const std::string common = quoted(example) +
                             " --vary support.offset=26mm:34mm:3 --vary support.extra_stiffness=31680kN/m,52800kN/m"
                             " --max-transient 60 --min-transient 10 --analysis-periods 8 --chaos-periods 64"
                             " --starts 3 --quiet --no-plots";
  const CliRun a = run_cli(dir, "sweep " + common + " --threads 1 -o one");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const CliRun b = run_cli(dir, "sweep " + common + " --threads 2 -o two");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string csv_one = read_text_file(dir.path() / "one" / "sweep.csv");
  EXPECT_GT(std::count(csv_one.begin(), csv_one.end(), '\n'), 6);
  EXPECT_EQ(csv_one, read_text_file(dir.path() / "two" / "sweep.csv"));
}

TEST(SweepCli, BadVaryIsAClearErrorNamingTheOption) {
  TempDir dir;
  const std::string example = std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml";
  const CliRun r = run_cli(dir, "sweep " + quoted(example) + " --vary support.offset=20mm:30mm:x --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--vary 'support.offset=20mm:30mm:x': COUNT 'x' is not a whole number"), std::string::npos)
      << r.err;
}

// ----- store records -----

TEST(SweepStoreRecords, RoundTripIsExactAndTornLinesAreRejected) {
  SweepRecord rec;
  SweepPointResult p;
  p.index = 7;
  p.values = {0.1 + 0.2, 1.0 / 3.0};
  SweepAttractor a = attractor(RegimeClass::Periodic, 3, 123456.789012345678);
  a.sigma = std::numeric_limits<double>::quiet_NaN();
  a.sigma_reference = "none: \"quoted\", with commas";
  a.stroboscope_w1_m = {1e-300, -2.5e-3, 0.030000000000000002};
  MachineState end;
  end.t_s = 12.345678901234567;
  for (std::size_t i = 0; i < end.x.size(); ++i) end.x[i] = 1.0 / (3.0 + static_cast<double>(i));
  end.mode = ContactMode::Pressing;
  a.end_state = end;
  p.attractors = {a};
  p.harmonic_force_n = std::nullopt;
  end.mode = ContactMode::Separated;
  end.t_s = 0.1;
  p.harmonic_state = end;
  rec.point = p;
  const std::string line = sweep_record_line(rec);
  ASSERT_EQ(line.back(), '\n');
  SweepRecord back;
  ASSERT_TRUE(parse_sweep_record_line(line, back));
  ASSERT_TRUE(back.point);
  EXPECT_EQ(back.point->values, p.values);
  EXPECT_EQ(back.point->attractors[0].max_impact_force_n, a.max_impact_force_n);
  EXPECT_TRUE(std::isnan(back.point->attractors[0].sigma));
  EXPECT_EQ(back.point->attractors[0].stroboscope_w1_m, a.stroboscope_w1_m);
  EXPECT_EQ(back.point->attractors[0].sigma_reference, a.sigma_reference);
  // The seeds' states, exactly (a resumed study seeds its next pass from them).
  ASSERT_TRUE(back.point->attractors[0].end_state && back.point->harmonic_state);
  EXPECT_EQ(back.point->attractors[0].end_state->x, a.end_state->x);
  EXPECT_EQ(back.point->attractors[0].end_state->t_s, a.end_state->t_s);
  EXPECT_EQ(back.point->attractors[0].end_state->mode, ContactMode::Pressing);
  EXPECT_EQ(back.point->harmonic_state->x, p.harmonic_state->x);
  EXPECT_EQ(back.point->harmonic_state->t_s, 0.1);
  // A torn line (no newline, or cut anywhere) and a flipped byte are rejected.
  EXPECT_FALSE(parse_sweep_record_line(line.substr(0, line.size() - 1), back));
  EXPECT_FALSE(parse_sweep_record_line(line.substr(0, line.size() / 2) + "\n", back));
  std::string flipped = line;
  flipped[10] = flipped[10] == '1' ? '2' : '1';
  EXPECT_FALSE(parse_sweep_record_line(flipped, back));
}

// ----- continuation on a linear oscillator -----

/// The paper's machine made linear and lightly damped, driven softly enough that the load
/// never leaves the grid: a linear 2-DOF system (frame on C1, H; load on the contact k, c).
Case linear_oscillator() {
  Case c;
  c.name = "linear oscillator";
  c.support = linear_spring(5.28e6, 33000.0);     // 5 % of critical damping
  c.contact = KelvinVoigtContact{2e7, 127680.0};  // the paper's contact: its own mode well damped
  c.excitation.force_amplitude_n = 1000.0;
  c.excitation.frequency_hz = 2.5;
  c.initial.kind = InitialConditionKind::StaticEquilibrium;
  return c;
}

/// Exact steady state: M x'' + C x' + K x = [-A, 0] sin(omega t) about the static equilibrium,
/// x = Im(X e^{i omega t}), X = (K - omega^2 M + i omega C)^{-1} [-A, 0] (Cramer's rule).
std::complex<double> exact_frame_response(const Case& c, double f_hz) {
  using cd = std::complex<double>;
  const double w = 2.0 * std::numbers::pi * f_hz;
  const double m1 = c.frame_mass_kg, m2 = initial_mass(c.load_mass);
  const double c1 = c.support.base_stiffness_n_per_m, h = c.support.damping_n_s_per_m;
  const auto& kv = std::get<KelvinVoigtContact>(c.contact);
  const cd a11 = c1 + kv.stiffness_n_per_m - w * w * m1 + cd(0, w * (h + kv.damping_n_s_per_m));
  const cd a12 = -(kv.stiffness_n_per_m + cd(0, w * kv.damping_n_s_per_m));
  const cd a22 = kv.stiffness_n_per_m - w * w * m2 + cd(0, w * kv.damping_n_s_per_m);
  return (-c.excitation.force_amplitude_n) * a22 / (a11 * a22 - a12 * a12);
}

TEST(SweepBifurcation, LinearOscillatorUpDownAgreeWithExactSteadyState) {
  const CaseFile c{linear_oscillator()};
  SweepDefinition def;
  def.axes.push_back(parse_sweep_axis("excitation.frequency=1.5Hz:4Hz:6", c));
  def.search = quick_search();
  def.search.regime.max_transient_periods = 200;
  def.bifurcation.enabled = true;
  def.bifurcation.sample_periods = 4;
  validate_sweep_points(c, def);
  SweepRunOptions run;
  run.threads = 2;
  const SweepResults r = run_sweep(c, def, SweepResults::empty_for(def), run);
  ASSERT_TRUE(r.complete(def));
  const StaticEquilibrium eq = static_equilibrium(c.machine);
  const std::size_t n = def.axes[0].values.size();
  for (std::size_t j = 0; j < n; ++j) {
    const BifurcationStep& up = r.up[j];
    const BifurcationStep& down = r.down[n - 1 - j];
    ASSERT_EQ(up.value, down.value);
    const std::complex<double> x1 = exact_frame_response(c.machine, up.value);
    SCOPED_TRACE(::testing::Message() << "f = " << up.value << " Hz, |X1| = " << std::abs(x1));
    EXPECT_TRUE(up.impact_peaks_n.empty());  // the load never leaves the grid: linear
    EXPECT_TRUE(near_relative(up.frame_amplitude_m, std::abs(x1), 1e-4));
    EXPECT_TRUE(near_relative(down.frame_amplitude_m, std::abs(x1), 1e-4));
    ASSERT_FALSE(up.stroboscope_w1_m.empty());
    ASSERT_FALSE(down.stroboscope_w1_m.empty());
    // Stroboscopic samples at omega t = 2 pi n: w1 = w1_static + Im(X1).
    EXPECT_NEAR(up.stroboscope_w1_m.back(), eq.w1_m + x1.imag(), 1e-4 * std::abs(x1));
    EXPECT_NEAR(down.stroboscope_w1_m.back(), eq.w1_m + x1.imag(), 1e-4 * std::abs(x1));
  }
}

}  // namespace
}  // namespace vibroimpact

namespace vibroimpact {
namespace {

// A store keeps the case text (with its doc comments) in its header and hashes it. A store
// written before a doc line was corrected (solver.max_step said "period / 20") has the same
// values under other comments: it still resumes. Other values are still refused.
TEST(SweepStoreResume, StoreFromBeforeADocCommentFixStillResumes) {
  testing::TempDir dir;
  const CaseFile base = paper_dual_spring();
  SweepDefinition def;
  def.axes.push_back(parse_sweep_axis("support.offset=26mm:34mm:3", base));
  const std::filesystem::path file = dir.path() / "sweep.store";
  { SweepStore store = SweepStore::create(file, base, def); }
  const std::string now_text = case_to_toml(base);
  std::string old_text = now_text;
  const std::string fixed = "(0: period / 5)";
  ASSERT_NE(old_text.find(fixed), std::string::npos);
  old_text.replace(old_text.find(fixed), fixed.size(), "(0: period / 20)");
  std::string store = testing::read_text_file(file);
  store.replace(store.find(fixed), fixed.size(), "(0: period / 20)");
  const std::string now_hash = fmt::format("# case_hash {:016x}", fnv1a64(now_text));
  ASSERT_NE(store.find(now_hash), std::string::npos);
  store.replace(store.find(now_hash), now_hash.size(), fmt::format("# case_hash {:016x}", fnv1a64(old_text)));
  dir.write("sweep.store", store);
  EXPECT_NO_THROW({ SweepStore resumed = SweepStore::resume(file, base, def); });
  CaseFile other = base;
  other.machine.support.damping_n_s_per_m *= 2.0;
  VIBROIMPACT_EXPECT_THROW_WITH({ SweepStore refused = SweepStore::resume(file, other, def); }, InputError,
                                "different case");
}

}  // namespace
}  // namespace vibroimpact
