// SPDX-License-Identifier: MIT
#pragma once
// Measured load mass m2(t) as CSV, for `load.law = "table"`.
//
// Format: a header naming the columns `t,m2` (or `t_s,m2_kg`), then one row per line with
// time in s and mass in kg (SI, plain numbers). Blank lines and lines starting with '#' are
// skipped; fields may be padded with spaces; CRLF line ends are accepted.
#include <filesystem>
#include <string>
#include <string_view>

#include "vibroimpact/model/mass_laws.hpp"

namespace vibroimpact {

/// Parses the CSV text. Throws vibroimpact::InputError "SOURCE:LINE:COLUMN: why" (COLUMN is
/// the 1-based character column of the field) for a missing or wrong header, a row with the
/// wrong number of fields, text or NaN/inf in a field, time not strictly increasing, a mass
/// that is not positive, or fewer than two rows.
TabulatedMass parse_mass_table_csv(std::string_view text, const std::string& source_name);

/// Reads and parses the file; also throws InputError when it cannot be opened.
TabulatedMass read_mass_table_csv(const std::filesystem::path& csv_file);

}  // namespace vibroimpact
