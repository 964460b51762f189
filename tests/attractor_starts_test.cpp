// SPDX-License-Identifier: MIT
// The random starts of the attractor search are physical states of the machine they start.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

constexpr double kG = 9.81;

/// Bouncing ball (rigid Newton impact, restitution e) on a table with prescribed motion of
/// normalised acceleration Gamma = a omega^2 / g at 10 Hz.
Case bouncing_ball(double restitution, double gamma) {
  Case c;
  c.name = "bouncing ball";
  c.load_mass = ConstantMass{1.0};
  c.contact = NewtonRestitutionContact{restitution, 1e-4};
  c.support = linear_spring(0.0, 0.0);
  c.excitation.kind = ExcitationKind::PrescribedMotion;
  c.excitation.frequency_hz = 10.0;
  const double omega = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
  c.excitation.motion_amplitude_m = gamma * kG / (omega * omega);
  return c;
}

// Reference: the definition of a valid start. Under a prescribed drive the frame position
// and velocity at t = 0 are those of the prescribed motion w1 = a sin(phi) (excitation.hpp),
// and a load on or above the grid has penetration w2 - w1 <= the static one (0 for a rigid
// contact). The old draw (w2 relative to a random w1, then w1 reset) broke the second.
TEST(InitialStates, PrescribedDriveNeverStartsTheLoadInsideTheGrid) {
  for (double phase : {0.0, 1.0, 2.5}) {
    Case c = bouncing_ball(0.5, 3.0);
    c.excitation.phase_rad = phase;
    InitialConditionSet set;
    set.random_starts = 400;
    set.displacement_box_m = 5e-3;
    set.velocity_box_mps = 0.2;
    const std::vector<MachineState> states = initial_states(c, set);
    ASSERT_EQ(states.size(), 402u);
    for (const MachineState& s : states) {
      EXPECT_LE(s.x[kW2] - s.x[kW1], 1e-15) << "load inside the grid at phase " << phase;
      EXPECT_DOUBLE_EQ(s.x[kW1], c.excitation.prescribed_position(0.0));
      EXPECT_DOUBLE_EQ(s.x[kV1], c.excitation.prescribed_velocity(0.0));
    }
  }
}

// Reference: the static equilibrium (model/case.hpp: contact force = m2 g). With a free frame
// the load of a soft contact starts at most at its static penetration m2 g / k below the
// grid's surface, whatever the frame's random displacement.
TEST(InitialStates, ForceDriveKeepsTheLoadAtMostAtTheStaticPenetration) {
  Case c;  // the paper's machine: Kelvin-Voigt contact k = 2e7 N/m, m2 = 5000 kg
  InitialConditionSet set;
  set.random_starts = 200;
  const double static_penetration = 5000.0 * c.gravity_mps2 / 2e7;
  for (const MachineState& s : initial_states(c, set))
    EXPECT_LE(s.x[kW2] - s.x[kW1], static_penetration * (1.0 + 1e-9));
}

// Reference: a ball resting on or thrown above a table cannot escape: its energy is bounded
// by the table's work (restitution < 1), so no start of a bouncing ball may diverge.
TEST(InitialStates, BouncingBallSearchHasNoDivergedShare) {
  const Case c = bouncing_ball(0.5, 2.0);
  AttractorSearchOptions o;
  o.starts.random_starts = 10;
  o.starts.velocity_box_mps = 0.2;
  o.regime.max_transient_periods = 120;
  o.regime.chaos_test_periods = 0;
  o.regime.record_portrait = false;
  o.threads = 2;
  const AttractorSearch search = find_attractors(c, o);
  for (const Attractor& a : search.attractors) EXPECT_NE(a.report.regime, RegimeClass::Diverged) << a.report.detail;
}

// Reference: issue 13's observation, independent of the search: at the nominal point of
// examples/paper_dual_spring.toml (offset 30 mm, C2 = 6 C1, 16 Hz) a downward frequency sweep
// lands on a second k = 3 attractor (Fmax 125.2 kN) besides the one every start near the
// static equilibrium reaches (140.8 kN), and a 6000 s run from there stays on it. The default
// search (zero, static equilibrium, 2 random starts, continuation starts) must find both.
// Fmax of the second is 125.2 kN once settled; the default transient budget leaves it within
// 1 %. The coverage is the closed form (1 - p)^n of its 2 random starts.
TEST(AttractorCoverage, DualSpringNominalPointFindsBothThirdSubharmonics) {
  const CaseFile file = read_case_file(std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml");
  AttractorSearchOptions o;
  o.regime.solver = file.solver;
  o.threads = 2;
  const AttractorSearch search = find_attractors(file.machine, o);
  std::vector<double> k3_forces;
  for (const Attractor& a : search.attractors)
    if (a.report.regime == RegimeClass::Periodic && a.report.multiplicity == 3)
      k3_forces.push_back(a.report.max_impact_force_n);
  ASSERT_EQ(k3_forces.size(), 2u);
  EXPECT_NEAR(k3_forces[0], 125.2e3, 0.01 * 125.2e3);
  EXPECT_NEAR(k3_forces[1], 140.8e3, 0.001 * 140.8e3);
  EXPECT_EQ(search.coverage.random_starts, 2);
  EXPECT_DOUBLE_EQ(search.coverage.miss_probability, 0.95 * 0.95);
  EXPECT_NEAR(search.coverage.share_found_at_95, 1.0 - std::sqrt(0.05), 1e-15);
  EXPECT_GE(search.coverage.found_by_continuation_only, 1);
}

// Reference: the estimators' definitions. 40 random starts of a machine with one attractor:
// nothing is seen once (Good-Turing 0), and a 5 % basin is missed with probability 0.95^40.
TEST(AttractorCoverage, OneAttractorHasNoSingletons) {
  Case c;  // the paper's machine, linear supports: one harmonic regime
  AttractorSearchOptions o;
  o.starts.random_starts = 40;
  o.starts.continuation_step = 0.0;
  o.regime.chaos_test_periods = 0;
  o.regime.record_portrait = false;
  o.threads = 2;
  const AttractorSearch search = find_attractors(c, o);
  ASSERT_EQ(search.attractors.size(), 1u);
  EXPECT_EQ(search.starts, 42);
  EXPECT_EQ(search.coverage.singletons, 0);
  EXPECT_EQ(search.coverage.unseen_share_estimate, 0.0);
  EXPECT_NEAR(search.coverage.miss_probability, std::pow(0.95, 40), 1e-15);
}

// Reference: the definition (sweep.hpp): the shares of the subharmonic (k >= 2) and irregular
// attractors add up; harmonic, impact-free and diverged ones do not count.
TEST(BasinStability, DangerousShareSumsSubharmonicAndIrregularBasins) {
  SweepPointResult p;
  const auto add = [&](RegimeClass c, int k, double share) {
    SweepAttractor a;
    a.regime = c;
    a.multiplicity = k;
    a.basin_share = share;
    p.attractors.push_back(a);
  };
  add(RegimeClass::Periodic, 1, 0.4);
  add(RegimeClass::Periodic, 3, 0.25);
  add(RegimeClass::Chaotic, 0, 0.125);
  add(RegimeClass::NoImpacts, 1, 0.125);
  add(RegimeClass::Diverged, 0, 0.1);
  EXPECT_DOUBLE_EQ(dangerous_basin_share(p), 0.375);
}

}  // namespace
}  // namespace vibroimpact
