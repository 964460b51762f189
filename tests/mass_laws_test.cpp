// SPDX-License-Identifier: MIT
// Mass laws. Reference: the closed forms of the paper, eq. (4)-(5) and the linear law
// m2(t) = m2^0 (1 - t/tau) + m2^k with m2^0 = m_initial - m_final (docs/mass_laws.md).
#include "vibroimpact/model/mass_laws.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace vibroimpact {
namespace {

TEST(LinearMassLoss, MatchesThePaperFormulaAndHoldsTheFinalMass) {
  const MassLaw law = LinearMassLoss{5000.0, 2500.0, 120.0};
  for (double t : {0.0, 30.0, 60.0, 119.0}) {
    const double paper = (5000.0 - 2500.0) * (1.0 - t / 120.0) + 2500.0;
    EXPECT_NEAR(prescribed_mass(law, t), paper, 1e-9) << t;
    EXPECT_DOUBLE_EQ(prescribed_mass_rate(law, t), -2500.0 / 120.0);
  }
  EXPECT_DOUBLE_EQ(prescribed_mass(law, 200.0), 2500.0);
  EXPECT_DOUBLE_EQ(prescribed_mass_rate(law, 120.0), 0.0);
  EXPECT_DOUBLE_EQ(initial_mass(law), 5000.0);
  EXPECT_DOUBLE_EQ(final_mass(law), 2500.0);
  EXPECT_EQ(mass_law_breakpoints(law), std::vector<double>{120.0});
  EXPECT_FALSE(mass_is_state(law));
}

TEST(PiecewiseLinearMassLoss, MatchesEquations4And5) {
  const MassLaw law = PiecewiseLinearMassLoss{5000.0, 20.0, 3500.0, 2500.0, 120.0};
  EXPECT_DOUBLE_EQ(prescribed_mass(law, 10.0), 4250.0);  // eq. (4)
  EXPECT_DOUBLE_EQ(prescribed_mass(law, 20.0), 3500.0);
  EXPECT_DOUBLE_EQ(prescribed_mass(law, 70.0), 3500.0 - 1000.0 * 0.5);  // eq. (5)
  EXPECT_DOUBLE_EQ(prescribed_mass_rate(law, 19.9), -75.0);
  EXPECT_DOUBLE_EQ(prescribed_mass_rate(law, 20.0), -10.0);  // right derivative at the kink
  EXPECT_DOUBLE_EQ(prescribed_mass(law, 130.0), 2500.0);
  EXPECT_EQ(mass_law_breakpoints(law), (std::vector<double>{20.0, 120.0}));
}

TEST(TabulatedMass, InterpolatesLinearlyAndHoldsOutside) {
  const MassLaw law = TabulatedMass{{1.0, 3.0, 5.0}, {5000.0, 4000.0, 3800.0}};
  EXPECT_DOUBLE_EQ(prescribed_mass(law, 0.0), 5000.0);
  EXPECT_DOUBLE_EQ(prescribed_mass(law, 2.0), 4500.0);
  EXPECT_DOUBLE_EQ(prescribed_mass(law, 4.0), 3900.0);
  EXPECT_DOUBLE_EQ(prescribed_mass(law, 9.0), 3800.0);
  EXPECT_DOUBLE_EQ(prescribed_mass_rate(law, 2.0), -500.0);
  EXPECT_DOUBLE_EQ(prescribed_mass_rate(law, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(prescribed_mass_rate(law, 5.0), 0.0);
  EXPECT_DOUBLE_EQ(initial_mass(law), 5000.0);
  EXPECT_DOUBLE_EQ(final_mass(law), 3800.0);
  EXPECT_EQ(mass_law_breakpoints(law), (std::vector<double>{1.0, 3.0, 5.0}));
}

TEST(EnergyDissipationMassLaw, IsAStateAndHasNoPrescribedMass) {
  const MassLaw law = EnergyDissipationMassLaw{5000.0, 2500.0, 1e-5};
  EXPECT_TRUE(mass_is_state(law));
  EXPECT_DOUBLE_EQ(initial_mass(law), 5000.0);
  EXPECT_DOUBLE_EQ(final_mass(law), 2500.0);
  EXPECT_THROW(prescribed_mass(law, 1.0), std::logic_error);
  EXPECT_TRUE(mass_law_breakpoints(law).empty());
}

TEST(ConstantMass, IsConstant) {
  const MassLaw law = ConstantMass{5000.0};
  EXPECT_DOUBLE_EQ(prescribed_mass(law, 7.0), 5000.0);
  EXPECT_DOUBLE_EQ(prescribed_mass_rate(law, 7.0), 0.0);
  EXPECT_DOUBLE_EQ(final_mass(law), 5000.0);
}

}  // namespace
}  // namespace vibroimpact
