// SPDX-License-Identifier: MIT
#pragma once
// solver.method = "exact_flight": the machine's free flight in closed form, Dormand-Prince
// 8(5,3) in contact. While the load is in the air (ContactMode::Separated) the two bodies
// move under linear forces with harmonic forcing, and the motion over any interval is exact:
//   frame:  m1 w1'' + H w1' + K w1 = m1 g + S - A sin(theta),  theta = omega t + phi,
//           K = C1 + sum of the engaged stages' C_i, S = sum of their C_i offset_i;
//           w1(t) = w_eq + w_p(t) + u(t),  w_eq = (m1 g + S) / K,
//           w_p = Re(Z e^{i theta}),  Z = i A / (K - m1 omega^2 + i H omega)   (particular),
//           u(s) = e^{-alpha s} (u0 C(s) + (u0' + alpha u0) S(s))               (free, s = t - t0),
//           alpha = H / (2 m1), beta^2 = K / m1 - alpha^2, C = cos(beta s), S = sin(beta s) / beta
//           (cosh and sinh when beta^2 < 0, C = 1 and S = s when beta^2 = 0);
//   load:   w2'' = g, w2(t) = w2 + v2 s + g s^2 / 2;  m2 and the dissipated energy stay constant
//           (no contact power in flight).
// A step in flight costs one right-hand side (the derivative at its end, which the event
// search needs), its error is zero, and its dense output is the exact solution, so impacts
// are located by root-finding on the exact motion. Pressing (soft contact, where the energy
// law's mass changes with the dissipated power) and sticking are integrated by dop853 as
// with solver.method = "dop853". The engaged spring stages are those at the step's start;
// a stage switch is an event, so no step continues across one.
// Qualifies (exact_flight_applies): a vibrator force (force amplitude or unbalance) at a
// constant frequency, and a load mass that cannot change in flight (constant or the energy
// law). Otherwise (prescribed frame motion, a frequency ramp, a prescribed mass law, a frame
// at resonance without damping) every step is dop853's: the method falls back to "dop853".
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <variant>

#include "vibroimpact/integration/dormand_prince_853.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/machine_state.hpp"
#include "vibroimpact/util/sin_of_turns.hpp"

