// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/monodromy.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <variant>

#include "variational_system.hpp"
#include "vibroimpact/integration/hybrid_integrator.hpp"
#include "vibroimpact/integration/rosenbrock.hpp"
#include "vibroimpact/simulation/run_cost.hpp"

namespace vibroimpact {
namespace {

using detail::kSensitivitySize;

/// The integrator's options for the machine with its variational equations: the machine's
/// components as in simulate(), the sensitivity entry (i, j) with absolute tolerance
/// rtol * atol_i / atol_j (the unit of dx_i/dx_j, times the relative accuracy asked for).
template <std::size_t N>
HybridIntegratorOptions<N> variational_options(const Case& c, const SolverOptions& s) {
  HybridIntegratorOptions<N> o;
  const double period = c.excitation.period_s();
  const double omega = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
  const double aw = s.absolute_tolerance_m;
  const std::array<double, kStateSize> base{aw, aw * omega, aw, aw * omega,
                                            s.relative_tolerance * initial_mass(c.load_mass), aw * 1e5};
  for (std::size_t i = 0; i < kStateSize; ++i) o.absolute_tolerance[i] = base[i];
  for (std::size_t i = 0; i < kStateSize; ++i)
    for (std::size_t j = 0; j < kStateSize; ++j)
      o.absolute_tolerance[kStateSize + i * kStateSize + j] = s.relative_tolerance * base[i] / base[j];
  o.relative_tolerance = s.relative_tolerance;
  o.max_step = s.max_step_s > 0.0 ? s.max_step_s : period / 5.0;
  o.fixed_step = s.rk4_step_s > 0.0 ? s.rk4_step_s : period / 2000.0;
  o.min_step = s.min_step_s;
  o.max_steps = s.max_steps;
  o.guard_samples = s.guard_samples_per_step;
  return o;
}

/// Watches the run for OrbitEvents; never stops it.
template <class Law>
class EventWatch {
 public:
  using System = detail::VariationalMachineSystem<Law>;
  EventWatch(const System& system, const Case& c, OrbitEvents& events) : system_(system), case_(c), events_(events) {}

  template <class Dense>
  ObserverAction on_step(const Dense& dense) {
    typename System::State s;
    dense.evaluate(dense.t1(), s);
    note_state(dense.t1(), System::machine_part(s));
    return ObserverAction::Continue;
  }
  void on_event(std::size_t, double t, const typename System::State& before, const typename System::State& after,
                const MachineEventInfo& record) {
    const ContinuousState x = System::machine_part(before);
    switch (record.kind) {
      case MachineEvent::ContactOnset:
      case MachineEvent::RigidImpact:
      case MachineEvent::StickStart:
        ++events_.impacts;
        // The approach velocity of an onset at the surface (not of a soft contact resumed
        // inside the unrecovered surface, whose onset is a force crossing).
        if (std::abs(x[kW2] - x[kW1]) <= kSurfaceTolerance_m)
          events_.min_impact_velocity_mps = std::min(events_.min_impact_velocity_mps, x[kV2] - x[kV1]);
        break;
      case MachineEvent::StageSwitch:
        ++events_.stage_switches;
        events_.min_stage_speed_mps = std::min(events_.min_stage_speed_mps, std::abs(x[kV1]));
        break;
      case MachineEvent::StickRelease: ++events_.stick_releases; break;
      default: break;
    }
    note_state(t, System::machine_part(after));
  }

