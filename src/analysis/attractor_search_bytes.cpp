// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/attractor_search_bytes.hpp"

namespace vibroimpact {

// A new field must be encoded here too (or results sent between ranks lose it): these
// sizes (x86-64, libstdc++) change when one is added, and stop the build until this file
// encodes it and states the new size.
#if defined(__x86_64__) && defined(__GLIBCXX__)
static_assert(sizeof(RegimeReport) == 464, "RegimeReport changed: encode its new fields in attractor_search_bytes.cpp");
static_assert(sizeof(Attractor) == 544, "Attractor changed: encode its new fields in attractor_search_bytes.cpp");
static_assert(sizeof(SearchCoverage) == 56, "SearchCoverage changed: encode its new fields in attractor_search_bytes.cpp");
static_assert(sizeof(AttractorSearch) == 248, "AttractorSearch changed: encode its new fields here");
#endif

void encode(ByteWriter& w, const MachineState& s) {
  w.put(s.t_s);
  for (double x : s.x) w.put(x);
  w.put(s.mode);
  w.put(s.mass_at_floor);
}
void decode(ByteReader& r, MachineState& s) {
  r.get(s.t_s);
  for (double& x : s.x) r.get(x);
  r.get(s.mode);
  r.get(s.mass_at_floor);
}

void encode(ByteWriter& w, const StroboscopicPoint& p) {
  for (double x : {p.w1, p.v1, p.w2, p.v2}) w.put(x);
}
void decode(ByteReader& r, StroboscopicPoint& p) {
  for (double* x : {&p.w1, &p.v1, &p.w2, &p.v2}) r.get(*x);
}

void encode(ByteWriter& w, const RegimeReport& x) {
  w.put(x.regime), w.put(x.multiplicity), w.put(x.excitation_frequency_hz), w.put(x.method), w.put(x.detail);
  w.put(x.transient_periods), w.put(x.settled), w.put(x.period_residual), w.put(x.zero_one_k);
  w.put(x.largest_lyapunov_per_s);
  w.put(x.window_periods), w.put(x.impacts_in_window), w.put(x.impacts_per_cycle), w.put(x.max_impact_force_n);
  w.put(x.max_support_force_n), w.put(x.frame_amplitude_m), w.put(x.load_amplitude_m);
  w.put(x.mean_impact_velocity_mps), w.put(x.stroboscope);
  for (const auto* v : {&x.t_s, &x.w1_m, &x.v1_mps, &x.w2_m, &x.v2_mps, &x.contact_force_n, &x.support_force_n})
    w.put(*v);
  encode(w, x.end_state);
  w.put(x.captured_by), w.put(x.extrapolations), w.put(x.mass_drifts);
  w.put(x.zero_one_samples);
}
void decode(ByteReader& r, RegimeReport& x) {
  r.get(x.regime), r.get(x.multiplicity), r.get(x.excitation_frequency_hz), r.get(x.method), r.get(x.detail);
  r.get(x.transient_periods), r.get(x.settled), r.get(x.period_residual), r.get(x.zero_one_k);
  r.get(x.largest_lyapunov_per_s);
  r.get(x.window_periods), r.get(x.impacts_in_window), r.get(x.impacts_per_cycle), r.get(x.max_impact_force_n);
  r.get(x.max_support_force_n), r.get(x.frame_amplitude_m), r.get(x.load_amplitude_m);
  r.get(x.mean_impact_velocity_mps), r.get(x.stroboscope);
  for (auto* v : {&x.t_s, &x.w1_m, &x.v1_mps, &x.w2_m, &x.v2_mps, &x.contact_force_n, &x.support_force_n}) r.get(*v);
  decode(r, x.end_state);
  r.get(x.captured_by), r.get(x.extrapolations), r.get(x.mass_drifts);
  r.get(x.zero_one_samples);
}

void encode(ByteWriter& w, const Attractor& a) {
  encode(w, a.report);
  w.put(a.starts_reached), w.put(a.basin_share), w.put(a.start_indices), w.put(a.sigma), w.put(a.sigma_reference);
}
void decode(ByteReader& r, Attractor& a) {
  decode(r, a.report);
  r.get(a.starts_reached), r.get(a.basin_share), r.get(a.start_indices), r.get(a.sigma), r.get(a.sigma_reference);
}

void encode(ByteWriter& w, const SearchCoverage& c) {
  w.put(c.random_starts), w.put(c.stated_share), w.put(c.miss_probability), w.put(c.singletons);
  w.put(c.unseen_share_estimate), w.put(c.share_found_at_95), w.put(c.found_by_continuation_only);
}
void decode(ByteReader& r, SearchCoverage& c) {
  r.get(c.random_starts), r.get(c.stated_share), r.get(c.miss_probability), r.get(c.singletons);
  r.get(c.unseen_share_estimate), r.get(c.share_found_at_95), r.get(c.found_by_continuation_only);
}

void encode(ByteWriter& w, const AttractorSearch& s) {
  w.put(s.attractors), w.put(s.starts);
  encode(w, s.coverage);
  w.put(s.harmonic_force_n), w.put(s.note);
  w.put(s.planned_starts), w.put(s.stopped);
  w.put(s.harmonic_state.has_value());
  if (s.harmonic_state) encode(w, *s.harmonic_state);
}
void decode(ByteReader& r, AttractorSearch& s) {
  r.get(s.attractors), r.get(s.starts);
  decode(r, s.coverage);
  r.get(s.harmonic_force_n), r.get(s.note);
  r.get(s.planned_starts), r.get(s.stopped);
  bool has_harmonic_state = false;
  r.get(has_harmonic_state);
  s.harmonic_state.reset();
  if (has_harmonic_state) decode(r, s.harmonic_state.emplace());
}

}  // namespace vibroimpact
