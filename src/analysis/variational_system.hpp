// SPDX-License-Identifier: MIT
#pragma once
// The machine's hybrid system extended by its variational equations, for integrate_hybrid():
// the state is (x, Phi), x the machine state (machine_state.hpp) and Phi = dx(t)/dx(t0) its
// 6 x 6 sensitivity to the start, row-major.
//
//   inside a mode:     x' = f_m(t, x),   Phi' = D_x f_m(t, x) Phi
//   at a mode switch:  Phi+ = S Phi-,    S = D_R + (f+ - D_R f- - dR/dt) n^T / (n . f- + dg/dt)
//
// S is the saltation (jump) matrix of the switch (Leine & Nijmeijer, Dynamics and Bifurcations
// of Non-Smooth Mechanical Systems, 2004, section 7.1; di Bernardo et al., Piecewise-smooth
// Dynamical Systems, 2008, section 2.5): g the guard that fired, n = D_x g its gradient, R the
// reset (x+ = R(t, x-)), D_R its Jacobian, f- the field of the old mode before the reset and f+
// that of the new mode after it. Every switch of MachineSystem goes through it: contact onset
// and release, rigid impacts (restitution reset), stick start and release, spring-stage
// crossings, the mass floor and mass-law breakpoints (a time guard: n = 0, S = D_R).
//
// D_x f, n, D_R and dR/dt are central differences of the machine's own functions (its
// derivative, guard and on_guard), which keeps this exact for every contact law and mode
// without a second, hand-derived model that could disagree with the first; the step of
// coordinate j is kRelativeStep times its scale, so the differences are accurate to about
// kRelativeStep^2 (truncation) + 1e-16 / kRelativeStep (rounding), ~1e-10 relative.
// No heap allocation happens in derivative(); on_guard() copies the machine system (which
// allocates only for a prescribed mass law with breakpoints).
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>

#include <Eigen/Dense>

#include "vibroimpact/integration/dormand_prince.hpp"
#include "vibroimpact/simulation/machine_system.hpp"

namespace vibroimpact::detail {

inline constexpr std::size_t kSensitivitySize = kStateSize * kStateSize;
using Sensitivity = std::array<double, kSensitivitySize>;  // row-major 6 x 6

template <class Law>
class VariationalMachineSystem {
 public:
  using Base = MachineSystem<Law>;
  static constexpr std::size_t kBase = kStateSize;
  static constexpr std::size_t kDimension = kBase + kSensitivitySize;
  static constexpr std::size_t kMaxGuards = Base::kMaxGuards;
  static constexpr double kRelativeStep = 1e-6;
  using EventRecord = MachineEventInfo;
  using State = Vector<kDimension>;

  VariationalMachineSystem(const Case& c, const Law& law, const MachineState& start, double divergence_bound_m)
      : base_(c, law, start, divergence_bound_m) {
    omega_rad_s_ = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
    length_scale_m_ = 1e-3;
  }

  const Base& base() const { return base_; }
  Base& base() { return base_; }

  /// The combined start (x, I).
  static State start_state(const ContinuousState& x) {
    State s{};
    for (std::size_t i = 0; i < kBase; ++i) s[i] = x[i];
    for (std::size_t i = 0; i < kBase; ++i) s[kBase + i * kBase + i] = 1.0;
    return s;
  }
  static ContinuousState machine_part(const State& s) {
    ContinuousState x;
    for (std::size_t i = 0; i < kBase; ++i) x[i] = s[i];
    return x;
  }
  static Sensitivity sensitivity_part(const State& s) {
    Sensitivity p;
    for (std::size_t i = 0; i < kSensitivitySize; ++i) p[i] = s[kBase + i];
    return p;
  }

  void derivative(double t, const State& s, State& dsdt) const {
    const ContinuousState x = machine_part(s);
    ContinuousState f;
    base_.derivative(t, x, f);
    for (std::size_t i = 0; i < kBase; ++i) dsdt[i] = f[i];
    const Sensitivity a_phi = product(field_jacobian(t, x), s);
    for (std::size_t k = 0; k < kSensitivitySize; ++k) dsdt[kBase + k] = a_phi[k];
  }

