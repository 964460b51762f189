// SPDX-License-Identifier: MIT
#pragma once
// An AttractorSearch as exact bytes (util/byte_codec.hpp) and back, for sending it between
// the ranks of an MPI job: every field, doubles bit for bit, so a search read back equals the
// one computed and every file made from it is byte-identical.
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/util/byte_codec.hpp"

namespace vibroimpact {

void encode(ByteWriter& w, const MachineState& s);
void decode(ByteReader& r, MachineState& s);
void encode(ByteWriter& w, const StroboscopicPoint& p);
void decode(ByteReader& r, StroboscopicPoint& p);
void encode(ByteWriter& w, const RegimeReport& report);
void decode(ByteReader& r, RegimeReport& report);
void encode(ByteWriter& w, const Attractor& a);
void decode(ByteReader& r, Attractor& a);
void encode(ByteWriter& w, const AttractorSearch& search);
void decode(ByteReader& r, AttractorSearch& search);

}  // namespace vibroimpact
