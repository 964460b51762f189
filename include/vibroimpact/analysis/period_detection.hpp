// SPDX-License-Identifier: MIT
#pragma once
// Multiplicity of a stroboscopic (Poincare) sequence: the smallest k such that the sequence
// repeats with lag k. Two tests:
//  - Repeat:            max_n |x_n - x_{n-k}|                 <= tolerance   (frozen parameters)
//  - DriftCompensated:  max_n |x_n - 2 x_{n-k} + x_{n-2k}|    <= tolerance
//    A period-k sequence that drifts slowly (the load mass changes) has a vanishing second
//    difference at lag k while its first difference does not, so a slow drift is not taken
//    for a change of regime. Distances are the scaled max-norm of StroboscopicPoint.
#include <cstddef>
#include <optional>
#include <vector>

#include "vibroimpact/simulation/machine_state.hpp"

namespace vibroimpact {

/// One stroboscopic sample reduced to what classification compares: w1, v1, w2, v2 (SI).
struct StroboscopicPoint {
  double w1 = 0.0, v1 = 0.0, w2 = 0.0, v2 = 0.0;
};

/// The stroboscopic point of a machine state.
inline StroboscopicPoint stroboscopic_point(const MachineState& s) { return {s.x[kW1], s.x[kV1], s.x[kW2], s.x[kV2]}; }

enum class PeriodTest { Repeat, DriftCompensated };
const char* to_string(PeriodTest t);

/// Scales that make displacements and velocities comparable: |dw| / length + |dv| / velocity.
struct PointScale {
  double length_m = 1e-3;
  double velocity_mps = 0.1;
};

double scaled_distance(const StroboscopicPoint& a, const StroboscopicPoint& b, const PointScale& s);

/// Scale from the spread of the samples (range of w1, w2 and v1, v2), floored so that a
/// motionless sequence is not divided by zero.
PointScale scale_of(const std::vector<StroboscopicPoint>& points, double omega_rad_s);

/// Samples that must repeat at lag k when no window is given: two cycles, and at least 12
/// (a shorter window lets a slowly decaying alternation pass lag 2 before lag 1 settles).
inline std::size_t default_settle_window(int k) { return 2 * static_cast<std::size_t>(k < 6 ? 6 : k); }

/// Smallest k in [1, max_k] for which the last `window` samples (0: default_settle_window(k))
/// satisfy the test, or nullopt.
/// Needs window + k (Repeat) or window + 2k (DriftCompensated) samples.
std::optional<int> detect_multiplicity(const std::vector<StroboscopicPoint>& points, int max_k, std::size_t window,
                                       double tolerance, PeriodTest test, const PointScale& scale);

/// Smallest k in [1, residuals.size()] whose residual (residuals[k - 1]) is within tolerance.
std::optional<int> smallest_lag_within(const std::vector<double>& residuals, double tolerance);

/// period_residual for every lag 1..max_k (one pass serves several tolerances).
std::vector<double> period_residuals(const std::vector<StroboscopicPoint>& points, int max_k, std::size_t window,
                                     PeriodTest test, const PointScale& scale);

/// The residual of the test at lag k over the last `window` samples (0: the default), or
/// infinity when there are too few samples.
double period_residual(const std::vector<StroboscopicPoint>& points, int k, std::size_t window, PeriodTest test,
                       const PointScale& scale);

}  // namespace vibroimpact
