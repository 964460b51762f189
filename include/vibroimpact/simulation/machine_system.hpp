// SPDX-License-Identifier: MIT
#pragma once
// The two-body vibroimpact machine as a hybrid system for integrate_hybrid():
// continuous state (w1, v1, w2, v2, m2, E), a contact mode, and the guards of that mode.
//
//   frame:  m1 w1'' = m1 g + F - R(w1) - H v1 + f_exc(t)        (or w1 prescribed)
//   load:   m2 w2'' = m2 g - F [+ (u - v2) dm2/dt]              (Meshchersky option)
//   mass:   dm2/dt = -Ke max(N, 0) (energy law) or the prescribed law's rate
//   energy: dE/dt  = N = (F - F_el(delta)) * delta_dot           (power dissipated in contact)
// F is the contact law's force in Pressing mode, 0 when Separated, and the constraint force
// m2 (g - a) when Sticking (rigid law). Guards per mode:
//   Separated: delta rises through 0 (onset / rigid impact); soft laws also: raw force rises
//              through 0 while delta > 0 (contact resumes before the surface has recovered)
//   Pressing:  raw force falls through 0 (release); delta falls through 0 (release, Hertz-like)
//   Sticking:  constraint force falls through 0 (the load lifts off)
//   always:    w1 crosses each spring stage's offset (kink); m2 reaches the floor (energy law);
//              t reaches a breakpoint of a prescribed mass law.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <variant>
#include <vector>

#include "vibroimpact/integration/event_location.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/machine_state.hpp"

namespace vibroimpact {

enum class MachineEvent {
  None,
  ContactOnset,    // soft contact begins
  ContactRelease,  // soft contact force pulse ends
  ForcePeak,       // soft contact force passes its maximum (dF/dt falls through 0)
  RigidImpact,     // rigid (Newton) impact, velocities reset, load bounces
  StickStart,      // rigid impact ended in sticking (chattering accumulated)
  StickRelease,    // sticking load lifts off
  StageSwitch,     // a support spring stage engaged or disengaged
  MassFloor,       // energy law reached the final mass
  MassBreakpoint,  // prescribed mass law kink
};

/// What happened at a located event: filled by MachineSystem::on_guard and handed by the
/// integrator to the observer's on_event (the recorder reads impacts from it).
struct MachineEventInfo {
  MachineEvent kind = MachineEvent::None;
  double impulse_n_s = 0.0;    // rigid impact
  double energy_jump_j = 0.0;  // dissipated at the event itself
};

template <class Law>
class MachineSystem {
 public:
  static constexpr std::size_t kDimension = kStateSize;
  static constexpr bool kRigid = is_rigid_contact_v<Law>;
  static constexpr std::size_t kMaxGuards = 4 + MultiStageSpring::kMaxStages + 2;
  using EventRecord = MachineEventInfo;

  /// divergence_bound_m: |w1| or |w2| beyond it makes a state invalid (SolverOptions).
  /// chatter_height_m: rigid law only; rebounds lower than this are summed to their
  /// accumulation point (begin_accumulation); 0 resolves every rebound.
  MachineSystem(const Case& c, const Law& law, const MachineState& start, double divergence_bound_m,
                double chatter_height_m = 0.0)
      : case_(c),
        law_(law),
        divergence_bound_m_(divergence_bound_m),
        chatter_height_m_(chatter_height_m),
        mode_(start.mode),
        mass_at_floor_(start.mass_at_floor) {
    kinematic_ = c.excitation.kind == ExcitationKind::PrescribedMotion;
    mass_state_ = mass_is_state(c.load_mass);
    constant_mass_ = std::holds_alternative<ConstantMass>(c.load_mass);
    final_mass_ = final_mass(c.load_mass);
    if (const auto* e = std::get_if<EnergyDissipationMassLaw>(&c.load_mass)) ke_ = e->ke_kg_per_j;
    for (double t : mass_law_breakpoints(c.load_mass))
      if (t > start.t_s) breakpoints_.push_back(t);
    breakpoint_count_ = breakpoints_.size();
    rebuild_guards();
  }

  ContactMode mode() const { return mode_; }
  bool mass_at_floor() const { return mass_at_floor_; }
  const Case& machine_case() const { return case_; }