  using Matrix = Eigen::Matrix<double, static_cast<int>(kDimension), static_cast<int>(kDimension)>;

  /// J = D_s (f, A Phi) and f_t = D_t (f, A Phi), A = D_x f, for Rodas4 (the AnalyticJacobian
  /// of rosenbrock.hpp), so the variational equations are integrated by the same linearly
  /// implicit scheme as the machine (stiff cases: the sensitivity has the machine's modes).
  ///   D_x f = A; D_Phi f = 0; D_Phi (A Phi) = A in each column of Phi (exact: linear in Phi);
  ///   D_x (A Phi) and D_t (A Phi): forward differences of A Phi with a step of
  ///   kOuterStep times the coordinate's scale (A is itself a central difference, good to
  ///   ~1e-10: a smaller step would difference its rounding), zero within a linear mode;
  ///   D_t f: forward difference with sqrt(eps) of the period, as for the machine alone.
  void jacobian(double t, const State& s, Matrix& j, State& ft) const {
    const ContinuousState x = machine_part(s);
    const Sensitivity a = field_jacobian(t, x);
    j.setZero();
    for (std::size_t r = 0; r < kBase; ++r)
      for (std::size_t c = 0; c < kBase; ++c) {
        const double arc = a[r * kBase + c];
        j(idx(r), idx(c)) = arc;
        for (std::size_t col = 0; col < kBase; ++col) j(idx(kBase + r * kBase + col), idx(kBase + c * kBase + col)) = arc;
      }
    const Sensitivity a_phi = product(a, s);
    for (std::size_t c = 0; c < kBase; ++c) {
      ContinuousState xc = x;
      const double d = kOuterStep * std::max(std::abs(x[c]), scale(c));
      xc[c] += d;
      const Sensitivity shifted = product(field_jacobian(t, xc), s);
      for (std::size_t k = 0; k < kSensitivitySize; ++k) j(idx(kBase + k), idx(c)) = (shifted[k] - a_phi[k]) / (xc[c] - x[c]);
    }
    const double period = 2.0 * std::numbers::pi / omega_rad_s_;
    const double dt_outer = kOuterStep * std::max(std::abs(t), period);
    const Sensitivity later = product(field_jacobian(t + dt_outer, x), s);
    for (std::size_t k = 0; k < kSensitivitySize; ++k) ft[kBase + k] = (later[k] - a_phi[k]) / dt_outer;
    ContinuousState f, f_later;
    base_.derivative(t, x, f);
    const double dt = std::sqrt(std::numeric_limits<double>::epsilon()) * std::max(std::abs(t), period);
    base_.derivative(t + dt, x, f_later);
    for (std::size_t i = 0; i < kBase; ++i) ft[i] = (f_later[i] - f[i]) / dt;
  }

  std::size_t guard_count() const { return base_.guard_count(); }
  CrossingDirection guard_direction(std::size_t i) const { return base_.guard_direction(i); }
  bool guard_is_scanned(std::size_t i) const { return base_.guard_is_scanned(i); }
  double guard(std::size_t i, double t, const State& s) const { return base_.guard(i, t, machine_part(s)); }

  EventResponse on_guard(std::size_t i, double t, State& s, MachineEventInfo& event) {
    ContinuousState x = machine_part(s);
    const Sensitivity jump = saltation(i, t, x);
    const EventResponse response = base_.on_guard(i, t, x, event);
    for (std::size_t k = 0; k < kBase; ++k) s[k] = x[k];
    Sensitivity phi = sensitivity_part(s);
    for (std::size_t r = 0; r < kBase; ++r)
      for (std::size_t c = 0; c < kBase; ++c) {
        double sum = 0.0;
        for (std::size_t l = 0; l < kBase; ++l) sum += jump[r * kBase + l] * phi[l * kBase + c];
        s[kBase + r * kBase + c] = sum;
      }
    return response;
  }

  bool state_is_valid(const State& s) const {
    for (std::size_t i = kBase; i < kDimension; ++i)
      if (!std::isfinite(s[i])) return false;
    return base_.state_is_valid(machine_part(s));
  }

 private:
  static constexpr double kOuterStep = 1e-4;  // relative step of the Jacobian's differences of A
  static Eigen::Index idx(std::size_t i) { return static_cast<Eigen::Index>(i); }

