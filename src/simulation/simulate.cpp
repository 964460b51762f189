// SPDX-License-Identifier: MIT
#include "vibroimpact/simulation/simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <variant>

#include <fmt/format.h>
#include "run_recorder.hpp"

#include "vibroimpact/errors.hpp"
#include "vibroimpact/integration/hybrid_integrator.hpp"
#include "vibroimpact/integration/rosenbrock.hpp"
#include "vibroimpact/simulation/exact_flight.hpp"
#include "vibroimpact/simulation/machine_system.hpp"
#include "vibroimpact/simulation/run_cost.hpp"

namespace vibroimpact {

namespace {

/// Memory budget of a run's recorded time series, rows (9 columns of 8 bytes: 7.2 GB).
constexpr double kMaxTimeSeriesRows = 1e8;

/// Contact mode consistent with a state: pressing/sticking when the bodies touch and the
/// contact would push, separated otherwise.
struct InitialMode {
  const Case& c;
  const ContinuousState& x;
  template <class Law>
  ContactMode operator()(const Law& law) const {
    const double delta = x[kW2] - x[kW1], delta_dot = x[kV2] - x[kV1];
    if constexpr (is_rigid_contact_v<Law>) {
      return (delta >= 0.0 && std::abs(delta_dot) < law.sticking_velocity_mps) ? ContactMode::Sticking
                                                                               : ContactMode::Separated;
    } else {
      return (delta >= 0.0 && law.force(delta, delta_dot) >= 0.0) ? ContactMode::Pressing : ContactMode::Separated;
    }
  }
};

template <std::size_t N>
HybridIntegratorOptions<N> integrator_options(const Case& c, const SolverOptions& s) {
  HybridIntegratorOptions<N> o;
  const double period = c.excitation.period_s();
  const double omega = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
  o.relative_tolerance = s.relative_tolerance;
  const double aw = s.absolute_tolerance_m;
  o.absolute_tolerance = {aw, aw * omega, aw, aw * omega, s.relative_tolerance * initial_mass(c.load_mass), aw * 1e5};
  o.max_step = s.max_step_s > 0.0 ? s.max_step_s : period / 5.0;
  o.fixed_step = s.rk4_step_s > 0.0 ? s.rk4_step_s : period / 2000.0;
  o.min_step = s.min_step_s;
  o.max_steps = s.max_steps;
  o.guard_samples = s.guard_samples_per_step;
  return o;
}

/// Scales of Rodas4's finite-difference Jacobian of the machine (the model has no analytic
/// one): 1 mm, 1 mm times omega, the initial load mass, 1 J; the period for time.
JacobianDifferences<kStateSize> jacobian_differences(const Case& c) {
  JacobianDifferences<kStateSize> d;
  const double omega = 2.0 * std::numbers::pi * c.excitation.frequency_hz;
  constexpr double kLengthScale_m = 1e-3;
  d.scale = {kLengthScale_m, kLengthScale_m * omega, kLengthScale_m, kLengthScale_m * omega,
             std::max(initial_mass(c.load_mass), 1e-6), 1.0};
  d.time_scale_s = c.excitation.period_s();
  return d;
}

/// Why the run ended, for a person (SimulationResult::status_message).
std::string status_message(RunStatus status, double t) {
  const std::string at = " at t = " + std::to_string(t) + " s";
  switch (status) {
    case RunStatus::Finished: return "reached the end time";
    case RunStatus::StoppedByObserver: return "stopped early at the caller's request";
    case RunStatus::StoppedByEvent: return "stopped by an event" + at;
    case RunStatus::Cancelled: return "cancelled";
    case RunStatus::Diverged: return "state not finite or beyond solver.divergence_bound" + at;
    case RunStatus::StepSizeUnderflow: return "step size fell below solver.min_step" + at;
    case RunStatus::EventPileUp: return "events piled up at one instant (Zeno)" + at;
    case RunStatus::MaxStepsExceeded: return "solver.max_steps reached" + at;
    case RunStatus::MemoryBudgetExceeded:
      return "solver.max_memory reached" + at + ": the run holds more rows, impacts or samples than its budget";
  }
  return "unknown";
}

static_assert(SolverOptions::kMaxGuardSamples == kMaxGuardSamples,
              "solver.guard_samples is validated against the integrator's limit");

// The contracts of the integrator, met by the machine and its recorder.
static_assert(HybridSystem<MachineSystem<KelvinVoigtContact>>);
static_assert(HybridSystem<MachineSystem<NewtonRestitutionContact>>);
static_assert(HybridObserver<detail::RunRecorder<KelvinVoigtContact>, MachineSystem<KelvinVoigtContact>,
                             DormandPrince54<kStateSize>::Dense>);
static_assert(HybridStepper<DormandPrince54<kStateSize>, kStateSize>);
static_assert(HybridStepper<RungeKutta4<kStateSize>, kStateSize>);
static_assert(HybridStepper<DormandPrince853<kStateSize>, kStateSize>);
static_assert(HybridStepper<Rodas4<kStateSize>, kStateSize>);
static_assert(HybridStepper<ExactFlightStepper<MachineSystem<KelvinVoigtContact>>, kStateSize>);

template <class Law>
void run_machine(const Case& c, const Law& law, const MachineState& start, double t_end, const SimulateOptions& options,
                 SimulationResult& result) {
  // Rigid law: rebounds lower than the position tolerance are summed to their accumulation
  // point (MachineSystem::begin_accumulation).
  MachineSystem<Law> system(c, law, start, options.solver.divergence_bound_m, options.solver.absolute_tolerance_m);
  detail::RunRecorder<Law> recorder(system, options, result, start.t_s, t_end);
  ContinuousState x = start.x;
  recorder.record_initial(x);
  const auto io = integrator_options<kStateSize>(c, options.solver);
  HybridIntegrationResult run;
  const IntegrationMethod method = resolved_method(c, options.solver, t_end - start.t_s);
  if (method == IntegrationMethod::RungeKutta4) {
    RungeKutta4<kStateSize> stepper;
    run = integrate_hybrid(system, stepper, start.t_s, x, t_end, io, recorder);
  } else if (method == IntegrationMethod::DormandPrince853) {
    DormandPrince853<kStateSize> stepper;
    run = integrate_hybrid(system, stepper, start.t_s, x, t_end, io, recorder);
  } else if (method == IntegrationMethod::ExactFlight) {
    // The fall-back (no closed form) is dop853's run exactly.
    ExactFlightStepper<MachineSystem<Law>> stepper(system, c);
    run = integrate_hybrid(system, stepper, start.t_s, x, t_end, io, recorder);
  } else if (method == IntegrationMethod::Rosenbrock) {
    Rodas4<kStateSize> stepper(jacobian_differences(c));
    run = integrate_hybrid(system, stepper, start.t_s, x, t_end, io, recorder);
  } else {
    DormandPrince54<kStateSize> stepper;
    run = integrate_hybrid(system, stepper, start.t_s, x, t_end, io, recorder);
  }
  result.status = run.status == RunStatus::Cancelled && recorder.memory_exceeded() ? RunStatus::MemoryBudgetExceeded
                                                                                   : run.status;
  result.stats = {run.counters.steps, run.counters.rejected_steps, run.counters.rhs_evaluations, run.counters.events};
  result.final_state = {run.t, x, system.mode(), system.mass_at_floor()};
  result.final_mass_kg = system.load_mass(run.t, x);
  result.dissipated_energy_j = x[kEnergy];
  result.frame_amplitude_m = recorder.frame_amplitude();
  result.load_amplitude_m = recorder.load_amplitude();
  result.status_message = status_message(result.status, run.t);
}

}  // namespace

MachineState initial_state(const Case& c) {
  MachineState s;
  s.t_s = 0.0;
  ContinuousState& x = s.x;
  x.fill(0.0);
  switch (c.initial.kind) {
    case InitialConditionKind::Zero: break;
    case InitialConditionKind::StaticEquilibrium: {
      const StaticEquilibrium eq = static_equilibrium(c);
      x[kW1] = eq.w1_m;
      x[kW2] = eq.w2_m;
      break;
    }
    case InitialConditionKind::Given:
      x[kW1] = c.initial.w1_m;
      x[kV1] = c.initial.v1_mps;
      x[kW2] = c.initial.w2_m;
      x[kV2] = c.initial.v2_mps;
      break;
  }
  if (c.excitation.kind == ExcitationKind::PrescribedMotion) {
    // The frame follows its prescribed motion from the start.
    const double w1 = c.excitation.prescribed_position(0.0), v1 = c.excitation.prescribed_velocity(0.0);
    if (c.initial.kind != InitialConditionKind::Given) {
      x[kW2] += w1 - x[kW1];
      x[kV2] += v1 - x[kV1];
    }
    x[kW1] = w1;
    x[kV1] = v1;
  }
  x[kMass] = initial_mass(c.load_mass);
  s.mode = consistent_contact_mode(c, x);
  return s;
}

ContactMode consistent_contact_mode(const Case& c, const ContinuousState& x) {
  return std::visit(InitialMode{c, x}, c.contact);
}

SimulationResult simulate_from(const Case& c, const MachineState& start, double t_end_s,
                               const SimulateOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  check_run_cost(c, options.solver, t_end_s - start.t_s);
  SimulationResult result;
  if (options.output.timeseries && options.output.sample_rate_hz > 0.0) {
    const double rows = (t_end_s - start.t_s) * options.output.sample_rate_hz + 2.0;
    // Budget of the recorded series, kept in memory (9 columns of 8 bytes per row) or streamed
    // to disk through on_timeseries_row (about 130 bytes of CSV per row): bounded either way.
    if (!(rows <= kMaxTimeSeriesRows))
      throw InvalidCase(
          "output.sample_rate",
          fmt::format("{:.4g} Hz over {:.4g} s asks for {:.3g} time-series rows ({:.3g} GB), more than "
                      "the {:.0e} rows a run may record; lower output.sample_rate",
                      options.output.sample_rate_hz, t_end_s - start.t_s, rows, rows * 72e-9, kMaxTimeSeriesRows));
    if (!options.on_timeseries_row && rows > 0.0 && rows < 5e7) {
      // Reserved up to half the memory budget (solver.max_memory, counted by capacity; the
      // other half for the impacts and samples): a longer series grows past it and ends the
      // run as memory_budget_exceeded.
      const double budget_rows = 0.5 * options.solver.max_memory_mb * 1e6 / (9.0 * sizeof(double));
      const auto n = static_cast<std::size_t>(std::min(rows, budget_rows));
      TimeSeries& s = result.series;
      for (auto* v : {&s.t_s, &s.w1_m, &s.w2_m, &s.v1_mps, &s.v2_mps, &s.m2_kg, &s.contact_force_n, &s.support_force_n,
                      &s.dissipated_energy_j})
        v->reserve(n);
    }
  }
  std::visit([&](const auto& law) { run_machine(c, law, start, t_end_s, options, result); }, c.contact);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

SimulationResult simulate(const Case& c, const SimulateOptions& options) {
  validate(c);
  validate(options.solver);
  validate(options.output);
  return simulate_from(c, initial_state(c), c.duration_s, options);
}

}  // namespace vibroimpact