  double load_mass(double t, const ContinuousState& x) const {
    if (constant_mass_) return final_mass_;
    if (mass_state_) return mass_at_floor_ ? final_mass_ : std::max(x[kMass], final_mass_);
    return prescribed_mass(case_.load_mass, t);
  }
  double support_force(const ContinuousState& x) const { return case_.support.support_force(x[kW1], x[kV1]); }
  /// Raw (unclamped) soft-law force at the state.
  double raw_contact_force(const ContinuousState& x) const {
    if constexpr (kRigid) return 0.0;
    else return law_.force(x[kW2] - x[kW1], x[kV2] - x[kV1]);
  }
  /// Contact force acting in the current mode, N (>= 0 in Pressing, constraint in Sticking).
  double contact_force(double t, const ContinuousState& x) const {
    switch (mode_) {
      case ContactMode::Separated: return 0.0;
      // Clamped: at a located release the raw force is a rounding error below zero.
      case ContactMode::Pressing: return std::max(0.0, raw_contact_force(x));
      case ContactMode::Sticking: return load_mass(t, x) * (case_.gravity_mps2 - stuck_acceleration(t, x));
    }
    return 0.0;
  }

  void derivative(double t, const ContinuousState& x, ContinuousState& dxdt) const {
    const double g = case_.gravity_mps2;
    const double m2 = load_mass(t, x);
    double force = 0.0, power = 0.0;
    if (mode_ == ContactMode::Pressing) {
      if constexpr (!kRigid) {
        const double delta = x[kW2] - x[kW1], delta_dot = x[kV2] - x[kV1];
        force = law_.force(delta, delta_dot);
        power = (force - law_.elastic_force(delta)) * delta_dot;
      }
    }
    double dm = 0.0;
    if (mass_state_) dm = mass_at_floor_ ? 0.0 : -ke_ * std::max(power, 0.0);
    else if (!constant_mass_) dm = prescribed_mass_rate(case_.load_mass, t);

    dxdt[kW1] = x[kV1];
    dxdt[kW2] = x[kV2];
    dxdt[kMass] = dm;
    dxdt[kEnergy] = power;
    if (mode_ == ContactMode::Sticking) {
      const double a = stuck_acceleration(t, x);
      dxdt[kV1] = a;
      dxdt[kV2] = a;
      return;
    }
    dxdt[kV1] = kinematic_ ? case_.excitation.prescribed_acceleration(t)
                           : g + (force - support_force(x) + frame_force(t)) / case_.frame_mass_kg;
    double load_force = m2 * g - force;
    if (case_.reactive_term == ReactiveTerm::Meshchersky) load_force += (case_.fragment_velocity_mps - x[kV2]) * dm;
    dxdt[kV2] = load_force / m2;
  }

  std::size_t guard_count() const { return guard_count_; }
  CrossingDirection guard_direction(std::size_t i) const { return guards_[i].direction; }
  /// The force-rate guard (peak location) costs a right-hand side per evaluation and crosses
  /// once per pulse: it is checked at step ends only. All others are scanned for grazes.
  bool guard_is_scanned(std::size_t i) const { return guards_[i].kind != GuardKind::ForceRate; }

  double guard(std::size_t i, double t, const ContinuousState& x) const {
    const Guard& gd = guards_[i];
    switch (gd.kind) {
      case GuardKind::Penetration: return x[kW2] - x[kW1];
      case GuardKind::RawForce: return raw_contact_force(x);
      case GuardKind::ForceRate: return contact_force_rate(t, x);
      case GuardKind::RecoveringContact: {
        // Positive exactly when the surfaces overlap and the law pushes. Continuous in
        // delta (no jump up through zero at delta = 0), which keeps the root finder fast;
        // the scale only sets the units of the negative branch.
        constexpr double kScale_n_per_m = 1e6;
        const double delta = x[kW2] - x[kW1];
        return delta > 0.0 ? std::min(kScale_n_per_m * delta, raw_contact_force(x)) : kScale_n_per_m * delta;
      }
      case GuardKind::StickForce: return contact_force(t, x);
      case GuardKind::AccumulationPoint: return t - accumulation_.time_s;
      case GuardKind::SpringStage: return x[kW1] - case_.support.extra_stages[gd.index].offset_m;
      case GuardKind::MassFloor: return x[kMass] - final_mass_;
      case GuardKind::Breakpoint: return t - breakpoints_[gd.index];
    }
    return 1.0;
  }