 private:
  void note_state(double t, const ContinuousState& x) {
    const auto& base = system_.base();
    events_.max_contact_force_n = std::max(events_.max_contact_force_n, base.contact_force(t, x));
    events_.max_support_force_n = std::max(events_.max_support_force_n, std::abs(base.support_force(x)));
    if (case_.support.extra_count > 0) {
      const double reach = x[kW1] - case_.support.extra_stages[0].offset_m;
      events_.max_stage_reach_m = std::isnan(events_.max_stage_reach_m) ? reach : std::max(events_.max_stage_reach_m, reach);
    }
  }
  static constexpr double kSurfaceTolerance_m = 1e-9;
  const System& system_;
  const Case& case_;
  OrbitEvents& events_;
};

/// Phi(t0): the identity, or for a load stuck to the frame the projection onto the sticking
/// constraint (w2 = w1, common velocity from momentum): a perturbation off it is resolved at
/// once by the load landing again and sticking, the reset of a rigid impact with e = 0.
detail::Sensitivity initial_sensitivity(const Case& c, const MachineState& start) {
  detail::Sensitivity phi{};
  for (std::size_t i = 0; i < kStateSize; ++i) phi[i * kStateSize + i] = 1.0;
  if (start.mode != ContactMode::Sticking) return phi;
  const bool kinematic = c.excitation.kind == ExcitationKind::PrescribedMotion;
  const double m1 = c.frame_mass_kg, m2 = start.x[kMass] > 0.0 ? start.x[kMass] : initial_mass(c.load_mass);
  const double frame_share = kinematic ? 1.0 : m1 / (m1 + m2);
  auto at = [&](std::size_t r, std::size_t col) -> double& { return phi[r * kStateSize + col]; };
  at(kW2, kW2) = 0.0;
  at(kW2, kW1) = 1.0;
  for (std::size_t v : {kV1, kV2}) {
    if (kinematic && v == kV1) continue;
    at(v, kV1) = frame_share;
    at(v, kV2) = 1.0 - frame_share;
  }
  return phi;
}

/// The free block of a row-major 6 x 6 sensitivity.
Eigen::MatrixXd free_block(const detail::Sensitivity& phi, const std::vector<std::size_t>& coords) {
  const auto n = static_cast<Eigen::Index>(coords.size());
  Eigen::MatrixXd m(n, n);
  for (Eigen::Index r = 0; r < n; ++r)
    for (Eigen::Index c = 0; c < n; ++c)
      m(r, c) = phi[coords[static_cast<std::size_t>(r)] * kStateSize + coords[static_cast<std::size_t>(c)]];
  return m;
}

template <class Law>
void run_variational(const Case& c, const Law& law, const MachineState& start, int periods, const SolverOptions& solver,
                     FlowSensitivity& out) {
  using System = detail::VariationalMachineSystem<Law>;
  System system(c, law, start, solver.divergence_bound_m);
  EventWatch<Law> watch(system, c, out.events);
  const auto options = variational_options<System::kDimension>(c, solver);
  const std::vector<std::size_t> coords = orbit_coordinates(c);
  const auto n = static_cast<Eigen::Index>(coords.size());
  out.jacobian = Eigen::MatrixXd::Identity(n, n);
  const double period = c.excitation.period_s();
  // The method a simulation of these periods uses (auto resolved as simulate() resolves it).
  const IntegrationMethod method = resolved_method(c, solver, periods * period);
  double t = start.t_s;
  ContinuousState x = start.x;
  for (int p = 1; p <= periods; ++p) {
    typename System::State s = System::start_state(x);
    if (p == 1) {
      const detail::Sensitivity phi0 = initial_sensitivity(c, start);
      for (std::size_t i = 0; i < kSensitivitySize; ++i) s[kStateSize + i] = phi0[i];
    }
    const double t_end = start.t_s + p * period;
    HybridIntegrationResult run;
    if (method == IntegrationMethod::RungeKutta4) {
      RungeKutta4<System::kDimension> stepper;
      run = integrate_hybrid(system, stepper, t, s, t_end, options, watch);
    } else if (method == IntegrationMethod::Rosenbrock) {
      // The system's own Jacobian (VariationalMachineSystem::jacobian): the stiff modes of
      // the machine are those of Phi too.
      Rodas4<System::kDimension> stepper;
      run = integrate_hybrid(system, stepper, t, s, t_end, options, watch);
    } else {
      DormandPrince54<System::kDimension> stepper;
      run = integrate_hybrid(system, stepper, t, s, t_end, options, watch);
    }
    x = System::machine_part(s);
    t = run.t;
    out.status = run.status;
    out.final_state = {t, x, system.base().mode(), system.base().mass_at_floor()};
    if (run.status != RunStatus::Finished) return;
    const Eigen::MatrixXd period_jacobian = free_block(System::sensitivity_part(s), coords);
    out.log_volume_change += std::log(std::abs(period_jacobian.determinant()));
    out.jacobian = period_jacobian * out.jacobian;
    out.stroboscope.push_back(out.final_state);
  }
}

}  // namespace

std::vector<std::size_t> orbit_coordinates(const Case& c) {
  if (c.excitation.kind == ExcitationKind::PrescribedMotion) return {kW2, kV2};
  return {kW1, kV1, kW2, kV2};
}

FlowSensitivity flow_sensitivity(const Case& c, const MachineState& start, int periods, const SolverOptions& solver) {
  FlowSensitivity out;
  out.final_state = start;
  std::visit([&](const auto& law) { run_variational(c, law, start, periods, solver, out); }, c.contact);
  return out;
}

}  // namespace vibroimpact
