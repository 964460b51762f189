// SPDX-License-Identifier: MIT
// The stepping loop makes no heap allocation (sweeps run it millions of times). Reference:
// a counting replacement of the global operator new, as in Drake's
// systems/analysis/test/simulator_limit_malloc_test.cc. The machine system, the stepper and
// a do-nothing observer are built outside the counted region, as run_machine() does in
// simulate.cpp; only integrate_hybrid() itself is counted.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <numbers>
#include <variant>

#include "support/physics_helpers.hpp"
#include "vibroimpact/integration/hybrid_integrator.hpp"
#include "vibroimpact/integration/rosenbrock.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/exact_flight.hpp"
#include "vibroimpact/simulation/machine_system.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void* counted_allocation(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  if (void* p = std::malloc(size)) return p;
  throw std::bad_alloc();
}

void* counted_aligned_allocation(std::size_t size, std::align_val_t alignment) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(alignment);
  const std::size_t rounded = (std::max<std::size_t>(size, 1) + a - 1) / a * a;
  if (void* p = std::aligned_alloc(a, rounded)) return p;
  throw std::bad_alloc();
}

/// Counts the allocations made while it is alive.
class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations.store(0);
    g_counting.store(true);
  }
  ~AllocationCounter() { g_counting.store(false); }
  long count() const { return g_allocations.load(); }
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
};

}  // namespace