  /// The reset at guard i's crossing at t: switches the mode, applies velocity and energy
  /// jumps to x, and describes the event in `event` (kind None: nothing to record).
  EventResponse on_guard(std::size_t i, double t, ContinuousState& x, MachineEventInfo& event) {
    const Guard gd = guards_[i];
    event = {};
    switch (gd.kind) {
      case GuardKind::Penetration:
        if (mode_ == ContactMode::Separated) {
          if constexpr (kRigid) rigid_impact(t, x, event);
          else begin_pressing(event);
        } else {
          release(x, event);
        }
        break;
      case GuardKind::RecoveringContact: begin_pressing(event); break;
      case GuardKind::RawForce: release(x, event); break;
      case GuardKind::ForceRate:
        // Alternate between looking for a maximum and a minimum of the force, so that a
        // state a hair before the located peak cannot fire the same peak again.
        if (force_rate_direction_ == CrossingDirection::Falling) {
          event.kind = MachineEvent::ForcePeak;
          force_rate_direction_ = CrossingDirection::Rising;
        } else {
          force_rate_direction_ = CrossingDirection::Falling;
        }
        break;
      case GuardKind::StickForce:
        mode_ = ContactMode::Separated;
        accumulation_ = {};
        event.kind = MachineEvent::StickRelease;
        break;
      case GuardKind::AccumulationPoint:
        // The summed chattering sequence ends here: sticking begins (begin_accumulation).
        event.kind = MachineEvent::StickStart;
        event.impulse_n_s = accumulation_.impulse_n_s;
        event.energy_jump_j = accumulation_.energy_j;
        accumulation_ = {};
        break;
      case GuardKind::SpringStage: event.kind = MachineEvent::StageSwitch; break;
      case GuardKind::MassFloor:
        mass_at_floor_ = true;
        x[kMass] = final_mass_;
        event.kind = MachineEvent::MassFloor;
        break;
      case GuardKind::Breakpoint:
        event.kind = MachineEvent::MassBreakpoint;
        ++next_breakpoint_;
        break;
    }
    rebuild_guards();
    return EventResponse::Continue;
  }

  bool state_is_valid(const ContinuousState& x) const {
    for (double v : x)
      if (!std::isfinite(v)) return false;
    const double bound = divergence_bound_m_;
    return std::abs(x[kW1]) < bound && std::abs(x[kW2]) < bound;
  }

 private:
  enum class GuardKind {
    Penetration,
    RawForce,
    ForceRate,
    RecoveringContact,
    StickForce,
    AccumulationPoint,
    SpringStage,
    MassFloor,
    Breakpoint
  };
  struct Guard {
    GuardKind kind = GuardKind::Penetration;
    CrossingDirection direction = CrossingDirection::Rising;
    std::size_t index = 0;
  };

  void add_guard(GuardKind kind, CrossingDirection d, std::size_t index = 0) {
    guards_[guard_count_++] = Guard{kind, d, index};
  }

  void rebuild_guards() {
    guard_count_ = 0;
    switch (mode_) {
      case ContactMode::Separated:
        add_guard(GuardKind::Penetration, CrossingDirection::Rising);
        if constexpr (!kRigid) add_guard(GuardKind::RecoveringContact, CrossingDirection::Rising);
        break;
      case ContactMode::Pressing:
        add_guard(GuardKind::RawForce, CrossingDirection::Falling);
        add_guard(GuardKind::Penetration, CrossingDirection::Falling);
        // The force peak is located as an event so that it is read off an integrated state,
        // not off the interpolant: peak forces are then as accurate as the integration.
        add_guard(GuardKind::ForceRate, force_rate_direction_);
        break;
      case ContactMode::Sticking:
        add_guard(GuardKind::StickForce, CrossingDirection::Falling);
        if (accumulation_.pending) add_guard(GuardKind::AccumulationPoint, CrossingDirection::Rising);
        break;
    }
    for (std::size_t s = 0; s < case_.support.extra_count; ++s)
      add_guard(GuardKind::SpringStage, CrossingDirection::Either, s);
    if (mass_state_ && !mass_at_floor_) add_guard(GuardKind::MassFloor, CrossingDirection::Falling);
    if (next_breakpoint_ < breakpoint_count_)
      add_guard(GuardKind::Breakpoint, CrossingDirection::Rising, next_breakpoint_);
  }

