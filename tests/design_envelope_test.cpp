// SPDX-License-Identifier: MIT
// The envelope check and the design recommendation on dual-spring machines whose regimes are
// known from a regime scan of this model (docs/design.md): with C2 = 10 C1 and offset 36 mm
// the machine is harmonic for load masses up to 3000 kg and in a k = 3 window from 3500 kg up
// to 8000 kg (at 15.7-16.3 Hz), while with the offset at 45 mm or more the second coil never
// engages in service and the machine is harmonic throughout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support/test_helpers.hpp"
#include "vibroimpact/design/design_recommendation.hpp"
#include "vibroimpact/design/envelope_check.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

constexpr double kC1 = 5.28e6;

Case dual_spring_machine(double offset_m) {
  Case c;
  c.name = "dual spring test machine";
  c.support = dual_spring(kC1, 10.0 * kC1, offset_m, 127680.0);
  c.load_mass = LinearMassLoss{4500.0, 1500.0, 120.0};
  return c;
}

// Masses 1500, 2500, 3500, 4500 kg; 15.7 and 16.3 Hz.
OperatingEnvelope test_envelope() {
  OperatingEnvelope e;
  e.mass_points = 4;
  e.frequency_tolerance_hz = 0.3;
  e.frequency_points = 2;
  return e;
}

EnvelopeCheckOptions fast_options() {
  EnvelopeCheckOptions o;
  o.search.starts.random_starts = 0;  // zero and static equilibrium
  return o;
}

TEST(EnvelopeCheck, SubharmonicWindowIsReportedThereAndNowhereElse) {
  const Case c = dual_spring_machine(0.036);
  const EnvelopeCheck check = check_envelope(c, test_envelope(), DesignLimits{}, fast_options());
  ASSERT_EQ(check.grid.masses_kg, (std::vector<double>{1500.0, 2500.0, 3500.0, 4500.0}));
  ASSERT_EQ(check.grid.frequencies_hz.size(), 2u);
  ASSERT_EQ(check.points.size(), 8u);
  EXPECT_FALSE(check.passes);
  EXPECT_EQ(check.failing_points, 4);
  for (const auto& p : check.points) {
    SCOPED_TRACE(describe(p.point));
    const bool in_window = p.point.mass_kg >= 3500.0;
    EXPECT_EQ(p.passes(), !in_window);
    if (in_window) {
      ASSERT_EQ(p.findings.size(), 1u);
      EXPECT_EQ(p.findings[0].kind, FindingKind::Regime);
      EXPECT_NE(p.findings[0].what.find("k = 3"), std::string::npos) << p.findings[0].what;
      EXPECT_EQ(p.findings[0].envelope_point, p.point.index);
      EXPECT_EQ(multiplicity_code(p), 3.0);
      EXPECT_EQ(p.worst_multiplicity, 3);
      // No stable harmonic regime coexists: sigma is taken against this point's own (unstable)
      // harmonic orbit, the paper's reference "for each particular set of the design
      // parameters", and the k = 3 regime's Fmax is well above it (k = 3 is dangerous).
      EXPECT_NE(p.sigma_reference.find("harmonic orbit (k = 1) of this point"), std::string::npos) << p.sigma_reference;
      EXPECT_GT(p.max_sigma, 1.05);
    } else {
      EXPECT_EQ(multiplicity_code(p), 1.0);
      EXPECT_DOUBLE_EQ(p.max_sigma, 1.0);
    }
  }
}

TEST(EnvelopeCheck, SafeDesignPasses) {
  const Case c = dual_spring_machine(0.045);
  DesignLimits limits;
  limits.max_impact_force_n = 150e3;
  limits.max_sigma = 1.01;
  const EnvelopeCheck check = check_envelope(c, test_envelope(), limits, fast_options());
  EXPECT_TRUE(check.passes);
  EXPECT_EQ(check.failing_points, 0);
  for (const auto& p : check.points) {
    EXPECT_TRUE(p.passes()) << describe(p.point) << ": " << (p.findings.empty() ? "" : p.findings[0].what);
    EXPECT_EQ(multiplicity_code(p), 1.0);
  }
  // Fmax grows with the load mass (heavier load, harder impacts) and stays below the limit.
  EXPECT_LT(check.points[0].max_impact_force_n, check.points[3].max_impact_force_n);
  EXPECT_LT(check.max_impact_force_n, 150e3);
}

