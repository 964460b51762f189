// SPDX-License-Identifier: MIT
// Rainflow counting against ASTM E1049-85 (reapproved 2017), section 5.4.4 and its Fig. 6,
// the standard's worked example.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "vibroimpact/design/rainflow.hpp"

namespace vibroimpact {
namespace {

// ASTM E1049 Fig. 6(a): the load sequence A..I.
const std::vector<double> kE1049History = {-2, 1, -3, 5, -1, 3, -4, 4, -2};

TEST(RainflowCount, MatchesAstmE1049WorkedExample) {
  // Reference: ASTM E1049 Fig. 6(c), "Range (units): cycle counts":
  // 10: 0, 9: 0.5, 8: 1.0, 7: 0, 6: 0.5, 5: 0, 4: 1.5, 3: 0.5, 2: 0, 1: 0.
  const auto cycles = rainflow_count(kE1049History);
  const auto by_range = count_by_range(cycles);
  const std::vector<RangeCount> expected = {{3, 0.5}, {4, 1.5}, {6, 0.5}, {8, 1.0}, {9, 0.5}};
  ASSERT_EQ(by_range.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_DOUBLE_EQ(by_range[i].range, expected[i].range) << i;
    EXPECT_DOUBLE_EQ(by_range[i].count, expected[i].count) << i;
  }
  EXPECT_DOUBLE_EQ(total_cycles(cycles), 4.0);
}

TEST(RainflowCount, CyclesCarryTheStandardsPointsAndMeans) {
  // Reference: the E1049 5.4.4 procedure worked by hand on Fig. 6 (points A..I = 0..8):
  // half A-B, half B-C, full E-F, half C-D, then the residue D-G, G-H, H-I as halves.
  const auto cycles = rainflow_count(kE1049History);
  struct Expected {
    std::size_t a, b;
    double range, mean, count;
  };
  const std::vector<Expected> expected = {{0, 1, 3, -0.5, 0.5}, {1, 2, 4, -1.0, 0.5}, {4, 5, 4, 1.0, 1.0},
                                          {2, 3, 8, 1.0, 0.5},  {3, 6, 9, 0.5, 0.5},  {6, 7, 8, 0.0, 0.5},
                                          {7, 8, 6, 1.0, 0.5}};
  ASSERT_EQ(cycles.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(cycles[i].start, expected[i].a) << i;
    EXPECT_EQ(cycles[i].end, expected[i].b) << i;
    EXPECT_DOUBLE_EQ(cycles[i].range, expected[i].range) << i;
    EXPECT_DOUBLE_EQ(cycles[i].mean, expected[i].mean) << i;
    EXPECT_DOUBLE_EQ(cycles[i].count, expected[i].count) << i;
  }
}

TEST(RainflowCount, IntermediateSamplesAndPlateausDoNotChangeTheCount) {
  // The same E1049 history sampled densely (linear segments of 10 samples, a plateau at D)
  // must count exactly like its turning points.
  std::vector<double> dense;
  for (std::size_t i = 0; i + 1 < kE1049History.size(); ++i) {
    if (i == 3) dense.insert(dense.end(), 3, kE1049History[i]);
    for (int j = 0; j < 10; ++j)
      dense.push_back(kE1049History[i] + (kE1049History[i + 1] - kE1049History[i]) * j / 10.0);
  }
  dense.push_back(kE1049History.back());
  const auto a = count_by_range(rainflow_count(kE1049History));
  const auto b = count_by_range(rainflow_count(dense), 1e-9);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].range, b[i].range, 1e-12);
    EXPECT_DOUBLE_EQ(a[i].count, b[i].count);
  }
}

TEST(RainflowCount, SineGivesOneFullCyclePerPeriod) {
  // Reference: a pure sine of amplitude 2 over 10 periods, starting and ending at a peak,
  // is 10 reversals of range 4: 9 full cycles from the interior plus two half cycles.
  std::vector<double> x;
  const int n = 10 * 200;
  for (int i = 0; i <= n; ++i) x.push_back(2.0 * std::cos(2.0 * std::numbers::pi * i / 200.0));
  const auto cycles = rainflow_count(x);
  EXPECT_NEAR(total_cycles(cycles), 10.0, 1e-12);
  for (const auto& c : cycles) EXPECT_NEAR(c.range, 4.0, 1e-9);
}

TEST(RainflowCount, HysteresisRemovesSmallRipple) {
  // Ripple of 0.1 on a big triangle: with hysteresis 0.5 only the big reversals are left.
  const std::vector<double> x = {0, 5, 4.9, 5.0, 0, 0.1, 0, 5};
  EXPECT_GT(rainflow_count(x).size(), 3u);
  const auto cycles = rainflow_count(x, 0.5);
  EXPECT_EQ(turning_point_indices(x, 0.5).size(), 4u);
  EXPECT_NEAR(total_cycles(cycles), 1.5, 1e-12);
  for (const auto& c : cycles) EXPECT_NEAR(c.range, 5.0, 1e-12);
}

TEST(RainflowCount, DegenerateHistories) {
  EXPECT_TRUE(rainflow_count(std::vector<double>{}).empty());
  EXPECT_TRUE(rainflow_count(std::vector<double>{1.0}).empty());
  EXPECT_TRUE(rainflow_count(std::vector<double>{2.0, 2.0, 2.0}).empty());
  const auto one = rainflow_count(std::vector<double>{0.0, NAN, 3.0});
  ASSERT_EQ(one.size(), 1u);
  EXPECT_DOUBLE_EQ(one[0].range, 3.0);
  EXPECT_DOUBLE_EQ(one[0].count, 0.5);
  EXPECT_THROW(rainflow_count(std::vector<double>{0.0, 1.0}, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace vibroimpact
