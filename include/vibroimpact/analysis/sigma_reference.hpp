// SPDX-License-Identifier: MIT
#pragma once
// The paper's load factor sigma = Fmax(k) / Fmax(1): the largest impact force of a regime over
// that of the harmonic (k = 1, impacting) regime of the same machine. The reference Fmax(1) is
// never invented and always stated. By precedence it is
//   1. the coexisting harmonic attractor of the same point with the largest basin
//      (coexisting_harmonic), then
//   2. the fallback of the caller: a given force (find_attractors), the single-spring machine
//      at the point (design/envelope_check), the nearest harmonic point along the first axis
//      (resolve_sigma in sweep.hpp), then
//   3. none, and sigma is NaN.
// This header holds what the three share: which regime may be a reference, and the ratio.
#include <limits>
#include <string>
#include <vector>

#include "vibroimpact/analysis/regime.hpp"

namespace vibroimpact {

/// The reference force of sigma and where it comes from.
struct SigmaReference {
  double force_n = std::numeric_limits<double>::quiet_NaN();  // Fmax(1), N; NaN: no reference
  std::string source;                                         // stated with every sigma
};

/// True for a harmonic (k = 1) periodic regime with impacts: the regimes a reference is taken from.
bool is_harmonic_impacting(const RegimeReport& r);

/// The harmonic impacting attractor with the largest basin (ties: the first), or nullptr.
const Attractor* coexisting_harmonic(const std::vector<Attractor>& attractors);

/// sigma = max_impact_force_n / reference_force_n; NaN unless the reference is a positive force.
double sigma_ratio(double max_impact_force_n, double reference_force_n);

/// Sets every attractor's sigma (sigma_ratio of its Fmax) and sigma_reference from `reference`.
void apply_sigma_reference(std::vector<Attractor>& attractors, const SigmaReference& reference);

}  // namespace vibroimpact
