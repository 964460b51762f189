// SPDX-License-Identifier: MIT
#pragma once
// Helpers for the engine's physics tests: closed-form solutions, toy hybrid systems for the
// generic integrator, observers, and small numerical tools (root finding, maximisation,
// observed convergence order). Everything here is written from the mathematics, not from the
// engine's sources, so that a test comparing the engine against it is an independent check.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

#include "vibroimpact/integration/event_location.hpp"
#include "vibroimpact/integration/hybrid_integrator.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact::testing {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

// ---------------------------------------------------------------------------------------
// Numerical tools (deliberately simple and independent of the engine's event location).

/// Root of f on [a, b] by bisection; f(a) and f(b) must have opposite signs.
template <class F>
double bisect_root(F&& f, double a, double b, double tolerance = 1e-15) {
  double fa = f(a);
  for (int i = 0; i < 400 && std::abs(b - a) > tolerance * std::max(1.0, std::abs(a)); ++i) {
    const double m = 0.5 * (a + b);
    const double fm = f(m);
    if (fm == 0.0) return m;
    if ((fm > 0.0) == (fa > 0.0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

/// Abscissa of the maximum of a unimodal f on [a, b] (ternary search).
template <class F>
double ternary_maximum(F&& f, double a, double b, int iterations = 300) {
  for (int i = 0; i < iterations; ++i) {
    const double m1 = a + (b - a) / 3.0, m2 = b - (b - a) / 3.0;
    if (f(m1) < f(m2)) a = m1;
    else b = m2;
  }
  return 0.5 * (a + b);
}

/// Observed order of convergence from errors at steps h and h / ratio.
inline double observed_order(double error_coarse, double error_fine, double ratio = 2.0) {
  return std::log(error_coarse / error_fine) / std::log(ratio);
}

/// Times where a sampled signal crosses zero downward (positive to negative), linearly
/// interpolated between samples.
inline std::vector<double> downward_zero_crossings(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < t.size() && i < y.size(); ++i)
    if (y[i - 1] > 0.0 && y[i] <= 0.0) crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * y[i - 1] / (y[i - 1] - y[i]));
  return crossings;
}

// ---------------------------------------------------------------------------------------
// Closed forms.

/// Exact solution of the forced, damped linear oscillator (under-damped, zeta < 1)
///   x'' + 2 zeta omega0 x' + omega0^2 x = b + f sin(Omega t + phi),  x(0) = x0, x'(0) = v0,
/// as homogeneous part plus particular part (any textbook, e.g. Meirovitch, Elements of
/// Vibration Analysis, ch. 3).
struct ForcedOscillatorSolution {
  double omega0, zeta, b, f, forcing_omega, phi;
  double p_sin = 0.0, p_cos = 0.0, shift = 0.0;  // particular: shift + P sin(.) + Q cos(.)
  double sigma = 0.0, omega_d = 0.0, c1 = 0.0, c2 = 0.0;

  ForcedOscillatorSolution(double omega0_, double zeta_, double b_, double f_, double forcing_omega_, double phi_,
                           double x0, double v0)
      : omega0(omega0_), zeta(zeta_), b(b_), f(f_), forcing_omega(forcing_omega_), phi(phi_) {
    const double d = omega0 * omega0 - forcing_omega * forcing_omega;
    const double e = 2.0 * zeta * omega0 * forcing_omega;
    p_sin = f * d / (d * d + e * e);
    p_cos = -f * e / (d * d + e * e);
    shift = b / (omega0 * omega0);
    sigma = zeta * omega0;
    omega_d = omega0 * std::sqrt(1.0 - zeta * zeta);
    const double xh0 = x0 - particular(0.0);
    const double vh0 = v0 - particular_rate(0.0);
    c1 = xh0;
    c2 = (vh0 + sigma * c1) / omega_d;
  }
  double particular(double t) const {
    const double s = forcing_omega * t + phi;
    return shift + p_sin * std::sin(s) + p_cos * std::cos(s);
  }
  double particular_rate(double t) const {
    const double s = forcing_omega * t + phi;
    return forcing_omega * (p_sin * std::cos(s) - p_cos * std::sin(s));
  }
  double position(double t) const {
    const double decay = std::exp(-sigma * t);
    return decay * (c1 * std::cos(omega_d * t) + c2 * std::sin(omega_d * t)) + particular(t);
  }
  double velocity(double t) const {
    const double decay = std::exp(-sigma * t);
    const double c = std::cos(omega_d * t), s = std::sin(omega_d * t);
    return decay * (-sigma * (c1 * c + c2 * s) + omega_d * (-c1 * s + c2 * c)) + particular_rate(t);
  }
};

/// Closed-form period of an undamped bilinear oscillator m x'' = m g - R(x) with
/// R = C1 x for x < offset and C1 x + C2 (x - offset) beyond, oscillating with amplitude
/// beyond the offset. In each linear region the motion is harmonic about that region's own
/// centre; the time spent on one side of the boundary follows from the arcsin of the boundary
/// position over the region's amplitude:
///   side containing the centre:     (pi + 2 arcsin(y_b / A)) / omega
///   side not containing the centre: (pi - 2 arcsin(y_b / A)) / omega
/// with y_b the boundary's distance from the centre and A = sqrt(y_b^2 + (u / omega)^2),
/// u the speed at the boundary. The centre of the soft region must lie below the offset.
/// `energy_speed_at_boundary` is u.
inline double bilinear_oscillator_period(double m, double g, double c1, double c2, double offset,
                                         double speed_at_boundary) {
  const double omega1 = std::sqrt(c1 / m), omega2 = std::sqrt((c1 + c2) / m);
  const double centre1 = m * g / c1, centre2 = (m * g + c2 * offset) / (c1 + c2);
  const double yb1 = offset - centre1;  // > 0: soft region's centre below the offset
  const double yb2 = offset - centre2;  // > 0 when yb1 > 0: stiff region's centre inside the soft one
  const double a1 = std::hypot(yb1, speed_at_boundary / omega1);
  const double a2 = std::hypot(yb2, speed_at_boundary / omega2);
  const double soft_time = (std::numbers::pi + 2.0 * std::asin(yb1 / a1)) / omega1;
  const double stiff_time = (std::numbers::pi - 2.0 * std::asin(yb2 / a2)) / omega2;
  return soft_time + stiff_time;
}

/// One Kelvin-Voigt impact of a body of mass m on a fixed wall, from penetration 0 at
/// approach speed v0: m d'' = -k d - c d' while the force k d + c d' is positive.
///   d(t) = v0 / omega_d e^{-sigma t} sin(omega_d t),  sigma = c / (2m),
/// the force vanishes where d'' = 0; the body leaves with speed d'(t_release) < 0.
struct KelvinVoigtImpact {
  double m, k, c, v0;
  double sigma, omega_d;
  KelvinVoigtImpact(double m_, double k_, double c_, double v0_) : m(m_), k(k_), c(c_), v0(v0_) {
    sigma = c / (2.0 * m);
    omega_d = std::sqrt(k / m - sigma * sigma);
  }
  double penetration(double t) const { return v0 / omega_d * std::exp(-sigma * t) * std::sin(omega_d * t); }
  double rate(double t) const {
    return v0 * std::exp(-sigma * t) * (std::cos(omega_d * t) - sigma / omega_d * std::sin(omega_d * t));
  }
  double force(double t) const { return k * penetration(t) + c * rate(t); }
  /// Release time: first zero of the force after t = 0, found by bisection. The force is
  /// c v0 > 0 at t = 0 and negative at t = pi / omega_d (d = 0 there, d' < 0).
  double release_time() const {
    return bisect_root([&](double t) { return force(t); }, 1e-12 / omega_d, std::numbers::pi / omega_d);
  }
  /// The same from the closed form d'' = 0: tan(omega_d t) = 2 sigma omega_d / (sigma^2 - omega_d^2).
  double release_time_closed_form() const {
    return (std::numbers::pi - std::atan(2.0 * sigma * omega_d / (omega_d * omega_d - sigma * sigma))) / omega_d;
  }
  double restitution() const { return -rate(release_time()) / v0; }
  /// Work-energy theorem: the energy lost is the kinetic energy lost by the body.
  double dissipated_energy() const {
    const double vr = rate(release_time());
    return 0.5 * m * (v0 * v0 - vr * vr);
  }
  double peak_force() const {
    return force(ternary_maximum([&](double t) { return force(t); }, 0.0, release_time()));
  }
};

// ---------------------------------------------------------------------------------------
// Toy systems for the generic integrator (the HybridSystem concept of hybrid_concepts.hpp).

/// x'' + 2 zeta omega0 x' + omega0^2 x = f sin(Omega t): state (x, x'); no guards.
struct ForcedDampedOscillator {
  static constexpr std::size_t kDimension = 2;
  double omega0 = 1.0, zeta = 0.0, f = 0.0, forcing_omega = 1.0;
  void derivative(double t, const Vector<2>& x, Vector<2>& dxdt) const {
    dxdt[0] = x[1];
    dxdt[1] = -2.0 * zeta * omega0 * x[1] - omega0 * omega0 * x[0] + f * std::sin(forcing_omega * t);
  }
  static constexpr std::size_t kMaxGuards = 1;
  using EventRecord = NoEventRecord;
  std::size_t guard_count() const { return 0; }
  bool guard_is_scanned(std::size_t) const { return true; }
  double guard(std::size_t, double, const Vector<2>&) const { return -1.0; }
  CrossingDirection guard_direction(std::size_t) const { return CrossingDirection::Rising; }
  EventResponse on_guard(std::size_t, double, Vector<2>&, NoEventRecord&) { return EventResponse::Continue; }
  bool state_is_valid(const Vector<2>& x) const { return std::isfinite(x[0]) && std::isfinite(x[1]); }
};

/// Bouncing ball in the generic integrator: state (height y, velocity v), y'' = -g, one
/// guard y falling through 0 whose reset is v -> -e v (Drake's bouncing_ball example).
struct ToyBouncingBall {
  static constexpr std::size_t kDimension = 2;
  double g = 9.81, e = 0.8;
  void derivative(double, const Vector<2>& x, Vector<2>& dxdt) const { dxdt = {x[1], -g}; }
  static constexpr std::size_t kMaxGuards = 1;
  using EventRecord = NoEventRecord;
  std::size_t guard_count() const { return 1; }
  bool guard_is_scanned(std::size_t) const { return true; }
  double guard(std::size_t, double, const Vector<2>& x) const { return x[0]; }
  CrossingDirection guard_direction(std::size_t) const { return CrossingDirection::Falling; }
  EventResponse on_guard(std::size_t, double, Vector<2>& x, NoEventRecord&) {
    x[0] = 0.0;
    x[1] = -e * x[1];
    return EventResponse::Continue;
  }
  bool state_is_valid(const Vector<2>& x) const { return std::isfinite(x[0]) && std::isfinite(x[1]); }
};

/// A clock (x' = 1) with a guard  g = depth - (x - centre)^2  that is positive only on
/// |x - centre| < sqrt(depth): a graze far shorter than a step. The reset counts hits.
struct GrazingClock {
  static constexpr std::size_t kDimension = 1;
  double centre = 0.5, depth = 1e-12;
  int hits = 0;
  double hit_time = -1.0;
  void derivative(double, const Vector<1>&, Vector<1>& dxdt) const { dxdt[0] = 1.0; }
  static constexpr std::size_t kMaxGuards = 1;
  using EventRecord = NoEventRecord;
  std::size_t guard_count() const { return hits == 0 ? 1 : 0; }
  bool guard_is_scanned(std::size_t) const { return true; }
  double guard(std::size_t, double, const Vector<1>& x) const { return depth - (x[0] - centre) * (x[0] - centre); }
  CrossingDirection guard_direction(std::size_t) const { return CrossingDirection::Rising; }
  EventResponse on_guard(std::size_t, double t, Vector<1>&, NoEventRecord&) {
    ++hits;
    hit_time = t;
    return EventResponse::Continue;
  }
  bool state_is_valid(const Vector<1>& x) const { return std::isfinite(x[0]); }
};

/// Observer that does nothing and allocates nothing.
struct NullObserver {
  template <class Dense>
  ObserverAction on_step(const Dense&) {
    return ObserverAction::Continue;
  }
  template <class State, class Record>
  void on_event(std::size_t, double, const State&, const State&, const Record&) {}
};

/// Observer counting steps and events, remembering the last step length (no allocation).
struct CountingObserver {
  long steps = 0, events = 0;
  double last_step = 0.0, longest_step = 0.0;
  template <class Dense>
  ObserverAction on_step(const Dense& dense) {
    ++steps;
    last_step = dense.h;
    longest_step = std::max(longest_step, dense.h);
    return ObserverAction::Continue;
  }
  template <class State, class Record>
  void on_event(std::size_t, double, const State&, const State&, const Record&) {
    ++events;
  }
};

/// Options that accept every step and let max_step set a uniform step length (for
/// measuring a method's order at a known step size).
template <std::size_t N>
HybridIntegratorOptions<N> uniform_step_options(double h) {
  HybridIntegratorOptions<N> o;
  o.relative_tolerance = 1e10;
  o.absolute_tolerance.fill(1e10);
  o.initial_step = h;
  o.max_step = h;
  o.fixed_step = h;
  return o;
}

// ---------------------------------------------------------------------------------------
// Machine cases.

/// The paper's machine (m1 = 15960 kg, C = 5280 kN/m) stripped of every dissipation and
/// drive: no support damping, no vibrator force, gravity as given. Tests add what they need.
/// Run it with tight_run_options().
inline Case quiet_machine_case(double gravity = 9.81) {
  Case c;
  c.gravity_mps2 = gravity;
  c.support = linear_spring(5.28e6, 0.0);
  c.excitation.kind = ExcitationKind::UnbalancedForce;
  c.excitation.force_amplitude_n = 0.0;
  return c;
}

/// The run settings the closed-form comparisons use: tight tolerances (rtol 1e-10, atol
/// 1e-13 m), the time series at `sample_rate_hz`.
inline SimulateOptions tight_run_options(double sample_rate_hz = 2000.0) {
  SimulateOptions o;
  o.solver.relative_tolerance = 1e-10;
  o.solver.absolute_tolerance_m = 1e-13;
  o.output.sample_rate_hz = sample_rate_hz;
  return o;
}

/// A still table: the frame is prescribed with zero amplitude (a fixed wall at w1 = 0).
inline Case fixed_wall_case(double gravity = 9.81) {
  Case c = quiet_machine_case(gravity);
  c.excitation.kind = ExcitationKind::PrescribedMotion;
  c.excitation.motion_amplitude_m = 0.0;
  return c;
}

inline Case with_given_state(Case c, double w1, double v1, double w2, double v2) {
  c.initial.kind = InitialConditionKind::Given;
  c.initial.w1_m = w1;
  c.initial.v1_mps = v1;
  c.initial.w2_m = w2;
  c.initial.v2_mps = v2;
  return c;
}

/// Mechanical energy of the machine: kinetic + spring potential + gravity (datum w = 0,
/// positive down) + elastic energy stored in the contact, J.
template <class Law>
double machine_mechanical_energy(const Case& c, const Law& law, double m2, double w1, double v1, double w2, double v2) {
  const double m1 = c.frame_mass_kg, g = c.gravity_mps2;
  const double delta = w2 - w1;
  const double contact = delta > 0.0 ? law.elastic_energy(delta) : 0.0;
  return 0.5 * m1 * v1 * v1 + 0.5 * m2 * v2 * v2 + c.support.potential_energy(w1) - m1 * g * w1 - m2 * g * w2 + contact;
}

}  // namespace vibroimpact::testing
