// SPDX-License-Identifier: MIT
#include "vibroimpact/simulation/run_cost.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <variant>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"

namespace vibroimpact {

namespace {

constexpr double kDormandPrinceStability = 3.3;  // |lambda h| on the stability boundary, about
constexpr double kRungeKutta4Stability = 2.8;

/// Largest |s| with m s^2 + c s + k = 0 (c, k >= 0): sqrt(k/m) when underdamped, the fast
/// real root (c + sqrt(c^2 - 4 m k)) / (2 m) when overdamped.
double mode_rate(double m, double c, double k) {
  const double disc = c * c - 4.0 * m * k;
  if (disc <= 0.0) return std::sqrt(k / m);
  return (c + std::sqrt(disc)) / (2.0 * m);
}

/// The key of a mode: the damping when it sets the rate (overdamped), else the stiffness.
const char* dominant_key(double m, double c, double k, const char* damping_key, const char* stiffness_key) {
  return c * c > 4.0 * m * k ? damping_key : stiffness_key;
}

/// Linear stiffness and damping of a soft contact law near its working penetration.
struct ContactLinearisation {
  double stiffness = 0.0, damping = 0.0;
  const char *stiffness_key = "contact.stiffness", *damping_key = "contact.damping";
  bool soft = true;
};

ContactLinearisation linearise(const ContactLaw& law, double working_force_n) {
  ContactLinearisation out;
  std::visit(
      [&](const auto& l) {
        using L = std::decay_t<decltype(l)>;
        if constexpr (std::is_same_v<L, KelvinVoigtContact>) {
          out.stiffness = std::abs(l.stiffness_n_per_m);
          out.damping = std::abs(l.damping_n_s_per_m);
        } else if constexpr (std::is_same_v<L, TaylorSeriesContact>) {
          out.stiffness = std::abs(l.alpha[1][0]);
          out.damping = std::abs(l.alpha[0][1]);
          out.stiffness_key = "contact.alpha_10";
          out.damping_key = "contact.alpha_01";
        } else if constexpr (std::is_same_v<L, HertzContact> || std::is_same_v<L, HuntCrossleyContact>) {
          double n = 1.5, lambda = 0.0;
          if constexpr (std::is_same_v<L, HuntCrossleyContact>) {
            n = l.exponent;
            lambda = std::abs(l.lambda_s_per_m);
            out.damping_key = "contact.lambda";
          }
          // F = K delta^n at the working force: dF/ddelta = n F / delta, damping lambda F.
          const double k = std::abs(l.stiffness);
          if (k > 0.0 && working_force_n > 0.0) {
            const double delta = std::pow(working_force_n / k, 1.0 / n);
            out.stiffness = n * working_force_n / delta;
            out.damping = lambda * working_force_n;
          }
        } else {
          out.soft = false;  // rigid: impacts are events, no contact mode
        }
      },
      law);
  return out;
}

std::vector<ModeEstimate> machine_modes(const Case& c) {
  std::vector<ModeEstimate> modes;
  const double m1 = c.frame_mass_kg;
  const double m2 = std::min(initial_mass(c.load_mass), final_mass(c.load_mass));
  const bool kinematic = c.excitation.kind == ExcitationKind::PrescribedMotion;
  if (!kinematic) {
    double k = c.support.base_stiffness_n_per_m;
    const char* stiffness_key = "support.stiffness";
    for (std::size_t i = 0; i < c.support.extra_count; ++i) {
      k += c.support.extra_stages[i].stiffness_n_per_m;
      if (c.support.extra_stages[i].stiffness_n_per_m > c.support.base_stiffness_n_per_m)
        stiffness_key = "support.extra_stiffness";
    }
    const double h = c.support.damping_n_s_per_m;
    modes.push_back({"the frame on its support (frame.mass)", dominant_key(m1, h, k, "support.damping", stiffness_key),
                     mode_rate(m1, h, k)});
  }
  const double weight = m2 * std::max(c.gravity_mps2, 9.81);
  const ContactLinearisation contact = linearise(c.contact, 10.0 * weight);
  if (contact.soft && m2 > 0.0) {
    const double mu = kinematic ? m2 : m1 * m2 / (m1 + m2);
    modes.push_back({"the load pressed on the grid",
                     dominant_key(mu, contact.damping, contact.stiffness, contact.damping_key, contact.stiffness_key),
                     mode_rate(mu, contact.damping, contact.stiffness)});
  }
  return modes;
}

}  // namespace

RunCostEstimate estimate_run_cost(const Case& c, const SolverOptions& s, double duration_s) {
  RunCostEstimate out;
  for (const ModeEstimate& m : machine_modes(c))
    if (!(m.rate_per_s <= out.fastest.rate_per_s)) out.fastest = m;
  const double period = c.excitation.period_s();
  out.explicit_stability_steps = duration_s * out.fastest.rate_per_s / kDormandPrinceStability;
  const double explicit_largest_step = s.max_step_s > 0.0 ? s.max_step_s : period / 5.0;
  out.method = s.method;
  if (s.method == IntegrationMethod::Auto) {
    const double by_step = duration_s / explicit_largest_step;
    const bool stiff_limited = out.explicit_stability_steps > kAutoStiffSteps &&
                               out.explicit_stability_steps > kAutoStabilityRatio * by_step;
    out.method = stiff_limited ? IntegrationMethod::Rosenbrock : IntegrationMethod::DormandPrince54;
  }
  const bool rk4 = out.method == IntegrationMethod::RungeKutta4;
  if (rk4) out.largest_step_s = s.rk4_step_s > 0.0 ? s.rk4_step_s : period / 2000.0;
  else out.largest_step_s = explicit_largest_step;
  const double by_step = duration_s / out.largest_step_s;
  // dop853 gets dopri5's stability bound per step too: its interval is larger, so the
  // estimate errs high (a refusal for it is conservative).
  // exact_flight integrates contact with dop853: the same bound (flight would need none).
  const bool explicit_adaptive = out.method == IntegrationMethod::DormandPrince54 ||
                                 out.method == IntegrationMethod::DormandPrince853 ||
                                 out.method == IntegrationMethod::ExactFlight;
  out.estimated_steps = std::max(by_step, explicit_adaptive ? out.explicit_stability_steps : 0.0);
  return out;
}

IntegrationMethod resolved_method(const Case& c, const SolverOptions& s, double duration_s) {
  if (s.method != IntegrationMethod::Auto) return s.method;
  return estimate_run_cost(c, s, duration_s).method;
}

std::string auto_method_reason(const RunCostEstimate& cost, double duration_s) {
  const bool stiff = cost.method == IntegrationMethod::Rosenbrock;
  const double by_step = cost.largest_step_s > 0.0 ? duration_s / cost.largest_step_s : 0.0;
  const ModeEstimate& m = cost.fastest;
  const std::string mode =
      m.rate_per_s > 0.0 ? fmt::format("the fastest mode ({}, {}: {:.3g} 1/s)", m.configuration, m.key, m.rate_per_s)
                         : std::string("no mode (a rigid contact and a prescribed frame)");
  const auto compared = [](bool above) { return above ? "more than" : "not more than"; };
  return fmt::format("{}: {} needs about {:.3g} explicit steps for stability over {:.4g} s, {} {:.0e} and {} {:g} "
                     "times the {:.3g} steps the largest step ({:.3g} s) allows; rosenbrock when above both",
                     stiff ? "rosenbrock" : "dopri5", mode, cost.explicit_stability_steps, duration_s,
                     compared(cost.explicit_stability_steps > kAutoStiffSteps), kAutoStiffSteps,
                     compared(cost.explicit_stability_steps > kAutoStabilityRatio * by_step), kAutoStabilityRatio,
                     by_step, cost.largest_step_s);
}

void check_run_cost(const Case& c, const SolverOptions& s, double duration_s) {
  const RunCostEstimate cost = estimate_run_cost(c, s, duration_s);
  const bool rk4 = cost.method == IntegrationMethod::RungeKutta4;
  const bool step_from_period = rk4 ? !(s.rk4_step_s > 0.0) : !(s.max_step_s > 0.0);
  const char* step_key = step_from_period ? "excitation.frequency" : (rk4 ? "solver.rk4_step" : "solver.max_step");
  if (!(cost.largest_step_s >= s.min_step_s))
    throw InvalidCase(
        step_key,
        fmt::format("gives a largest step of {:.3g} s{}, below solver.min_step = {:.3g} s", cost.largest_step_s,
                    step_from_period ? (rk4 ? " (period / 2000)" : " (period / 5)") : "", s.min_step_s));
  const ModeEstimate& mode = cost.fastest;
  if (rk4 && mode.rate_per_s * cost.largest_step_s > kRungeKutta4Stability)
    throw InvalidCase(step_key, fmt::format("RK4's step {:.3g} s is beyond the stability limit {:.3g} s of the fastest "
                                            "mode ({}, {}: {:.3g} 1/s); use a smaller step, solver.method = "
                                            "\"dopri5\" or, for a stiff machine, solver.method = \"rosenbrock\"",
                                            cost.largest_step_s, kRungeKutta4Stability / mode.rate_per_s,
                                            mode.configuration, mode.key, mode.rate_per_s));
  if (cost.estimated_steps > static_cast<double>(s.max_steps)) {
    const bool by_mode = (cost.method == IntegrationMethod::DormandPrince54 ||
                          cost.method == IntegrationMethod::DormandPrince853 ||
                          cost.method == IntegrationMethod::ExactFlight) &&
                         cost.explicit_stability_steps >= duration_s / cost.largest_step_s;
    const std::string why =
        by_mode ? fmt::format(
                      "the fastest mode ({}: rate {:.3g} 1/s) needs about {:.3g} steps of an explicit method over "
                      "{:.3g} s, more than solver.max_steps = {}; the value makes the machine stiff by orders "
                      "of magnitude: check it (and its unit); if it is meant, set solver.method = \"rosenbrock\" "
                      "(or \"auto\"), an L-stable implicit method whose step the mode does not limit; or shorten "
                      "duration or raise solver.max_steps",
                      mode.configuration, mode.rate_per_s, cost.estimated_steps, duration_s, s.max_steps)
                : fmt::format(
                      "a largest step of {:.3g} s needs about {:.3g} steps over {:.3g} s, more than "
                      "solver.max_steps = {}; shorten duration or raise solver.max_steps",
                      cost.largest_step_s, cost.estimated_steps, duration_s, s.max_steps);
    throw InvalidCase(by_mode ? mode.key : step_key, why);
  }
}

}  // namespace vibroimpact
