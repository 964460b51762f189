// SPDX-License-Identifier: MIT
#pragma once
// Elastic supports of the frame: a multi-stage piecewise-linear spring with viscous damping.
// The spring force (positive = pushing the frame up, i.e. against positive-down w1) is
//   R(w1) = C1 w1 + sum_{i>=2} C_i * max(0, w1 - offset_i),
// w1 measured from the unstretched spring (so gravity gives the static deflection).
// A dual spring (paper section 1.3) is two stages: C1 from 0, C2 engaged beyond
// Delta = l1 - l2. Stage engagement is a kink: the simulator locates it as an event.
#include <array>
#include <cstddef>

namespace vibroimpact {

struct SpringStage {
  double stiffness_n_per_m = 0.0;  // extra stiffness this coil adds once engaged
  double offset_m = 0.0;           // frame displacement w1 where the coil engages
};

struct MultiStageSpring {
  static constexpr std::size_t kMaxStages = 8;
  double base_stiffness_n_per_m = 5.28e6;              // C1, always engaged
  std::array<SpringStage, kMaxStages> extra_stages{};  // stages 2..n, first `extra_count` used
  std::size_t extra_count = 0;
  double damping_n_s_per_m = 0.0;  // viscous support damping acting on dw1/dt

  double spring_force(double w1) const {
    double f = base_stiffness_n_per_m * w1;
    for (std::size_t i = 0; i < extra_count; ++i) {
      const double d = w1 - extra_stages[i].offset_m;
      if (d > 0.0) f += extra_stages[i].stiffness_n_per_m * d;
    }
    return f;
  }
  /// Spring force plus damping: the total force the supports carry, N.
  double support_force(double w1, double v1) const { return spring_force(w1) + damping_n_s_per_m * v1; }
  double potential_energy(double w1) const {
    double u = 0.5 * base_stiffness_n_per_m * w1 * w1;
    for (std::size_t i = 0; i < extra_count; ++i) {
      const double d = w1 - extra_stages[i].offset_m;
      if (d > 0.0) u += 0.5 * extra_stages[i].stiffness_n_per_m * d * d;
    }
    return u;
  }
};

inline MultiStageSpring linear_spring(double stiffness, double damping = 0.0) {
  MultiStageSpring s;
  s.base_stiffness_n_per_m = stiffness;
  s.damping_n_s_per_m = damping;
  return s;
}

inline MultiStageSpring dual_spring(double c1, double c2, double offset, double damping = 0.0) {
  MultiStageSpring s = linear_spring(c1, damping);
  s.extra_stages[0] = {c2, offset};
  s.extra_count = 1;
  return s;
}

}  // namespace vibroimpact
