// SPDX-License-Identifier: MIT
#pragma once
// Dormand-Prince 5(4) embedded Runge-Kutta stepper with the 4th-order continuous extension
// (Hairer, Norsett & Wanner, Solving ODEs I, section II.5-6). FSAL: the last stage is the
// derivative at the step end and is reused as the first stage of the next step.
// Fixed-size state (std::array): no heap allocation anywhere.
#include <array>
#include <cmath>
#include <cstddef>

namespace vibroimpact {

template <std::size_t N>
using Vector = std::array<double, N>;

/// Dense output over one accepted step [t0, t0 + h]: x(t0 + theta h), theta in [0, 1].
/// The interval it is used on may end earlier (t_end < t0 + h, when the step is cut at an
/// event); the interpolant itself always keeps the full step's scale h.
template <std::size_t N>
struct DormandPrinceDense {
  double t0 = 0.0, h = 0.0, t_end = 0.0;
  std::array<Vector<N>, 5> r{};  // rcont1..5 of Hairer's dopri5

  double t1() const { return t_end; }
  void truncate(double t) { t_end = t; }
  void evaluate(double t, Vector<N>& x) const {
    const double theta = h != 0.0 ? (t - t0) / h : 0.0;
    const double theta1 = 1.0 - theta;
    for (std::size_t i = 0; i < N; ++i)
      x[i] = r[0][i] + theta * (r[1][i] + theta1 * (r[2][i] + theta * (r[3][i] + theta1 * r[4][i])));
  }
};

template <std::size_t N>
class DormandPrince54 {
 public:
  static constexpr int kOrder = 5;
  static constexpr int kErrorOrder = 4;
  static constexpr bool kAdaptive = true;
  using Dense = DormandPrinceDense<N>;

  /// Takes one step of size h from (t, x) whose derivative is dxdt. Writes the 5th-order
  /// solution to x_new, its derivative to dxdt_new (FSAL) and the embedded error estimate.
  template <class System>
  void step(const System& system, double t, const Vector<N>& x, const Vector<N>& dxdt, double h, Vector<N>& x_new,
            Vector<N>& dxdt_new, Vector<N>& error) {
    constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
    constexpr double a21 = 1.0 / 5;
    constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
    constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
    constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
    constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                     a65 = -5103.0 / 18656;
    constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784, a76 = 11.0 / 84;
    constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                     e7 = -1.0 / 40;
    const Vector<N>& k1 = dxdt;
    Vector<N> y;
    for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + h * a21 * k1[i];
    system.derivative(t + c2 * h, y, k2_);
    for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + h * (a31 * k1[i] + a32 * k2_[i]);
    system.derivative(t + c3 * h, y, k3_);
    for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + h * (a41 * k1[i] + a42 * k2_[i] + a43 * k3_[i]);
    system.derivative(t + c4 * h, y, k4_);
    for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + h * (a51 * k1[i] + a52 * k2_[i] + a53 * k3_[i] + a54 * k4_[i]);
    system.derivative(t + c5 * h, y, k5_);
    for (std::size_t i = 0; i < N; ++i)
      y[i] = x[i] + h * (a61 * k1[i] + a62 * k2_[i] + a63 * k3_[i] + a64 * k4_[i] + a65 * k5_[i]);
    system.derivative(t + h, y, k6_);
    for (std::size_t i = 0; i < N; ++i)
      x_new[i] = x[i] + h * (a71 * k1[i] + a73 * k3_[i] + a74 * k4_[i] + a75 * k5_[i] + a76 * k6_[i]);
    system.derivative(t + h, x_new, dxdt_new);
    for (std::size_t i = 0; i < N; ++i)
      error[i] = h * (e1 * k1[i] + e3 * k3_[i] + e4 * k4_[i] + e5 * k5_[i] + e6 * k6_[i] + e7 * dxdt_new[i]);
    last_t_ = t;
    last_h_ = h;
  }

  /// Dense output of the last step (call after step(), before the next one).
  void dense(const Vector<N>& x, const Vector<N>& dxdt, const Vector<N>& x_new, const Vector<N>& dxdt_new,
             Dense& out) const {
    constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                     d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                     d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
    const double h = last_h_;
    out.t0 = last_t_;
    out.h = h;
    out.t_end = last_t_ + h;
    for (std::size_t i = 0; i < N; ++i) {
      const double dy = x_new[i] - x[i];
      const double bspl = h * dxdt[i] - dy;
      out.r[0][i] = x[i];
      out.r[1][i] = dy;
      out.r[2][i] = bspl;
      out.r[3][i] = dy - h * dxdt_new[i] - bspl;
      out.r[4][i] = h * (d1 * dxdt[i] + d3 * k3_[i] + d4 * k4_[i] + d5 * k5_[i] + d6 * k6_[i] + d7 * dxdt_new[i]);
    }
  }

 private:
  Vector<N> k2_{}, k3_{}, k4_{}, k5_{}, k6_{};
  double last_t_ = 0.0, last_h_ = 0.0;
};

}  // namespace vibroimpact
