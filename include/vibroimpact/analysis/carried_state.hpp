// SPDX-License-Identifier: MIT
#pragma once
// A machine state of one case carried over to another: a step along a parameter (bifurcation
// branches, brute-force diagrams), a neighbouring grid point's attractor used as a start, a
// neighbour's orbit as a guess. The load keeps its motion relative to the frame, and a frame
// on a prescribed motion is put on the new case's motion.
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/machine_state.hpp"

namespace vibroimpact {

/// A state `s` of another case carried into case `c` at the same time s.t_s (a step along a
/// parameter): under a prescribed frame motion the frame is put on c's motion,
///   w1 = a sin(theta(t) + phi), v1 = a omega cos(theta(t) + phi),
/// and the load keeps its gap w2 - w1 and relative velocity v2 - v1 (the frame equation
/// integrates the prescribed acceleration, so a frame off its motion would drift); then a
/// contact mode consistent with the state. A frame driven by a force keeps its state.
MachineState carried_into(const Case& c, MachineState s);

/// `s` carried over to case `c` as a continuation step starts: moved to c's next stroboscopic
/// instant (the same excitation phase), with c's load mass (the frozen one of `o`, else the
/// initial one) and not at the mass floor, then carried_into(c, .) at that instant.
MachineState carried_over(const Case& c, MachineState s, const RegimeOptions& o);

}  // namespace vibroimpact