  /// dF/dt along the trajectory in Pressing mode: the law's directional derivative along
  /// (delta_dot, delta_ddot), by a central difference over a short time increment.
  double contact_force_rate(double t, const ContinuousState& x) const {
    if constexpr (kRigid) return 0.0;
    else {
      ContinuousState dxdt;
      derivative(t, x, dxdt);
      const double delta = x[kW2] - x[kW1], rate = x[kV2] - x[kV1];
      const double accel = dxdt[kV2] - dxdt[kV1];
      constexpr double dt = 1e-7;  // s; the contact time scale is ~1e-2 s
      return (law_.force(delta + dt * rate, rate + dt * accel) - law_.force(delta - dt * rate, rate - dt * accel)) /
             (2.0 * dt);
    }
  }

  /// Common acceleration of frame and load while stuck together.
  double stuck_acceleration(double t, const ContinuousState& x) const {
    if (kinematic_) return case_.excitation.prescribed_acceleration(t);
    const double m2 = load_mass(t, x), m1 = case_.frame_mass_kg;
    return case_.gravity_mps2 + (frame_force(t) - support_force(x)) / (m1 + m2);
  }
  /// Force of the vibrator on the frame, positive down, N (its phase in turns, whole turns
  /// removed: model/excitation.hpp).
  double frame_force(double t) const { return case_.excitation.frame_force(t); }

  /// Start of a soft force pulse: the next force extremum sought is its peak.
  void begin_pressing(MachineEventInfo& event) {
    mode_ = ContactMode::Pressing;
    force_rate_direction_ = CrossingDirection::Falling;
    event.kind = MachineEvent::ContactOnset;
  }

  /// End of a soft force pulse: elastic energy still stored in the contact is lost.
  void release(ContinuousState& x, MachineEventInfo& event) {
    mode_ = ContactMode::Separated;
    event.kind = MachineEvent::ContactRelease;
    if constexpr (!kRigid) {
      const double stored = std::max(0.0, law_.elastic_energy(x[kW2] - x[kW1]));
      x[kEnergy] += stored;
      event.energy_jump_j = stored;
      lose_mass(x, stored);
    }
  }

  void lose_mass(ContinuousState& x, double energy_j) {
    if (!mass_state_ || mass_at_floor_) return;
    x[kMass] -= ke_ * energy_j;
    if (x[kMass] <= final_mass_) {
      x[kMass] = final_mass_;
      mass_at_floor_ = true;
    }
  }

  /// Newton impact: relative velocity reverses with factor e; momentum is conserved (the
  /// frame's velocity is kept when its motion is prescribed). Slow impacts end in sticking,
  /// and so do plastic ones (e = 0); a chattering sequence is summed (begin_accumulation).
  void rigid_impact(double t, ContinuousState& x, MachineEventInfo& event) {
    if constexpr (kRigid) {
      const double m2 = load_mass(t, x);
      const double approach = x[kV2] - x[kV1];  // > 0
      const double mu = reduced_mass(m2);
      const bool stick = approach < law_.sticking_velocity_mps || law_.restitution == 0.0;
      const double e = stick ? 0.0 : law_.restitution;
      const double impulse = mu * (1.0 + e) * approach;  // upward on the load, downward on the frame
      apply_impulse(x, impulse, m2);
      x[kW2] = x[kW1];
      const double dissipated = 0.5 * mu * (1.0 - e * e) * approach * approach;
      x[kEnergy] += dissipated;
      lose_mass(x, dissipated);
      event.kind = stick ? MachineEvent::StickStart : MachineEvent::RigidImpact;
      event.impulse_n_s = impulse;
      event.energy_jump_j = dissipated;
      if (stick) {
        mode_ = ContactMode::Sticking;
        // A stuck load whose constraint force is already negative lifts off at once.
        if (contact_force(t, x) < 0.0) mode_ = ContactMode::Separated;
      } else {
        begin_accumulation(t, x, e * approach);
      }
    }
  }

