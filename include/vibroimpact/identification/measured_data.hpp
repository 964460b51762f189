// SPDX-License-Identifier: MIT
#pragma once
// Measured motion of the machine: sample times and any of the channels w1, w2 (displacements,
// m, positive down as in docs/model.md), v1, v2 (velocities, m/s) and m2 (load mass, kg), all
// in SI units. identification/measurement_csv.hpp reads it from a CSV file; identification/identify.hpp
// compares it with simulations. Sampling may be non-uniform; times must strictly increase.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vibroimpact/formats/units.hpp"

namespace vibroimpact {

enum class MeasuredChannel { W1, W2, V1, V2, M2 };
inline constexpr std::size_t kMeasuredChannelCount = 5;
inline constexpr std::array<MeasuredChannel, kMeasuredChannelCount> kMeasuredChannels{
    MeasuredChannel::W1, MeasuredChannel::W2, MeasuredChannel::V1, MeasuredChannel::V2, MeasuredChannel::M2};

constexpr std::size_t channel_index(MeasuredChannel ch) { return static_cast<std::size_t>(ch); }
/// "w1", "w2", "v1", "v2", "m2".
std::string_view channel_name(MeasuredChannel ch);
/// The channel called `name` ("w1", ...; exact, lower case), or nullopt.
std::optional<MeasuredChannel> parse_channel_name(std::string_view name);
/// Length (w1, w2), velocity (v1, v2) or mass (m2).
Dimension channel_dimension(MeasuredChannel ch);
/// The SI unit of the channel: "m", "m/s" or "kg".
std::string_view channel_si_unit(MeasuredChannel ch);
/// The displacement a velocity channel is the derivative of (V1 -> W1, V2 -> W2), or nullopt.
std::optional<MeasuredChannel> displacement_of(MeasuredChannel velocity);

struct MeasuredData {
  std::string source;       // where the data came from (file name), for messages
  std::vector<double> t_s;  // sample times, s, strictly increasing
  /// Time of the record's first sample before any window was cut (the CSV reader's and
  /// restrict_to_window's), s; unset: t_s.front(). identify() holds the case's initial
  /// conditions at this time: a record logged from t = 1e6 s is simulated from there, a window
  /// of a record from 0 is simulated from 0.
  std::optional<double> record_start_s;
  /// values[channel_index(ch)][i] at t_s[i], SI; an empty vector: channel not measured.
  std::array<std::vector<double>, kMeasuredChannelCount> values;

  std::size_t size() const { return t_s.size(); }
  bool has(MeasuredChannel ch) const { return !values[channel_index(ch)].empty(); }
  std::vector<double>& operator[](MeasuredChannel ch) { return values[channel_index(ch)]; }
  const std::vector<double>& operator[](MeasuredChannel ch) const { return values[channel_index(ch)]; }
  /// The measured channels, in the order of kMeasuredChannels.
  std::vector<MeasuredChannel> channels() const;
};

/// Throws InputError (message starting with `data.source`) when there are fewer than two
/// samples, times are not finite or not strictly increasing, a channel's length differs from
/// the number of times, a value is not finite, or no channel is measured.
void validate(const MeasuredData& data);

/// The samples with t_begin_s <= t <= t_end_s. Throws InputError when fewer than two remain.
MeasuredData restrict_to_window(const MeasuredData& data, double t_begin_s, double t_end_s);

}  // namespace vibroimpact