void* operator new(std::size_t size) { return counted_allocation(size); }
void* operator new[](std::size_t size) { return counted_allocation(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_allocation(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_allocation(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t a) { return counted_aligned_allocation(size, a); }
void* operator new[](std::size_t size, std::align_val_t a) { return counted_aligned_allocation(size, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace vibroimpact;
using namespace vibroimpact::testing;

namespace {

/// Integrator options as simulate() derives them from the solver options.
HybridIntegratorOptions<kStateSize> machine_options(const Case& c, const SolverOptions& s) {
  HybridIntegratorOptions<kStateSize> o;
  const double omega = kTwoPi * c.excitation.frequency_hz;
  const double aw = s.absolute_tolerance_m;
  o.relative_tolerance = s.relative_tolerance;
  o.absolute_tolerance = {aw, aw * omega, aw, aw * omega, s.relative_tolerance * initial_mass(c.load_mass), aw * 1e5};
  o.max_step = c.excitation.period_s() / 5.0;
  o.fixed_step = c.excitation.period_s() / 2000.0;
  o.guard_samples = s.guard_samples_per_step;
  return o;
}

struct RunCounts {
  long allocations = -1;
  long events = 0;
  long steps = 0;
  long sticking_steps = 0;
  RunStatus status = RunStatus::Diverged;
};

/// Do-nothing observer that also notes how many steps were taken in the sticking mode.
template <class System>
struct ModeObserver {
  const System& system;
  CountingObserver counts;
  long sticking_steps = 0;
  template <class Dense>
  ObserverAction on_step(const Dense& dense) {
    if (system.mode() == ContactMode::Sticking) ++sticking_steps;
    return counts.on_step(dense);
  }
  template <class State, class Record>
  void on_event(std::size_t i, double t, const State& before, const State& after, const Record& record) {
    counts.on_event(i, t, before, after, record);
  }
};

/// Builds everything first, then counts the allocations of integrate_hybrid() alone.
template <class Stepper, class Law>
RunCounts count_allocations_in_loop(const Case& c, const SolverOptions& solver = {}) {
  validate(c);
  validate(solver);
  const Law& law = std::get<Law>(c.contact);
  const MachineState start = initial_state(c);
  MachineSystem<Law> system(c, law, start, solver.divergence_bound_m);
  Stepper stepper;
  const auto options = machine_options(c, solver);
  ModeObserver<MachineSystem<Law>> observer{system, {}, 0};
  ContinuousState x = start.x;
  RunCounts counts;
  HybridIntegrationResult result;
  {
    AllocationCounter counter;
    result = integrate_hybrid(system, stepper, start.t_s, x, c.duration_s, options, observer);
    counts.allocations = counter.count();
  }
  counts.events = observer.counts.events;
  counts.steps = observer.counts.steps;
  counts.sticking_steps = observer.sticking_steps;
  counts.status = result.status;
  return counts;
}

}  // namespace

// The counter itself works (otherwise zero would prove nothing).
TEST(NoAllocation, CounterSeesAnAllocation) {
  long seen = 0;
  {
    AllocationCounter counter;
    auto* p = new double[4];
    seen = counter.count();
    delete[] p;
  }
  EXPECT_EQ(seen, 1);
}

// The paper's machine (Kelvin-Voigt contact, support damping) from rest, 3 s: ~48 impacts.
TEST(NoAllocation, SteppingThePaperCaseDoesNotAllocate) {
  Case c;
  c.duration_s = 3.0;
  const RunCounts n = count_allocations_in_loop<DormandPrince54<kStateSize>, KelvinVoigtContact>(c);
  EXPECT_EQ(n.status, RunStatus::Finished);
  EXPECT_GT(n.events, 90);  // onset + peak + release per impact
  EXPECT_EQ(n.allocations, 0) << "heap allocations in the stepping loop (" << n.steps << " steps)";
}

// Dual springs: the stage kink is an extra guard and extra events.
TEST(NoAllocation, SteppingWithDualSpringsDoesNotAllocate) {
  Case c;
  c.duration_s = 3.0;
  c.support = dual_spring(5.28e6, 3.0e6, 0.040, 127680.0);  // offset inside the frame's swing
  const RunCounts n = count_allocations_in_loop<DormandPrince54<kStateSize>, KelvinVoigtContact>(c);
  EXPECT_EQ(n.status, RunStatus::Finished);
  EXPECT_GT(n.events, 120);
  EXPECT_EQ(n.allocations, 0) << "heap allocations in the stepping loop (" << n.steps << " steps)";
}

// The paper's fixed-step RK4.
TEST(NoAllocation, SteppingWithRungeKutta4DoesNotAllocate) {
  Case c;
  c.duration_s = 1.0;
  SolverOptions rk4;
  rk4.method = IntegrationMethod::RungeKutta4;
  const RunCounts n = count_allocations_in_loop<RungeKutta4<kStateSize>, KelvinVoigtContact>(c, rk4);
  EXPECT_EQ(n.status, RunStatus::Finished);
  EXPECT_GT(n.events, 20);
  EXPECT_EQ(n.allocations, 0) << "heap allocations in the stepping loop (" << n.steps << " steps)";
}

// Dormand-Prince 8(5,3): its 16 stages are fixed-size members.
TEST(NoAllocation, SteppingWithDop853DoesNotAllocate) {
  Case c;
  c.duration_s = 3.0;
  SolverOptions dop853;
  dop853.method = IntegrationMethod::DormandPrince853;
  const RunCounts n = count_allocations_in_loop<DormandPrince853<kStateSize>, KelvinVoigtContact>(c, dop853);
  EXPECT_EQ(n.status, RunStatus::Finished);
  EXPECT_GT(n.events, 90);
  EXPECT_EQ(n.allocations, 0) << "heap allocations in the stepping loop (" << n.steps << " steps)";
}

// solver.method = "exact_flight": the closed-form flight segments and dop853's stages are
// fixed-size members of the stepper (built, like the system, outside the counted region).
TEST(NoAllocation, SteppingWithExactFlightDoesNotAllocate) {
  Case c;
  c.duration_s = 3.0;
  c.load_mass = EnergyDissipationMassLaw{5000.0, 2500.0, 4.9e-3};
  SolverOptions solver;
  solver.method = IntegrationMethod::ExactFlight;
  const KelvinVoigtContact& law = std::get<KelvinVoigtContact>(c.contact);
  const MachineState start = initial_state(c);
  MachineSystem<KelvinVoigtContact> system(c, law, start, solver.divergence_bound_m);
  ExactFlightStepper<MachineSystem<KelvinVoigtContact>> stepper(system, c);
  ASSERT_TRUE(stepper.flight_is_exact());
  const auto options = machine_options(c, solver);
  ModeObserver<MachineSystem<KelvinVoigtContact>> observer{system, {}, 0};
  ContinuousState x = start.x;
  long allocations = -1;
  HybridIntegrationResult result;
  {
    AllocationCounter counter;
    result = integrate_hybrid(system, stepper, start.t_s, x, c.duration_s, options, observer);
    allocations = counter.count();
  }
  EXPECT_EQ(result.status, RunStatus::Finished);
  EXPECT_GT(observer.counts.events, 90);
  EXPECT_EQ(allocations, 0) << "heap allocations in the stepping loop (" << observer.counts.steps << " steps)";
}

// Rodas4 (Rosenbrock): its Jacobian, LU and stages are Eigen fixed-size members.
TEST(NoAllocation, SteppingWithRosenbrockDoesNotAllocate) {
  Case c;
  c.duration_s = 1.0;
  SolverOptions rosenbrock;
  rosenbrock.method = IntegrationMethod::Rosenbrock;
  const RunCounts n = count_allocations_in_loop<Rodas4<kStateSize>, KelvinVoigtContact>(c, rosenbrock);
  EXPECT_EQ(n.status, RunStatus::Finished);
  EXPECT_GT(n.events, 20);
  EXPECT_EQ(n.allocations, 0) << "heap allocations in the stepping loop (" << n.steps << " steps)";
}

// The energy mass law reaching its floor, and a piecewise-linear law with breakpoints.
TEST(NoAllocation, SteppingWithVariableMassDoesNotAllocate) {
  Case c;
  c.duration_s = 3.0;
  c.load_mass = EnergyDissipationMassLaw{5000.0, 2500.0, 1.0};
  RunCounts n = count_allocations_in_loop<DormandPrince54<kStateSize>, KelvinVoigtContact>(c);
  EXPECT_EQ(n.status, RunStatus::Finished);
  EXPECT_EQ(n.allocations, 0) << "energy law: heap allocations in the stepping loop";
  c.load_mass = PiecewiseLinearMassLoss{5000.0, 1.0, 4000.0, 2500.0, 2.0};
  n = count_allocations_in_loop<DormandPrince54<kStateSize>, KelvinVoigtContact>(c);
  EXPECT_EQ(n.status, RunStatus::Finished);
  EXPECT_EQ(n.allocations, 0) << "piecewise-linear law: heap allocations in the stepping loop";
}

// The rigid law on a vibrating table: impacts, chattering, sticking and lift-off.
TEST(NoAllocation, SteppingTheRigidLawWithStickingDoesNotAllocate) {
  Case c = fixed_wall_case(9.81);
  const double omega = kTwoPi * 16.0;
  c.excitation.motion_amplitude_m = 1.5 * 9.81 / (omega * omega);  // table acceleration 1.5 g
  c.contact = NewtonRestitutionContact{0.5, 1e-3};
  c.duration_s = 2.0;
  const RunCounts n =
      count_allocations_in_loop<DormandPrince54<kStateSize>, NewtonRestitutionContact>(c, tight_run_options().solver);
  EXPECT_EQ(n.status, RunStatus::Finished);
  EXPECT_GT(n.events, 30);
  EXPECT_GT(n.sticking_steps, 0) << "the load never stuck: the sticking branch was not exercised";
  EXPECT_EQ(n.allocations, 0) << "heap allocations in the stepping loop (" << n.steps << " steps)";
}
