// SPDX-License-Identifier: MIT
#include "envelope_point_bytes.hpp"

#include "vibroimpact/analysis/attractor_search_bytes.hpp"

namespace vibroimpact {

// A new field must be encoded here too; the sizes (x86-64, libstdc++) stop the build until then.
#if defined(__x86_64__) && defined(__GLIBCXX__)
static_assert(sizeof(Finding) == 104, "Finding changed: encode its new fields in envelope_point_bytes.cpp");
static_assert(sizeof(EnvelopePoint) == 72, "EnvelopePoint changed: encode its new fields in envelope_point_bytes.cpp");
static_assert(sizeof(EnvelopePointCheck) == 424, "EnvelopePointCheck changed: encode its new fields here");
#endif

void encode(ByteWriter& w, const Finding& f) {
  w.put(f.kind), w.put(f.where), w.put(f.what), w.put(f.value), w.put(f.limit);
  w.put(f.envelope_point.has_value());
  if (f.envelope_point) w.put<std::uint64_t>(*f.envelope_point);
}
void decode(ByteReader& r, Finding& f) {
  r.get(f.kind), r.get(f.where), r.get(f.what), r.get(f.value), r.get(f.limit);
  bool has = false;
  r.get(has);
  f.envelope_point.reset();
  if (has) {
    std::uint64_t i = 0;
    r.get(i);
    f.envelope_point = static_cast<std::size_t>(i);
  }
}

namespace {

void encode_point(ByteWriter& w, const EnvelopePoint& p) {
  for (std::size_t i : {p.index, p.mass_index, p.frequency_index, p.stiffness_index, p.damping_index})
    w.put<std::uint64_t>(i);
  w.put(p.mass_kg), w.put(p.frequency_hz), w.put(p.contact_stiffness_factor), w.put(p.contact_damping_factor);
}
void decode_point(ByteReader& r, EnvelopePoint& p) {
  for (std::size_t* i : {&p.index, &p.mass_index, &p.frequency_index, &p.stiffness_index, &p.damping_index}) {
    std::uint64_t v = 0;
    r.get(v);
    *i = static_cast<std::size_t>(v);
  }
  r.get(p.mass_kg), r.get(p.frequency_hz), r.get(p.contact_stiffness_factor), r.get(p.contact_damping_factor);
}

}  // namespace

void encode(ByteWriter& w, const EnvelopePointCheck& c) {
  encode_point(w, c.point);
  encode(w, c.search);
  w.put(c.sigma_reference_n), w.put(c.sigma_reference), w.put(c.worst_multiplicity), w.put(c.max_impact_force_n);
  w.put(c.max_support_force_n), w.put(c.max_frame_amplitude_m), w.put(c.max_sigma), w.put(c.findings);
}
void decode(ByteReader& r, EnvelopePointCheck& c) {
  decode_point(r, c.point);
  decode(r, c.search);
  r.get(c.sigma_reference_n), r.get(c.sigma_reference), r.get(c.worst_multiplicity), r.get(c.max_impact_force_n);
  r.get(c.max_support_force_n), r.get(c.max_frame_amplitude_m), r.get(c.max_sigma), r.get(c.findings);
}

}  // namespace vibroimpact
