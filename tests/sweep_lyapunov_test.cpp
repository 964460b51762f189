// SPDX-License-Identifier: MIT
// The largest Lyapunov exponent in sweeps: with regime.lyapunov_periods > 0 every irregular
// attractor of a sweep point carries it (the reference: a chaotic attractor's largest
// exponent is positive, as lyapunov_exponents() finds for this ball in lyapunov_test.cpp;
// a regular one gets none), it goes through the store exactly and
// into sweep.csv; with the default (0) it is not computed and the column holds nan. Old store
// lines without the field still read.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/output/study_output.hpp"
#include "vibroimpact/output/sweep_store.hpp"

namespace vibroimpact {
namespace {

/// A ball on a table moving as a sin(w t): rigid impacts, restitution 0.8, at Gamma = 2.5
/// chaotic (lyapunov_test.cpp); at Gamma = 0.8 the table's acceleration stays below g and
/// the ball, starting at rest on it, never leaves it (no impacts: a regular regime).
CaseFile bouncing_ball() {
  const double f = 10.0, w = 2.0 * std::numbers::pi * f;
  CaseFile file;
  Case& c = file.machine;
  c.name = "bouncing ball";
  c.load_mass = ConstantMass{1.0};
  c.contact = NewtonRestitutionContact{0.8, 1e-6};
  c.excitation.kind = ExcitationKind::PrescribedMotion;
  c.excitation.motion_amplitude_m = 2.5 * c.gravity_mps2 / (w * w);
  c.excitation.frequency_hz = f;
  return file;
}

SweepDefinition definition(const CaseFile& file, int lyapunov_periods) {
  const double w = 2.0 * std::numbers::pi * 10.0, g = file.machine.gravity_mps2;
  SweepDefinition def;
  def.axes.push_back(parse_sweep_axis(
      fmt::format("excitation.amplitude={},{}", 0.8 * g / (w * w), 2.5 * g / (w * w)), file));
  def.search.regime.min_transient_periods = 20;
  def.search.regime.max_transient_periods = 200;
  def.search.regime.analysis_periods = 8;
  def.search.regime.chaos_test_periods = 400;
  def.search.regime.lyapunov_periods = lyapunov_periods;
  def.search.starts.random_starts = 0;
  def.search.starts.continuation_step = 0.0;
  return def;
}

TEST(SweepLyapunov, IrregularAttractorsCarryTheLargestExponentWhenAskedFor) {
  const CaseFile file = bouncing_ball();
  const SweepDefinition def = definition(file, 200);
  const SweepPointResult regular = compute_sweep_point(file, def, 0).value();
  const SweepPointResult chaotic = compute_sweep_point(file, def, 1).value();
  ASSERT_FALSE(regular.attractors.empty());
  ASSERT_FALSE(chaotic.attractors.empty());
  for (const SweepAttractor& a : regular.attractors) {
    EXPECT_NE(a.regime, RegimeClass::Chaotic);
    EXPECT_TRUE(std::isnan(a.largest_lyapunov_per_s)) << to_string(a.regime) << ": not computed";
  }
  int irregular = 0;
  for (const SweepAttractor& a : chaotic.attractors) {
    if (a.regime != RegimeClass::Chaotic && a.regime != RegimeClass::QuasiPeriodic) continue;
    ++irregular;
    EXPECT_GT(a.largest_lyapunov_per_s, 1.0) << to_string(a.regime);  // 1/s, as lyapunov_test.cpp
  }
  ASSERT_GE(irregular, 1);

  // Through the store exactly, and into sweep.csv.
  SweepRecord record;
  record.point = chaotic;
  SweepRecord back;
  ASSERT_TRUE(parse_sweep_record_line(sweep_record_line(record), back));
  EXPECT_EQ(back.point->attractors[0].largest_lyapunov_per_s, chaotic.attractors[0].largest_lyapunov_per_s);
  SweepResults results = SweepResults::empty_for(def);
  results.points[0] = regular;
  results.points[1] = chaotic;
  const std::string csv = sweep_csv(def, results);
  // The exponent's column comes just before the last one (plausibility_warnings).
  EXPECT_NE(csv.find(",largest_lyapunov_per_s,plausibility_warnings\n"), std::string::npos) << csv.substr(0, 300);
  const std::string value = fmt::format("{}", chaotic.attractors[0].largest_lyapunov_per_s);
  EXPECT_NE(csv.find("," + value + ",none\n"), std::string::npos) << csv;
}

TEST(SweepLyapunov, OffByDefaultAndOldStoreLinesStillRead) {
  const CaseFile file = bouncing_ball();
  const SweepDefinition def = definition(file, SweepDefinition{}.search.regime.lyapunov_periods);
  EXPECT_EQ(def.search.regime.lyapunov_periods, 0);
  const SweepPointResult chaotic = compute_sweep_point(file, def, 1).value();
  ASSERT_FALSE(chaotic.attractors.empty());
  for (const SweepAttractor& a : chaotic.attractors) EXPECT_TRUE(std::isnan(a.largest_lyapunov_per_s));
  // A line as written before the field existed (its checksum recomputed over the same JSON).
  SweepRecord record;
  record.point = chaotic;
  std::string line = sweep_record_line(record);
  const std::string body = line.substr(0, line.size() - 19);
  const auto at = body.find(",\"lyapunov_per_s\":null");
  ASSERT_NE(at, std::string::npos) << body;
  const std::string old_body = body.substr(0, at) + body.substr(at + 22);
  const std::string old_line = fmt::format("{} #{:016x}\n", old_body, fnv1a64(old_body));
  SweepRecord back;
  ASSERT_TRUE(parse_sweep_record_line(old_line, back));
  EXPECT_TRUE(std::isnan(back.point->attractors[0].largest_lyapunov_per_s));
}

}  // namespace
}  // namespace vibroimpact