TEST(EnvelopeCheck, LoadLimitsAreReportedWithValueAndLimit) {
  const Case c = dual_spring_machine(0.045);
  DesignLimits limits;
  limits.max_impact_force_n = 90e3;  // exceeded by the heavier loads only (~100 and ~113 kN)
  OperatingEnvelope e = test_envelope();
  e.frequency_tolerance_hz = 0.0;
  const EnvelopeCheck check = check_envelope(c, e, limits, fast_options());
  ASSERT_EQ(check.points.size(), 4u);
  EXPECT_TRUE(check.points[0].passes());
  EXPECT_TRUE(check.points[1].passes());
  for (std::size_t i = 2; i < 4; ++i) {
    ASSERT_EQ(check.points[i].findings.size(), 1u);
    const Finding& f = check.points[i].findings[0];
    EXPECT_EQ(f.kind, FindingKind::ImpactForce);
    EXPECT_GT(f.value, 90e3);
    EXPECT_DOUBLE_EQ(f.limit, 90e3);
    EXPECT_NE(f.where.find("m2 = "), std::string::npos);
  }
}

TEST(EnvelopeCheck, ResultsDoNotDependOnThreadCount) {
  const Case c = dual_spring_machine(0.036);
  OperatingEnvelope e = test_envelope();
  e.frequency_tolerance_hz = 0.0;
  EnvelopeCheckOptions one = fast_options(), two = fast_options();
  one.threads = 1;
  two.threads = 3;
  const EnvelopeCheck a = check_envelope(c, e, DesignLimits{}, one);
  const EnvelopeCheck b = check_envelope(c, e, DesignLimits{}, two);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].max_impact_force_n, b.points[i].max_impact_force_n);
    EXPECT_EQ(a.points[i].findings.size(), b.points[i].findings.size());
  }
}

TEST(OperatingEnvelope, ValidateNamesTheField) {
  const Case c = dual_spring_machine(0.036);
  OperatingEnvelope e;
  e.frequency_tolerance_hz = 20.0;
  VIBROIMPACT_EXPECT_THROW_WITH(e.validate(c), InvalidCase, "envelope.frequency_tolerance");
  e = {};
  e.min_mass_kg = 6000.0;
  VIBROIMPACT_EXPECT_THROW_WITH(e.validate(c), InvalidCase, "envelope.max_mass");
  e = {};
  e.mass_points = 0;
  VIBROIMPACT_EXPECT_THROW_WITH(envelope_grid(c, e), InvalidCase, "envelope.mass_points");
  Case rigid = c;
  rigid.contact = NewtonRestitutionContact{};
  e = {};
  e.contact_damping_spread = 0.1;
  VIBROIMPACT_EXPECT_THROW_WITH(e.validate(rigid), InvalidCase, "envelope.contact_damping_spread");
}

// An independent look at a design: plain simulate() from rest at each envelope mass, and the
// impacts of the last 40 periods must be one per period with equal peaks (period-1 motion).
void expect_harmonic_by_simulation(const Case& design, double mass, double frequency) {
  Case c = design;
  c.load_mass = ConstantMass{mass};
  c.excitation.frequency_hz = frequency;
  c.duration_s = 300.0 / frequency;
  SimulateOptions so;
  so.output.timeseries = false;
  const SimulationResult r = simulate(c, so);
  ASSERT_EQ(r.status, RunStatus::Finished);
  const double t_tail = c.duration_s - 40.0 / frequency;
  std::vector<double> peaks;
  for (const auto& im : r.impacts)
    if (im.onset_s >= t_tail) peaks.push_back(im.peak_force_n);
  ASSERT_GE(peaks.size(), 39u);
  ASSERT_LE(peaks.size(), 41u);
  const auto [lo, hi] = std::minmax_element(peaks.begin(), peaks.end());
  EXPECT_LT((*hi - *lo) / *hi, 1e-3) << "m2 = " << mass << " kg, " << frequency << " Hz";
}

