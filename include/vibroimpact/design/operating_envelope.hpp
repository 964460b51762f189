// SPDX-License-Identifier: MIT
#pragma once
// The operating envelope of a machine design: everything it will meet in service.
//  - the load mass, from its final value (the cast alone) to its initial value (cast and
//    mold): the mold breaks up during shake-out, so every mass in between is passed;
//  - the excitation frequency within its tolerance band (motor slip, supply frequency):
//    nominal +- tolerance;
//  - optionally, the spread of the contact coefficients (contact.stiffness and
//    contact.damping scaled by 1 +- spread), for the uncertainty of the mold's properties.
// The envelope is sampled on a grid; every grid point is one frozen machine (constant mass,
// constant frequency) whose steady regimes are examined (envelope_check.hpp).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "vibroimpact/model/case.hpp"

namespace vibroimpact {

struct OperatingEnvelope {
  std::optional<double> min_mass_kg;      // lightest load, kg (unset: the mass law's final mass)
  std::optional<double> max_mass_kg;      // heaviest load, kg (unset: the mass law's initial mass)
  int mass_points = 16;                   // masses sampled, evenly spaced (1 when min == max)
  double frequency_tolerance_hz = 0.0;    // band: nominal excitation.frequency +- this, Hz
  int frequency_points = 1;               // frequencies sampled over the band (1: nominal only)
  double contact_stiffness_spread = 0.0;  // relative: contact.stiffness * (1 +- spread), [0, 1)
  int contact_stiffness_points = 1;       // samples of the stiffness spread (1: nominal only)
  double contact_damping_spread = 0.0;    // relative: contact.damping * (1 +- spread), [0, 1)
  int contact_damping_points = 1;         // samples of the damping spread (1: nominal only)

  /// Throws InvalidCase naming the field ("envelope.<field>") when inconsistent in itself or
  /// with the case (a mass range outside (0, inf), a frequency band reaching 0 Hz, a contact
  /// spread for a contact law without that coefficient).
  void validate(const Case& c) const;
};

/// One point of the envelope grid.
struct EnvelopePoint {
  std::size_t index = 0;  // position in EnvelopeGrid::points
  std::size_t mass_index = 0, frequency_index = 0, stiffness_index = 0, damping_index = 0;
  double mass_kg = 0.0;
  double frequency_hz = 0.0;
  double contact_stiffness_factor = 1.0;
  double contact_damping_factor = 1.0;
};

struct EnvelopeGrid {
  std::vector<double> masses_kg;          // increasing
  std::vector<double> frequencies_hz;     // increasing
  std::vector<double> stiffness_factors;  // increasing
  std::vector<double> damping_factors;    // increasing
  /// All combinations; the mass index runs fastest, then frequency, stiffness, damping.
  std::vector<EnvelopePoint> points;
  std::size_t index_of(std::size_t mass, std::size_t frequency, std::size_t stiffness = 0,
                       std::size_t damping = 0) const {
    return ((damping * stiffness_factors.size() + stiffness) * frequencies_hz.size() + frequency) * masses_kg.size() +
           mass;
  }
};

/// The grid of the envelope for this design. Validates the envelope first.
EnvelopeGrid envelope_grid(const Case& design, const OperatingEnvelope& envelope);

/// The machine frozen at one envelope point: constant load mass, constant frequency (no
/// ramp), contact coefficients scaled. Everything else is the design's.
Case case_at(const Case& design, const EnvelopePoint& point);

/// "m2 = 5000 kg, nu = 16 Hz" (plus the contact factors when they differ from 1).
std::string describe(const EnvelopePoint& point);

}  // namespace vibroimpact
