// SPDX-License-Identifier: MIT
#pragma once
// An envelope point's check as exact bytes and back (for the ranks of an MPI job).
#include "vibroimpact/design/envelope_check.hpp"
#include "vibroimpact/util/byte_codec.hpp"

namespace vibroimpact {

void encode(ByteWriter& w, const Finding& f);
void decode(ByteReader& r, Finding& f);
void encode(ByteWriter& w, const EnvelopePointCheck& c);
void decode(ByteReader& r, EnvelopePointCheck& c);

}  // namespace vibroimpact