  /// The typical magnitude of coordinate j: 1 mm, 1 mm times omega, 1 kg, 1 J.
  double scale(std::size_t j) const {
    switch (j) {
      case kW1:
      case kW2: return length_scale_m_;
      case kV1:
      case kV2: return length_scale_m_ * omega_rad_s_;
      default: return 1.0;  // kg, J
    }
  }
  /// Difference step of coordinate j at value v: kRelativeStep times its scale.
  double step(std::size_t j, double v) const { return kRelativeStep * std::max(std::abs(v), scale(j)); }

  /// A = D_x f(t, x), row-major, by central differences of the machine's derivative.
  Sensitivity field_jacobian(double t, const ContinuousState& x) const {
    Sensitivity a;
    ContinuousState fp, fm;
    for (std::size_t j = 0; j < kBase; ++j) {
      const double h = step(j, x[j]);
      ContinuousState xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      base_.derivative(t, xp, fp);
      base_.derivative(t, xm, fm);
      for (std::size_t i = 0; i < kBase; ++i) a[i * kBase + j] = (fp[i] - fm[i]) / (2.0 * h);
    }
    return a;
  }

  /// A Phi, row-major, Phi the sensitivity part of s.
  static Sensitivity product(const Sensitivity& a, const State& s) {
    Sensitivity out;
    for (std::size_t i = 0; i < kBase; ++i)
      for (std::size_t j = 0; j < kBase; ++j) {
        double sum = 0.0;
        for (std::size_t l = 0; l < kBase; ++l) sum += a[i * kBase + l] * s[kBase + l * kBase + j];
        out[i * kBase + j] = sum;
      }
    return out;
  }
  double time_step() const { return kRelativeStep / omega_rad_s_; }

  /// The reset of guard i applied to x at t by a copy of the machine (the original keeps its mode).
  ContinuousState reset(std::size_t i, double t, ContinuousState x) const {
    Base probe(base_);
    MachineEventInfo ignored;
    probe.on_guard(i, t, x, ignored);
    return x;
  }

  /// S of the switch at guard i, at the state x just before it (header comment).
  Sensitivity saltation(std::size_t i, double t, const ContinuousState& x) const {
    ContinuousState f_minus, f_plus;
    base_.derivative(t, x, f_minus);
    std::array<double, kBase> n{};
    Sensitivity d_reset{};
    for (std::size_t j = 0; j < kBase; ++j) {
      const double h = step(j, x[j]);
      ContinuousState xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      n[j] = (base_.guard(i, t, xp) - base_.guard(i, t, xm)) / (2.0 * h);
      const ContinuousState rp = reset(i, t, xp), rm = reset(i, t, xm);
      for (std::size_t r = 0; r < kBase; ++r) d_reset[r * kBase + j] = (rp[r] - rm[r]) / (2.0 * h);
    }
    const double ht = time_step();
    const double g_t = (base_.guard(i, t + ht, x) - base_.guard(i, t - ht, x)) / (2.0 * ht);
    const ContinuousState rtp = reset(i, t + ht, x), rtm = reset(i, t - ht, x);
    // f+ in the new mode, at the reset state.
    Base after(base_);
    ContinuousState x_plus = x;
    MachineEventInfo ignored;
    after.on_guard(i, t, x_plus, ignored);
    after.derivative(t, x_plus, f_plus);
    double rate = g_t;
    for (std::size_t j = 0; j < kBase; ++j) rate += n[j] * f_minus[j];
    Sensitivity s = d_reset;
    if (rate == 0.0) return s;  // a time-independent switch tangent to the flow: no correction
    for (std::size_t r = 0; r < kBase; ++r) {
      double jump = f_plus[r] - (rtp[r] - rtm[r]) / (2.0 * ht);
      for (std::size_t l = 0; l < kBase; ++l) jump -= d_reset[r * kBase + l] * f_minus[l];
      for (std::size_t c = 0; c < kBase; ++c) s[r * kBase + c] += jump * n[c] / rate;
    }
    return s;
  }

  Base base_;
  double omega_rad_s_ = 1.0;
  double length_scale_m_ = 1e-3;
};

}  // namespace vibroimpact::detail
