// SPDX-License-Identifier: MIT
#pragma once
// The classic fixed-step 4th-order Runge-Kutta method (the paper's integrator), with a cubic
// Hermite dense output from the end-point values and derivatives (3rd-order accurate, enough
// for event location at the method's own accuracy). Kept for comparison, not the default.
#include "vibroimpact/integration/dormand_prince.hpp"

namespace vibroimpact {

template <std::size_t N>
struct HermiteDense {
  double t0 = 0.0, h = 0.0, t_end = 0.0;  // t_end < t0 + h when cut at an event
  Vector<N> x0{}, f0{}, x1{}, f1{};
  double t1() const { return t_end; }
  void truncate(double t) { t_end = t; }
  void evaluate(double t, Vector<N>& x) const {
    const double s = h != 0.0 ? (t - t0) / h : 0.0;
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    for (std::size_t i = 0; i < N; ++i) x[i] = h00 * x0[i] + h10 * h * f0[i] + h01 * x1[i] + h11 * h * f1[i];
  }
};

template <std::size_t N>
class RungeKutta4 {
 public:
  static constexpr int kOrder = 4;
  static constexpr bool kAdaptive = false;
  using Dense = HermiteDense<N>;

  template <class System>
  void step(const System& system, double t, const Vector<N>& x, const Vector<N>& dxdt, double h, Vector<N>& x_new,
            Vector<N>& dxdt_new, Vector<N>& error) {
    Vector<N> y, k2, k3, k4;
    for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + 0.5 * h * dxdt[i];
    system.derivative(t + 0.5 * h, y, k2);
    for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + 0.5 * h * k2[i];
    system.derivative(t + 0.5 * h, y, k3);
    for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + h * k3[i];
    system.derivative(t + h, y, k4);
    for (std::size_t i = 0; i < N; ++i) {
      x_new[i] = x[i] + h / 6.0 * (dxdt[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      error[i] = 0.0;
    }
    system.derivative(t + h, x_new, dxdt_new);
    last_t_ = t;
    last_h_ = h;
  }

  void dense(const Vector<N>& x, const Vector<N>& dxdt, const Vector<N>& x_new, const Vector<N>& dxdt_new,
             Dense& out) const {
    out.t0 = last_t_;
    out.h = last_h_;
    out.t_end = last_t_ + last_h_;
    out.x0 = x;
    out.f0 = dxdt;
    out.x1 = x_new;
    out.f1 = dxdt_new;
  }

 private:
  double last_t_ = 0.0, last_h_ = 0.0;
};

}  // namespace vibroimpact
