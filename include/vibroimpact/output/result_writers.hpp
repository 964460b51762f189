// SPDX-License-Identifier: MIT
#pragma once
// Writing a SimulationResult to a run folder. Every file is written atomically
// (formats/atomic_file.hpp) with full double precision (shortest round-trip representation).
//
//   timeseries.csv  t_s,w1_m,w2_m,v1_mps,v2_mps,m2_kg,contact_force_n,support_force_n,
//                   dissipated_energy_j  (one row per output sample; skipped when the case file
//                   has output.timeseries = false)
//   impacts.csv     onset_s,release_s,duration_s,impact_velocity_mps,peak_force_n,impulse_n_s,
//                   dissipated_energy_j,mass_lost_kg  (one row per impact; NaN written "nan")
//   summary.json    status, status_message, impact count, max contact/support force, frame
//                   amplitude, final mass, dissipated energy, solver statistics, wall time,
//                   final state, the case as TOML text ("case_toml") and as JSON ("case")
//   case.toml       the complete case file (case_to_toml), to re-run or edit
//   spectra.csv     frequency_hz,frame_acceleration_mps2,foundation_force_n: amplitude spectra of
//                   the steady window (RunExtras::steady, analysis/run_measures.hpp), when given
// summary.json's top-level forces are whole-run maxima (start-up transient included); its
// "steady_state" object holds the last window's values and "warnings" the plausibility
// warnings (analysis/plausibility.hpp), when RunExtras gives them.
// `c` is the case file the run was made from: its machine and the [solver] / [output]
// settings the run used.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vibroimpact/analysis/run_measures.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

void write_timeseries_csv(const std::filesystem::path& file, const TimeSeries& series);
/// The header line of timeseries.csv, and one row formatted into `out` (at least 512 chars;
/// shortest round-trip numbers, no allocation); returns the characters written.
std::string_view timeseries_csv_header();
std::size_t format_timeseries_row(char* out, const TimeSeriesRow& row);
void write_impacts_csv(const std::filesystem::path& file, const std::vector<ImpactRecord>& impacts);

/// What a run folder holds beside the result itself: the steady-state measures and warnings.
struct RunExtras {
  std::optional<SteadyStateMeasures> steady;
  std::vector<std::string> warnings;  // "key 'K': why" (plausibility), as printed on stderr
};

/// The summary document (JSON text, 2-space indent). NaN and infinities are written null.
std::string simulation_summary_json(const CaseFile& c, const SimulationResult& result, const RunExtras& extras = {});
void write_summary_json(const std::filesystem::path& file, const CaseFile& c, const SimulationResult& result,
                        const RunExtras& extras = {});
void write_spectra_csv(const std::filesystem::path& file, const SteadyStateMeasures& steady);

/// Writes all the files above into `dir` (created if missing); returns the paths written.
/// A series streamed during the run (result.series empty, result.timeseries_rows > 0: see
/// TimeSeriesCsvWriter) is not written again.
/// Throws OutputError (formats/atomic_file.hpp) when a file cannot be written.
std::vector<std::filesystem::path> write_simulation_result(const std::filesystem::path& dir, const CaseFile& c,
                                                           const SimulationResult& result,
                                                           const RunExtras& extras = {});

}  // namespace vibroimpact
