// SPDX-License-Identifier: MIT
#pragma once
// A start for continuation (analysis/continuation.hpp) from an attractor of an earlier
// `regime` run: its regime.json (output/study_output.hpp writes it) holds the case it ran
// (case_toml) and each attractor's regime, multiplicity k and stroboscopic points. The
// attractor's first stroboscopic point, at the first stroboscopic instant after the
// excitation's ramp at the phase the run sampled at (omega t = 2 pi n + phase, regime.json's
// stroboscope_phase_rad; 0, the default, when a file has none), with the case's initial mass,
// is the guess Newton's method converges at the start of the branch.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/simulation/machine_state.hpp"

namespace vibroimpact {

struct RegimeStart {
  std::filesystem::path file;          // the regime.json read
  std::size_t index = 0;               // the attractor's index in regime.json, from 1
  int multiplicity = 0;                // its k
  MachineState state;                  // the guess, at a stroboscopic instant
  double stroboscope_phase_rad = 0.0;  // rad, the regime run's stroboscope phase (state.t_s is at it)
};

/// Splits "PATH[#N]" into the path and N (0 when absent). Throws InputError for an N that is
/// not a positive integer.
std::pair<std::filesystem::path, std::size_t> split_regime_reference(std::string_view text);

/// The start from attractor `index` (from 1; 0: the first periodic one) of the regime.json at
/// `path` (the file, or the regime folder holding it), for continuing `now` in `key` from
/// `from`. Throws InputError (naming the file) when the file is missing or not a regime.json,
/// the index is out of range, the attractor is not periodic (none is, for index 0), or the
/// regime run was of another case: its case, with `key` set to `from`, must have the values
/// of `now` (comments aside), and its own value of `key` must be `from` (relative 1e-9).
RegimeStart read_regime_start(const std::filesystem::path& path, std::size_t index, const CaseFile& now,
                              std::string_view key, double from);

}  // namespace vibroimpact
