// SPDX-License-Identifier: MIT
#pragma once
// The brute-force bifurcation diagram drawn beside a continued branch (`continue`): at evenly
// spaced values p_i of one case key, the machine is simulated for a transient and then
// sampled stroboscopically, each value starting from the previous value's end state (carried
// into the new case: carried_into()). Samples are taken at t = phase_time + n T(p_i), the
// phase of the branch's orbit states, so that a stable branch and its diagram meet.
#include <cstddef>
#include <string>
#include <vector>

#include "vibroimpact/analysis/carried_state.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/model/run_settings.hpp"
#include "vibroimpact/simulation/machine_state.hpp"

namespace vibroimpact {

struct BruteForceOptions {
  std::string key;               // the case key varied (formats/case_keys)
  double from = 0.0, to = 0.0;   // SI, the range of the key
  int values = 40;               // parameter values, FROM and TO included
  int transient_periods = 100;   // excitation periods simulated before sampling, per value
  int sample_periods = 24;       // stroboscopic samples kept per value (the last ones)
  double phase_time_s = 0.0;     // s, samples at phase_time_s + n T: the branch's stroboscopic phase
  std::size_t coordinate = kW1;  // the state coordinate sampled (kW2 under a prescribed frame)
  SolverOptions solver{};
};

struct BruteForceDiagram {
  std::vector<double> parameter;  // SI, p_i of each sample
  std::vector<double> value;      // SI, the sampled coordinate
};

/// The diagram from `start` (a state of `base` or of the case at FROM). A value whose run does
/// not finish gives no samples, and the next one starts again from that case's initial state.
BruteForceDiagram brute_force_diagram(const Case& base, const MachineState& start, const BruteForceOptions& o);

}  // namespace vibroimpact