  double reduced_mass(double m2) const {
    const double m1 = case_.frame_mass_kg;
    return kinematic_ ? m2 : m1 * m2 / (m1 + m2);
  }
  /// An impulse J upward on the load and downward on the frame (unless the frame is driven).
  void apply_impulse(ContinuousState& x, double impulse, double m2) const {
    x[kV2] -= impulse / m2;
    if (!kinematic_) x[kV1] += impulse / case_.frame_mass_kg;
  }

  /// Accumulation of impacts (complete chattering). Just after an impact the load leaves
  /// the grid at the relative speed u; under a relative acceleration a > 0 (load towards the
  /// grid) that is constant over the sequence, the rebounds last 2u/a, 2ue/a, 2ue^2/a, ... and
  /// accumulate, after infinitely many impacts, at
  ///   t_inf = t + 2 u / (a (1 - e)),
  /// where the load comes to rest on the grid (Nordmark & Piiroinen, Nonlinear Dyn. 58 (2009)
  /// 85; the accumulation used by event-driven schemes such as Siconos). The sum is taken when
  /// the next rebound's apex u^2 / (2a) is below chatter_height_m and a changes by less than
  /// kChatterAccelerationChange of itself over [t, t_inf]: the load is caught now (a
  /// momentum-conserving plastic catch, dissipating the remaining relative kinetic energy
  /// mu u^2 / 2), stays on the grid, and sticking is reported at t_inf (AccumulationPoint guard).
  /// The sequence's impulse mu u (1 + e) / (1 - e) goes into that StickStart record.
  void begin_accumulation(double t, ContinuousState& x, double u) {
    constexpr double kChatterAccelerationChange = 1e-3;
    const double e = law_.restitution;
    if (!(e < 1.0) || !(chatter_height_m_ > 0.0)) return;
    ContinuousState dxdt, ahead, dxdt_ahead;
    derivative(t, x, dxdt);  // Separated mode: free flight
    const double a = dxdt[kV2] - dxdt[kV1];
    if (!(a > 0.0) || !(u * u <= 2.0 * a * chatter_height_m_)) return;
    const double remaining = 2.0 * u / (a * (1.0 - e));
    for (std::size_t i = 0; i < kDimension; ++i) ahead[i] = x[i] + remaining * dxdt[i];
    derivative(t + remaining, ahead, dxdt_ahead);
    const double a_ahead = dxdt_ahead[kV2] - dxdt_ahead[kV1];
    if (!(std::abs(a_ahead - a) <= kChatterAccelerationChange * a)) return;
    const double m2 = load_mass(t, x), mu = reduced_mass(m2);
    apply_impulse(x, -mu * u, m2);  // relative velocity -u -> 0
    const double energy = 0.5 * mu * u * u;
    x[kEnergy] += energy;
    lose_mass(x, energy);
    mode_ = ContactMode::Sticking;
    accumulation_ = {true, t + remaining, mu * u * (1.0 + e) / (1.0 - e), energy};
  }

  const Case& case_;
  const Law& law_;
  double divergence_bound_m_;
  double chatter_height_m_ = 0.0;
  /// A summed chattering sequence whose accumulation point is still ahead (begin_accumulation).
  struct PendingAccumulation {
    bool pending = false;
    double time_s = 0.0;       // t_inf
    double impulse_n_s = 0.0;  // of the whole sequence
    double energy_j = 0.0;     // dissipated by the catch
  };
  PendingAccumulation accumulation_{};
  ContactMode mode_;
  bool mass_at_floor_ = false;
  bool kinematic_ = false;
  bool mass_state_ = false;
  bool constant_mass_ = false;
  double final_mass_ = 0.0;
  double ke_ = 0.0;
  std::vector<double> breakpoints_;  // filled once at construction
  std::size_t breakpoint_count_ = 0, next_breakpoint_ = 0;
  std::array<Guard, kMaxGuards> guards_{};
  std::size_t guard_count_ = 0;
  CrossingDirection force_rate_direction_ = CrossingDirection::Falling;  // next extremum sought
};

}  // namespace vibroimpact