TEST(DesignRecommendation, RecommendedDesignPassesWhenSimulatedOnItsOwn) {
  const Case current = dual_spring_machine(0.036);
  DesignSearchOptions search;
  search.variables = {DesignVariable{"support.offset", 0.036, 0.046, 3}};  // 36, 41, 46 mm
  search.envelope = test_envelope();
  search.envelope.frequency_tolerance_hz = 0.0;
  DesignCheckOptions check;
  check.envelope = test_envelope();
  check.envelope_check = fast_options();
  check.check_startup = false;
  check.check_loads = false;
  search.choice = RecommendationChoice::NearestToCurrent;
  const DesignRecommendation rec = recommend_design(current, search, check);
  ASSERT_EQ(rec.candidates.size(), 3u);
  EXPECT_EQ(rec.current_values, (std::vector<double>{0.036}));
  EXPECT_FALSE(rec.candidates[0].passes);
  EXPECT_NE(rec.candidates[0].first_failure.find("k = 3"), std::string::npos);
  EXPECT_EQ(rec.candidates[0].worst_code, 3.0);
  EXPECT_TRUE(rec.candidates[1].passes);
  EXPECT_TRUE(rec.candidates[2].passes);
  EXPECT_EQ(rec.passing, 2);
  // Margins in normalised coordinates: 41 mm is half the range from the failing 36 mm.
  EXPECT_NEAR(rec.candidates[1].margin, 0.5, 1e-12);
  EXPECT_NEAR(rec.candidates[2].margin, 1.0, 1e-12);
  ASSERT_TRUE(rec.recommended.has_value());
  EXPECT_EQ(*rec.recommended, 1u);  // nearest to the current design
  ASSERT_TRUE(rec.recommended_case.has_value());
  ASSERT_TRUE(rec.verification.has_value());
  EXPECT_TRUE(rec.verification->verdict.safe) << rec.verification->verdict.summary;
  EXPECT_NEAR(rec.recommended_case->support.extra_stages[0].offset_m, 0.041, 1e-15);
  // Detuning lowers the largest impact force (the k = 3 regime is gone).
  EXPECT_LT(rec.candidates[1].max_impact_force_n, rec.candidates[0].max_impact_force_n);
  // Independent check: the recommended design simulated on its own is harmonic.
  for (const double m : {1500.0, 3500.0, 4500.0})
    for (const double f : {15.7, 16.3}) expect_harmonic_by_simulation(*rec.recommended_case, m, f);
}

TEST(DesignRecommendation, LargestMarginPicksTheFarthestSafeDesign) {
  const Case current = dual_spring_machine(0.036);
  DesignSearchOptions search;
  search.variables = {DesignVariable{"support.offset", 0.036, 0.046, 3}};
  search.envelope = test_envelope();
  search.envelope.frequency_tolerance_hz = 0.0;
  search.envelope.mass_points = 2;  // 1500 and 4500 kg
  DesignCheckOptions check;
  check.envelope = search.envelope;
  check.envelope_check = fast_options();
  check.check_startup = false;
  check.check_loads = false;
  const DesignRecommendation rec = recommend_design(current, search, check);
  ASSERT_TRUE(rec.recommended.has_value());
  EXPECT_EQ(*rec.recommended, 2u);
  EXPECT_TRUE(rec.verification->verdict.safe);
}

TEST(DesignVariable, ValidateNamesTheKey) {
  const Case c = dual_spring_machine(0.036);
  DesignVariable v{"support.ofset", 0.02, 0.05, 3};
  VIBROIMPACT_EXPECT_THROW_WITH(v.validate(c), InvalidCase, "design.variable.support.ofset", "support.offset");
  v = {"support.offset", 0.05, 0.02, 3};
  VIBROIMPACT_EXPECT_THROW_WITH(v.validate(c), InvalidCase, "min < max");
  Case single;
  v = {"support.offset", 0.02, 0.05, 3};
  VIBROIMPACT_EXPECT_THROW_WITH(v.validate(single), InvalidCase, "does not apply");
}

}  // namespace
}  // namespace vibroimpact
