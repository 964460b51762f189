// SPDX-License-Identifier: MIT
// Basquin S-N curve and Miner's rule against hand computations.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "support/test_helpers.hpp"
#include "vibroimpact/design/fatigue_damage.hpp"
#include "vibroimpact/errors.hpp"

namespace vibroimpact {
namespace {

BasquinCurve test_curve() {
  BasquinCurve c;
  c.component = "springs";
  c.reference_range = 100.0;
  c.reference_cycles = 1e6;
  c.exponent = 3.0;
  return c;
}

TEST(BasquinCurve, CyclesToFailureByHand) {
  // N(S) = N_ref (S_ref / S)^m: N(200) = 1e6 * 0.5^3 = 125000; N(50) = 8e6.
  BasquinCurve c = test_curve();
  EXPECT_DOUBLE_EQ(c.cycles_to_failure(100.0), 1e6);
  EXPECT_DOUBLE_EQ(c.cycles_to_failure(200.0), 125000.0);
  EXPECT_DOUBLE_EQ(c.cycles_to_failure(50.0), 8e6);
  c.endurance_range = 60.0;
  EXPECT_EQ(c.cycles_to_failure(50.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(c.cycles_to_failure(0.0), std::numeric_limits<double>::infinity());
}

TEST(MinerDamage, MatchesHandComputation) {
  // Hand computation: 1000 cycles at 200 -> 1000 / 125000 = 0.008; 2 half cycles (= 1 cycle)
  // at 100 -> 1 / 1e6; 500 cycles at 50 are under the endurance range 60 -> 0.
  // D = 0.008 + 1e-6 = 0.008001.
  BasquinCurve c = test_curve();
  c.endurance_range = 60.0;
  const std::vector<RainflowCycle> cycles = {
      {200.0, 0.0, 1.0, 0, 0}, {100.0, 0.0, 0.5, 0, 0}, {100.0, 0.0, 0.5, 0, 0}, {50.0, 0.0, 1.0, 0, 0}};
  std::vector<RainflowCycle> many;
  for (int i = 0; i < 1000; ++i) many.push_back(cycles[0]);
  many.push_back(cycles[1]);
  many.push_back(cycles[2]);
  for (int i = 0; i < 500; ++i) many.push_back(cycles[3]);
  const FatigueDamage d = miner_damage(many, c);
  EXPECT_TRUE(testing::near_relative(d.damage, 0.008001, 1e-12));
  EXPECT_DOUBLE_EQ(d.cycles, 1501.0);
  EXPECT_DOUBLE_EQ(d.damaging_cycles, 1001.0);
  EXPECT_DOUBLE_EQ(d.largest_range, 200.0);
  EXPECT_EQ(d.component, "springs");
}

TEST(MinerDamage, StressScalingAndGoodmanByHand) {
  // Load range 2 kN with 0.1 Pa/N -> S = 200 Pa; mean load 500 N -> S_mean = 50 Pa; with
  // S_u = 200 Pa Goodman gives S_eq = 200 / (1 - 50/200) = 266.67 Pa and
  // N = 1e6 (100 / 266.67)^3 = 52734.375; 1000 cycles -> D = 0.0189630...
  BasquinCurve c = test_curve();
  c.stress_per_load = 0.1;
  c.ultimate_mean = 200.0;
  std::vector<RainflowCycle> cycles(1000, RainflowCycle{2000.0, 500.0, 1.0, 0, 0});
  const FatigueDamage d = miner_damage(cycles, c);
  EXPECT_TRUE(testing::near_relative(d.damage, 1000.0 / 52734.375, 1e-12));
  // A negative (compressive) mean is not corrected.
  std::vector<RainflowCycle> compressive(1000, RainflowCycle{2000.0, -500.0, 1.0, 0, 0});
  EXPECT_TRUE(testing::near_relative(miner_damage(compressive, c).damage, 0.008, 1e-12));
}

TEST(MinerDamage, FromARainflowCountOfAHistory) {
  // E1049 history scaled by 100: ranges 300 (0.5), 400 (1.5), 600 (0.5), 800 (1), 900 (0.5).
  // D = sum n / (1e6 (100/S)^3) = (0.5*27 + 1.5*64 + 0.5*216 + 512 + 0.5*729) / 1e6 = 1.094e-3.
  const std::vector<double> h = {-200, 100, -300, 500, -100, 300, -400, 400, -200};
  const FatigueDamage d = miner_damage(rainflow_count(h), test_curve());
  EXPECT_TRUE(testing::near_relative(d.damage, (0.5 * 27 + 1.5 * 64 + 0.5 * 216 + 512 + 0.5 * 729) / 1e6, 1e-12));
}

TEST(BasquinCurve, ValidateNamesTheField) {
  BasquinCurve c = test_curve();
  c.exponent = 0.0;
  VIBROIMPACT_EXPECT_THROW_WITH(c.validate(), InvalidCase, "fatigue.springs.exponent");
  c = test_curve();
  c.reference_range = -1.0;
  VIBROIMPACT_EXPECT_THROW_WITH(miner_damage({}, c), InvalidCase, "reference_range");
}

}  // namespace
}  // namespace vibroimpact
