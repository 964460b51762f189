// SPDX-License-Identifier: MIT
#pragma once
// Reading measured motion (identification/measured_data.hpp) from a CSV file.
//
// Format: an optional block of comment lines starting with '#', then a header line naming
// the columns, then one row per sample. Fields are separated by ',' (or ';', a tab, or blanks:
// whichever the header uses, in that order of preference); blank lines are skipped; fields may
// be double-quoted. A header field is a column name optionally followed by its unit in
// brackets or parentheses: "t [s]", "w1 [mm]", "v2 (m/s)", "m2 [kg]". Columns other than the
// time and the channels are ignored (e.g. the force columns of a simulation's timeseries.csv).
//
// Default column names (matched case-insensitively): time "t", "time" or "t_s"; channels
// "w1" or "w1_m", "w2" or "w2_m", "v1" or "v1_mps", "v2" or "v2_mps", "m2" or "m2_kg" (so a
// timeseries.csv written by `vibroimpact simulate` reads as is). Units, in the unit syntax
// of the case file (formats/units.hpp): from the header, else from the options, else SI.
//
// Every error is an InputError whose message starts "FILE:LINE: column N 'NAME': ..." (or
// "FILE:LINE: ..." when no column is concerned): a missing required column, no channel at
// all, a unit of the wrong dimension, a field that is empty or not a number, NaN or infinity,
// a row with too few or too many fields, a time not after the previous row's.
#include <array>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "vibroimpact/identification/measured_data.hpp"

namespace vibroimpact {

struct MeasurementCsvOptions {
  /// Name of the time column; empty: the first of "t", "time", "t_s" present.
  std::string time_column;
  /// Name of each channel's column (index channel_index(ch)); empty: the defaults above.
  /// A name given here must exist in the file.
  std::array<std::string, kMeasuredChannelCount> channel_columns{};
  /// Unit of the time column when its header carries none, e.g. "ms"; empty: s.
  std::string time_unit;
  /// Unit of each channel's column when its header carries none, e.g. "mm"; empty: SI.
  std::array<std::string, kMeasuredChannelCount> channel_units{};
  /// Channels that must be present in the file.
  std::vector<MeasuredChannel> required;
  /// Time window, s: rows outside [t_begin_s, t_end_s] are dropped (after checking them).
  double t_begin_s = -std::numeric_limits<double>::infinity();
  double t_end_s = std::numeric_limits<double>::infinity();

  /// Throws InputError naming the offending field (bad unit text, t_begin_s >= t_end_s).
  void validate() const;
};

/// Parses CSV text; `source` names it in messages (normally the file name).
MeasuredData parse_measurement_csv(std::string_view text, std::string_view source,
                                   const MeasurementCsvOptions& options = {});

/// Reads the file. Throws InputError when it cannot be read or is malformed (see above).
MeasuredData read_measurement_csv(const std::filesystem::path& file, const MeasurementCsvOptions& options = {});

/// Writes the data as CSV with the header "t [s],w1 [m],...", full precision (the format
/// read_measurement_csv reads). Throws InputError when the file cannot be written.
void write_measurement_csv(const std::filesystem::path& file, const MeasuredData& data);

}  // namespace vibroimpact
