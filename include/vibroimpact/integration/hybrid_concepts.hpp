// SPDX-License-Identifier: MIT
#pragma once
// The contracts between the hybrid integrator and what it integrates, as C++20 concepts:
// a HybridSystem (right-hand side, guards, resets), a HybridStepper (one step and its dense
// output) and a HybridObserver (sees every accepted step and every located event).
// integrate_hybrid() is constrained by them, so a system or observer that misses a member
// is rejected at the call with the unmet requirement named.
#include <concepts>
#include <cstddef>

#include "vibroimpact/integration/dormand_prince.hpp"
#include "vibroimpact/integration/event_location.hpp"

namespace vibroimpact {

/// What an observer asks of the integrator after seeing a step.
enum class ObserverAction {
  Continue,
  Stop,    // the observer has what it needs: the run ends with RunStatus::StoppedByObserver
  Cancel,  // the caller wants the run abandoned: RunStatus::Cancelled
};

/// Event record of a system whose events need no description beyond guard index and time.
struct NoEventRecord {};

/// A right-hand side x' = f(t, x) of dimension N (what a stepper evaluates).
template <class S, std::size_t N>
concept RightHandSide = requires(const S& s, double t, const Vector<N>& x, Vector<N>& dxdt) {
  s.derivative(t, x, dxdt);
};

/// A hybrid system: a smooth field in each mode, guards whose crossings end the mode, and a
/// reset applied at a located crossing.
///   kDimension, kMaxGuards   state size; most guards active at once
///   EventRecord              what on_guard reports of an event (NoEventRecord if nothing)
///   guard_count()            guards of the current mode
///   guard(i, t, x)           the i-th guard's value; it fires when its sign changes in
///   guard_direction(i)       this direction
///   guard_is_scanned(i)      false: checked at step ends only (cheap, for guards that cross
///                            at most once a step)
///   on_guard(i, t, x, rec)   the reset at guard i's crossing: may change x and the mode,
///                            fills rec, returns whether to go on
///   state_is_valid(x)        false: the run has diverged
template <class S>
concept HybridSystem = requires {
  typename S::EventRecord;
}
&&std::default_initializable<typename S::EventRecord>&& RightHandSide<S, S::kDimension>&& requires(
    S& s, const S& cs, std::size_t i, double t, Vector<S::kDimension>& x, typename S::EventRecord& record) {
  { S::kMaxGuards } -> std::convertible_to<std::size_t>;
  { cs.guard_count() } -> std::convertible_to<std::size_t>;
  { cs.guard(i, t, x) } -> std::convertible_to<double>;
  { cs.guard_direction(i) } -> std::same_as<CrossingDirection>;
  { cs.guard_is_scanned(i) } -> std::convertible_to<bool>;
  { s.on_guard(i, t, x, record) } -> std::same_as<EventResponse>;
  { cs.state_is_valid(x) } -> std::convertible_to<bool>;
};

/// Dense output over one step [t0, t1()]: evaluate(t, x) for t in it; truncate(t) cuts the
/// step at an event.
template <class D, std::size_t N>
concept DenseOutput = std::copyable<D> && requires(D& d, const D& cd, double t, Vector<N>& x) {
  { cd.t0 } -> std::convertible_to<double>;
  { cd.t1() } -> std::convertible_to<double>;
  cd.evaluate(t, x);
  d.truncate(t);
};

namespace detail {
/// The least right-hand side a stepper must accept (the integrator passes a wrapper).
template <std::size_t N>
struct RightHandSideArchetype {
  void derivative(double, const Vector<N>&, Vector<N>&) const {}
};
}  // namespace detail

/// A one-step method for states of dimension N: step(system, t, x, f, h, x_new, f_new, error)
/// takes one step of size h (f = f(t, x); writes the solution, its derivative and the
/// embedded error estimate, 0 for fixed-step methods); dense(x, f, x_new, f_new, out) fills
/// the dense output of the last step. kAdaptive: whether error estimates steer the step.
template <class M, std::size_t N>
concept HybridStepper = DenseOutput<typename M::Dense, N> &&
    requires(M& m, const M& cm, const detail::RightHandSideArchetype<N>& rhs, double t, double h, const Vector<N>& x,
             Vector<N>& out, typename M::Dense& dense) {
  { M::kAdaptive } -> std::convertible_to<bool>;
  m.step(rhs, t, x, x, h, out, out, out);
  cm.dense(x, x, x, x, dense);
};

/// An observer of a run of System with dense output Dense:
///   on_step(dense)      every accepted step (cut at the event on an event step); returns
///                       whether to go on
///   on_event(i, t, before, after, record)   every located event, after the reset
template <class O, class System, class Dense>
concept HybridObserver = requires(O& o, const Dense& dense, std::size_t i, double t,
                                  const Vector<System::kDimension>& x, const typename System::EventRecord& record) {
  { o.on_step(dense) } -> std::same_as<ObserverAction>;
  o.on_event(i, t, x, x, record);
};

}  // namespace vibroimpact