namespace vibroimpact {

/// The constants of the frame's closed-form flight for one set of engaged spring stages.
struct FrameFlightModel {
  double alpha_per_s = 0.0;      // H / (2 m1), 1/s
  double omega0_sq_per_s2 = 0.0; // K / m1, 1/s^2
  double beta_sq_per_s2 = 0.0;   // K / m1 - alpha^2, 1/s^2
  double beta_per_s = 0.0;       // sqrt(|beta^2|), 1/s
  double w_eq_m = 0.0;           // (m1 g + S) / K, m
  double p_m = 0.0, q_m = 0.0;   // Re Z, Im Z: w_p = p cos(theta) - q sin(theta), m
  double omega_rad_per_s = 0.0;  // excitation angular frequency, rad/s
  double frequency_hz = 0.0;     // omega / (2 pi), Hz
  double phase_turns = 0.0;      // phi / (2 pi), turns (Excitation::phase_offset_turns)
  double gravity_mps2 = 0.0;     // g, m/s^2
};

/// True when the machine's free flight has the closed form above (see the file comment).
bool exact_flight_applies(const Case& c);

/// The model for the spring stages engaged at (w1, v1): a stage counts as engaged beyond its
/// offset, and at the offset when the frame moves into it.
FrameFlightModel frame_flight_model(const Case& c, double w1_m, double v1_mps);

/// Bit i set: stage i engaged at (w1, v1), as in frame_flight_model.
std::uint32_t engaged_stages(const MultiStageSpring& support, double w1_m, double v1_mps);

namespace detail {
/// sin and cos of a step's angle (|x| <= 0.8 rad: Taylor series to x^17; up to 1.6 rad the
/// same at x / 2 and the double-angle formulas; within a few rounding units; std beyond).
/// Cheaper than libm, which also saves and restores the rounding mode, and than the Cephes
/// kernels of util/sin_of_turns.hpp behind a quadrant test (measured with them: 148.7 M
/// instructions against 143.3 M for the 120 s energy-law case, callgrind).
inline void step_sincos(double x, double& sn, double& cs) {
  const double ax = std::abs(x);
  if (!(ax <= 1.6)) {
    sn = std::sin(x);
    cs = std::cos(x);
    return;
  }
  const bool halve = ax > 0.8;
  const double y = halve ? 0.5 * x : x, y2 = y * y;
  const double sy = y * (1.0 + y2 * (-1.0 / 6 + y2 * (1.0 / 120 + y2 * (-1.0 / 5040 + y2 * (1.0 / 362880 +
                    y2 * (-1.0 / 39916800 + y2 * (1.0 / 6227020800 + y2 * (-1.0 / 1307674368000 +
                    y2 * (1.0 / 355687428096000)))))))));
  const double cy = 1.0 + y2 * (-0.5 + y2 * (1.0 / 24 + y2 * (-1.0 / 720 + y2 * (1.0 / 40320 +
                    y2 * (-1.0 / 3628800 + y2 * (1.0 / 479001600 + y2 * (-1.0 / 87178291200 +
                    y2 * (1.0 / 20922789888000))))))));
  if (!halve) {
    sn = sy;
    cs = cy;
    return;
  }
  sn = 2.0 * sy * cy;
  cs = (cy - sy) * (cy + sy);
}
/// exp(x) of a step's decay (|x| <= 0.1: Taylor series to x^10; std beyond).
inline double step_exp(double x) {
  if (!(std::abs(x) <= 0.1)) return std::exp(x);
  return 1.0 + x * (1.0 + x * (0.5 + x * (1.0 / 6 + x * (1.0 / 24 + x * (1.0 / 120 + x * (1.0 / 720 +
         x * (1.0 / 5040 + x * (1.0 / 40320 + x * (1.0 / 362880 + x / 3628800)))))))));
}
}  // namespace detail

/// One flight segment from (t0, x0): the exact state at any t (also past a guard: the event
/// search only needs the smooth continuation). The excitation's phase enters once, at t0:
/// w_p(t0 + s) = P cos(omega s) - Q sin(omega s), w_p'(t0 + s) = -omega (Q cos(omega s) + P sin(omega s)).
struct FlightSegment {
  FrameFlightModel model{};
  double t0 = 0.0;
  ContinuousState x0{};
  double u0_m = 0.0, du0_mps = 0.0;  // free part of the frame's motion at t0
  double p0_m = 0.0, q0_m = 0.0;     // P, Q: the particular solution's phase at t0
  // u = e^{-alpha s} (u0 C + a_s S'), u' = e^{-alpha s} (u0' C - b_s S'), S' = beta S (or S):
  double a_s_m = 0.0, b_s_mps = 0.0;

  void start(const FrameFlightModel& m, double t, const ContinuousState& x) {
    model = m;
    t0 = t;
    x0 = x;
    // theta = 2 pi (f t + phi / 2 pi), whole turns removed, as Excitation::frame_force does.
    double sn, c;
    sincos_of_turns(model.frequency_hz * t + model.phase_turns, sn, c);
    p0_m = model.p_m * c - model.q_m * sn;
    q0_m = model.p_m * sn + model.q_m * c;
    u0_m = x[kW1] - model.w_eq_m - p0_m;
    du0_mps = x[kV1] + model.omega_rad_per_s * q0_m;
    const double a = model.alpha_per_s, b = model.beta_sq_per_s2 != 0.0 ? model.beta_per_s : 1.0;
    a_s_m = (du0_mps + a * u0_m) / b;
    b_s_mps = (model.omega0_sq_per_s2 * u0_m + a * du0_mps) / b;
  }
  void evaluate(double t, ContinuousState& x) const {
    const double s = t - t0;
    double sw, cw, c, sn;
    detail::step_sincos(model.omega_rad_per_s * s, sw, cw);
    free_functions(s, c, sn);
    const double decay = detail::step_exp(-model.alpha_per_s * s);
    x = x0;
    x[kW1] = model.w_eq_m + (p0_m * cw - q0_m * sw) + decay * (u0_m * c + a_s_m * sn);
    x[kV1] = -model.omega_rad_per_s * (q0_m * cw + p0_m * sw) + decay * (du0_mps * c - b_s_mps * sn);
    x[kW2] = x0[kW2] + s * (x0[kV2] + 0.5 * model.gravity_mps2 * s);
    x[kV2] = x0[kV2] + model.gravity_mps2 * s;
  }

