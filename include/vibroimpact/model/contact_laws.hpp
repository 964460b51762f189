// SPDX-License-Identifier: MIT
#pragma once
// Contact (impact) force laws between the frame's grid and the load.
//
// Sign convention (docs/model.md): coordinates w1 (frame) and w2 (load) point DOWN.
// The load rests on top of the grid, so the load penetrates the grid when it moves down
// relative to the frame:   penetration  delta = w2 - w1  (> 0 in contact),
//                          rate         delta_dot = v2 - v1.
// The paper's approach is zeta = w1 - w2 = -delta; a paper coefficient alpha_pk maps to ours
// as alpha_pk(ours) = (-1)^(p+k) alpha_pk(paper).
// The contact force F >= 0 pushes the frame down and the load up (eq. 3 of the paper).
// Soft laws are unilateral: contact begins when delta crosses 0 upward; the force is the law's
// raw value while it is positive; the force pulse ends (release) when the raw force falls to
// zero, after which the bodies fly apart until delta crosses 0 upward again.
#include <array>
#include <cmath>
#include <variant>

namespace vibroimpact {

/// The paper's Taylor series (eq. 2) in our sign convention:
///   F(delta, delta_dot) = sum_{p,k} alpha[p][k] * delta^p * delta_dot^k,   p + k <= 3.
/// alpha[p][k] has units N / (m^p (m/s)^k). Terms with k = 0 are the elastic (conservative)
/// part; terms with k >= 1 dissipate (their power is the mass law's N).
struct TaylorSeriesContact {
  static constexpr int kMaxOrder = 3;
  std::array<std::array<double, kMaxOrder + 1>, kMaxOrder + 1> alpha{};  // alpha[p][k]

  double force(double delta, double delta_dot) const {
    double sum = 0.0, dp = 1.0;
    for (int p = 0; p <= kMaxOrder; ++p) {
      double vk = 1.0;
      for (int k = 0; p + k <= kMaxOrder; ++k) {
        sum += alpha[p][k] * dp * vk;
        vk *= delta_dot;
      }
      dp *= delta;
    }
    return sum;
  }
  double elastic_force(double delta) const {
    double sum = 0.0, dp = 1.0;
    for (int p = 0; p <= kMaxOrder; ++p) {
      sum += alpha[p][0] * dp;
      dp *= delta;
    }
    return sum;
  }
  /// U(delta) = integral_0^delta of the elastic force, J.
  double elastic_energy(double delta) const {
    double sum = 0.0, dp = delta;
    for (int p = 0; p <= kMaxOrder; ++p) {
      sum += alpha[p][0] * dp / (p + 1);
      dp *= delta;
    }
    return sum;
  }
};

/// Kelvin-Voigt spring-dashpot: F = k delta + c delta_dot.
struct KelvinVoigtContact {
  double stiffness_n_per_m = 2e7;
  double damping_n_s_per_m = 127680.0;
  double force(double delta, double delta_dot) const {
    return stiffness_n_per_m * delta + damping_n_s_per_m * delta_dot;
  }
  double elastic_force(double delta) const { return stiffness_n_per_m * delta; }
  double elastic_energy(double delta) const { return 0.5 * stiffness_n_per_m * delta * delta; }
};

/// Hunt-Crossley: F = k delta^n (1 + lambda delta_dot), lambda in s/m.
struct HuntCrossleyContact {
  double stiffness = 1e9;       // N / m^n
  double exponent = 1.5;        // n, dimensionless
  double lambda_s_per_m = 0.2;  // damping factor lambda, s/m
  double force(double delta, double delta_dot) const {
    return elastic_force(delta) * (1.0 + lambda_s_per_m * delta_dot);
  }
  double elastic_force(double delta) const { return delta > 0.0 ? stiffness * std::pow(delta, exponent) : 0.0; }
  double elastic_energy(double delta) const {
    return delta > 0.0 ? stiffness * std::pow(delta, exponent + 1.0) / (exponent + 1.0) : 0.0;
  }
};

/// Hertz (elastic, no dissipation): F = k delta^1.5.
struct HertzContact {
  double stiffness = 1e9;  // N / m^1.5
  double force(double delta, double /*delta_dot*/) const { return elastic_force(delta); }
  double elastic_force(double delta) const { return delta > 0.0 ? stiffness * delta * std::sqrt(delta) : 0.0; }
  double elastic_energy(double delta) const {
    return delta > 0.0 ? 0.4 * stiffness * delta * delta * std::sqrt(delta) : 0.0;
  }
};

/// Rigid impact with Newton's coefficient of restitution e: at an impact the relative
/// velocity reverses, delta_dot+ = -e delta_dot-, momentum of the two bodies is conserved
/// (frame driven kinematically: frame velocity unchanged). Impacts slower than
/// sticking_velocity (m/s) end in sticking: the load moves with the frame until the
/// constraint force would turn negative. This also ends chattering sequences.
struct NewtonRestitutionContact {
  double restitution = 0.5;             // e in [0, 1]
  double sticking_velocity_mps = 1e-4;  // below this relative impact velocity the load sticks
};

using ContactLaw =
    std::variant<TaylorSeriesContact, KelvinVoigtContact, HuntCrossleyContact, HertzContact, NewtonRestitutionContact>;

template <class Law>
inline constexpr bool is_rigid_contact_v = std::is_same_v<Law, NewtonRestitutionContact>;

}  // namespace vibroimpact
