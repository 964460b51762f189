// SPDX-License-Identifier: MIT
#pragma once
// A study axis: one numeric case key (formats/case_keys.hpp) and the values it takes, parsed
// from text such as "support.offset=20mm:45mm:64". Sweeps (analysis/sweep.hpp) vary one or
// two of them.
#include <string>
#include <string_view>
#include <vector>

#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/model/case.hpp"

namespace vibroimpact {

/// One varied key and its values (SI, in the order given).
struct SweepAxis {
  std::string key;             // dotted case key, e.g. "support.offset"
  std::vector<double> values;  // SI values, distinct
  std::string spec;            // the axis as written, "support.offset=20mm:45mm:64"
};

/// Parses one axis text against the case file (for the key's dimension; a solver.* or
/// output.* key varies the run settings):
///   KEY=FROM:TO:COUNT   COUNT >= 1 evenly spaced values from FROM to TO inclusive
///                       (FROM > TO runs downward; COUNT = 1 needs FROM = TO)
///   KEY=V1,V2,...       the listed values, in that order, distinct
/// Values are quantities with units ("20mm", "6 kN/m") or bare SI numbers. Throws InputError
/// with key "sweep.axes" and given() = SPEC (what(): "sweep.axes 'SPEC': why") for a malformed option, an unknown or
/// inapplicable key, a value of the wrong dimension, a bad count, repeated values, or a value the key rejects.
SweepAxis parse_sweep_axis(std::string_view spec, const CaseFile& c);

}  // namespace vibroimpact
