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
#include <numbers>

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
    ContinuousState f, fp, fm;
    base_.derivative(t, x, f);
    for (std::size_t i = 0; i < kBase; ++i) dsdt[i] = f[i];
    std::array<double, kSensitivitySize> a;  // D_x f, row-major
    for (std::size_t j = 0; j < kBase; ++j) {
      const double h = step(j, x[j]);
      ContinuousState xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      base_.derivative(t, xp, fp);
      base_.derivative(t, xm, fm);
      for (std::size_t i = 0; i < kBase; ++i) a[i * kBase + j] = (fp[i] - fm[i]) / (2.0 * h);
    }
    for (std::size_t i = 0; i < kBase; ++i)
      for (std::size_t j = 0; j < kBase; ++j) {
        double sum = 0.0;
        for (std::size_t l = 0; l < kBase; ++l) sum += a[i * kBase + l] * s[kBase + l * kBase + j];
        dsdt[kBase + i * kBase + j] = sum;
      }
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
  /// Difference step of coordinate j at value v: kRelativeStep times its scale.
  double step(std::size_t j, double v) const {
    double scale = 1.0;
    switch (j) {
      case kW1:
      case kW2: scale = length_scale_m_; break;
      case kV1:
      case kV2: scale = length_scale_m_ * omega_rad_s_; break;
      default: scale = 1.0; break;  // kg, J
    }
    return kRelativeStep * std::max(std::abs(v), scale);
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