 private:
  /// C(s) and S'(s) = beta S(s) of the free oscillation (S' = s when beta = 0).
  void free_functions(double s, double& c, double& sn) const {
    const double b = model.beta_per_s;
    if (model.beta_sq_per_s2 > 0.0) {
      detail::step_sincos(b * s, sn, c);
    } else if (model.beta_sq_per_s2 < 0.0) {
      c = std::cosh(b * s);
      sn = std::sinh(b * s);
    } else {
      c = 1.0;
      sn = s;
    }
  }
};

/// Dense output of ExactFlightStepper: the exact flight or dop853's continuous extension.
struct ExactFlightDense {
  double t0 = 0.0, h = 0.0, t_end = 0.0;  // s: start, full step (kept when cut), end
  bool exact = false;
  FlightSegment flight{};
  DormandPrince853Dense<kStateSize> integrated{};

  double t1() const { return t_end; }
  void truncate(double t) {
    t_end = t;
    integrated.truncate(t);
  }
  void evaluate(double t, ContinuousState& x) const {
    if (exact) flight.evaluate(t, x);
    else integrated.evaluate(t, x);
  }
};

/// The stepper of solver.method = "exact_flight" for a machine system (MachineSystem<Law>,
/// read for its contact mode only). No heap allocation: fixed-size members.
template <class Machine>
class ExactFlightStepper {
 public:
  using Integrator = DormandPrince853<kStateSize>;
  static constexpr bool kAdaptive = true;
  static constexpr double kStepErrorExponent = Integrator::kStepErrorExponent;
  static constexpr double kStepRejectionExponent = Integrator::kStepRejectionExponent;
  using Dense = ExactFlightDense;

  ExactFlightStepper(const Machine& machine, const Case& c)
      : machine_(machine), case_(c), applies_(exact_flight_applies(c)) {}

  template <class System>
  void step(const System& system, double t, const ContinuousState& x, const ContinuousState& dxdt, double h,
            ContinuousState& x_new, ContinuousState& dxdt_new, ContinuousState& error) {
    last_exact_ = applies_ && machine_.mode() == ContactMode::Separated;
    last_t_ = t;
    last_h_ = h;
    if (!last_exact_) {
      integrator_.step(system, t, x, dxdt, h, x_new, dxdt_new, error);
      return;
    }
    const std::uint32_t stages = engaged_stages(case_.support, x[kW1], x[kV1]);
    if (!model_valid_ || stages != model_stages_) {
      model_ = frame_flight_model(case_, x[kW1], x[kV1]);
      model_stages_ = stages;
      model_valid_ = true;
    }
    segment_.start(model_, t, x);
    segment_.evaluate(t + h, x_new);
    system.derivative(t + h, x_new, dxdt_new);
    error.fill(0.0);
  }

  double scaled_error_norm(const ContinuousState& error, const ContinuousState& x0, const ContinuousState& x1,
                           double rtol, const ContinuousState& atol) const {
    return last_exact_ ? 0.0 : integrator_.scaled_error_norm(error, x0, x1, rtol, atol);
  }

  template <class System>
  void complete_dense(const System& system) {
    if (!last_exact_) integrator_.complete_dense(system);
  }

  void dense(const ContinuousState& x, const ContinuousState& dxdt, const ContinuousState& x_new,
             const ContinuousState& dxdt_new, Dense& out) const {
    out.exact = last_exact_;
    out.t0 = last_t_;
    out.h = last_h_;
    out.t_end = last_t_ + last_h_;
    if (last_exact_) out.flight = segment_;
    else integrator_.dense(x, dxdt, x_new, dxdt_new, out.integrated);
  }

  /// Whether the case has the closed-form flight (else every step is dop853's).
  bool flight_is_exact() const { return applies_; }

 private:
  const Machine& machine_;
  const Case& case_;
  bool applies_ = false;
  Integrator integrator_{};
  FlightSegment segment_{};
  FrameFlightModel model_{};
  std::uint32_t model_stages_ = 0;
  bool model_valid_ = false;
  bool last_exact_ = false;
  double last_t_ = 0.0, last_h_ = 0.0;
};

}  // namespace vibroimpact
