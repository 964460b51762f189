// SPDX-License-Identifier: MIT
#pragma once
// Fatigue damage of counted load cycles: a Basquin S-N curve and the Palmgren-Miner linear
// damage rule.
//
// Basquin curve in terms of the range S of the cycle (a force range in N, or a stress range
// in Pa when the load is scaled by `stress_per_load`):
//     N(S) = N_ref * (S_ref / S)^m          (cycles to failure at constant range S)
// with an optional endurance (cut-off) range S_e below which a cycle does no damage, and an
// optional Goodman mean-load correction, S_eq = S / (1 - S_mean / S_u) for S_mean > 0.
// Miner's rule: D = sum_i n_i / N(S_i); failure is predicted at D = 1.
#include <span>
#include <string>
#include <vector>

#include "vibroimpact/design/rainflow.hpp"

namespace vibroimpact {

struct BasquinCurve {
  std::string component = "component";  // what it belongs to ("springs", "grid"), for messages
  double stress_per_load = 1.0;         // S = stress_per_load * load (1: S in the load's unit, N;
                                        // e.g. Pa/N for a spring's shear stress per axial force)
  double reference_range = 0.0;         // S_ref (> 0), in the unit of S
  double reference_cycles = 2e6;        // N_ref (> 0), cycles to failure at S_ref
  double exponent = 5.0;                // m (> 0), Basquin slope
  double endurance_range = 0.0;         // S_e (>= 0): ranges below do no damage (0: no cut-off)
  double ultimate_mean = 0.0;           // S_u (>= 0) of the Goodman correction (0: no correction)

  /// Throws InvalidCase naming the field ("fatigue.<component>.<field>").
  void validate() const;
  /// Cycles to failure at range S (infinite below the endurance range or for S <= 0).
  double cycles_to_failure(double range, double mean = 0.0) const;
};

struct FatigueDamage {
  std::string component;
  double damage = 0.0;           // Miner sum D of the counted cycles
  double cycles = 0.0;           // cycles counted (full + half / 2)
  double damaging_cycles = 0.0;  // of which at or above the endurance range
  double largest_range = 0.0;    // largest S (after scaling, before the mean correction)
};

/// Miner's damage of rainflow cycles of a load history (load unit; the curve scales it).
FatigueDamage miner_damage(std::span<const RainflowCycle> cycles, const BasquinCurve& curve);

}  // namespace vibroimpact
