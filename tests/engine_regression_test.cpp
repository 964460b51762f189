// SPDX-License-Identifier: MIT
// Regressions found by using the tool. Reference: geometry — the load can never be far inside
// the grid (penetrations are millimetres for k = 2e7 N/m and forces of ~1e5 N).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

TEST(EngineRegression, ReleaseThatTouchesZeroAndRecontactsNeverLetsTheLoadFallThrough) {
  // Dual springs (C2 = 6 C1, offset 30 mm), m2 = 4000 kg, 15.5 Hz: at t = 13.163 s the
  // Kelvin-Voigt force falls to zero and rises again at once while the surfaces still
  // overlap. The full step to the located release once put the force a hair above zero, so
  // the resumed-contact guard started on the wrong side and the load fell through the grid.
  Case c;
  c.support = dual_spring(5.28e6, 6.0 * 5.28e6, 0.030, 127680.0);
  c.load_mass = ConstantMass{4000.0};
  c.excitation.frequency_hz = 15.5;
  c.duration_s = 20.0;
  SimulateOptions so;
  so.output.sample_rate_hz = 1000.0;
  const SimulationResult r = simulate(c, so);
  ASSERT_EQ(r.status, RunStatus::Finished) << r.status_message;
  double deepest = 0.0;
  for (std::size_t i = 0; i < r.series.size(); ++i) deepest = std::max(deepest, r.series.w2_m[i] - r.series.w1_m[i]);
  EXPECT_LT(deepest, 0.02) << "the load penetrated " << deepest << " m into the grid";
  EXPECT_GT(r.impacts.size(), 250u);  // about one impact per period throughout
}

}  // namespace
}  // namespace vibroimpact
