// SPDX-License-Identifier: MIT
#pragma once
// A Case is the immutable description of one vibroimpact machine: masses, supports, contact,
// mass law, excitation, initial conditions, reactive term and the machine time to simulate.
// How to run it (integrator settings, what is recorded) is not part of it: that is
// model/run_settings.hpp, passed in the options of simulate() and of the analyses.
// It is a plain value: copy it, change a field, simulate again (sweeps do exactly this).
// All quantities are SI. The TOML reader (formats/case_file.hpp) fills it; validate() checks it.
#include <array>
#include <limits>
#include <string>

#include "vibroimpact/model/contact_laws.hpp"
#include "vibroimpact/model/excitation.hpp"
#include "vibroimpact/model/mass_laws.hpp"
#include "vibroimpact/model/support.hpp"

namespace vibroimpact {

/// How the reactive (variable-mass) term enters the load equation.
///  - None (paper, default): m2 w2'' = m2 g - F. Fragments leave with the load's velocity.
///  - Meshchersky: m2 w2'' = m2 g - F + (u - w2') dm2/dt, u = absolute velocity of the
///    ejected fragments (fragment_velocity_mps). u = 0 is d(m2 w2')/dt = m2 g - F, the term
///    dm2/dt * dw2/dt the paper neglects.
enum class ReactiveTerm { None, Meshchersky };

enum class InitialConditionKind { Zero, StaticEquilibrium, Given };

struct InitialConditions {
  InitialConditionKind kind = InitialConditionKind::Zero;
  // Used when kind == Given (m, m/s, positive down):
  double w1_m = 0.0, v1_mps = 0.0, w2_m = 0.0, v2_mps = 0.0;
};

struct Case {
  std::string name = "vibroimpact case";
  double frame_mass_kg = 15960.0;            // m1
  MassLaw load_mass = ConstantMass{5000.0};  // m2(t)
  double gravity_mps2 = 9.81;                // g, acts downward (positive)
  MultiStageSpring support = linear_spring(5.28e6, 127680.0);
  ContactLaw contact = KelvinVoigtContact{2e7, 127680.0};
  Excitation excitation{};
  InitialConditions initial{};
  ReactiveTerm reactive_term = ReactiveTerm::None;
  double fragment_velocity_mps = 0.0;  // u, for ReactiveTerm::Meshchersky
  double duration_s = 10.0;
};

/// Throws vibroimpact::InvalidCase naming the offending field when the case is not physical.
void validate(const Case& c);

/// Static equilibrium of the frame and the load resting on it (contact force = m2 g).
struct StaticEquilibrium {
  double w1_m, w2_m;
};
StaticEquilibrium static_equilibrium(const Case& c);

}  // namespace vibroimpact
