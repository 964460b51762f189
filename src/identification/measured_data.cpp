// SPDX-License-Identifier: MIT
#include "vibroimpact/identification/measured_data.hpp"

#include <cmath>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"

namespace vibroimpact {

std::string_view channel_name(MeasuredChannel ch) {
  switch (ch) {
    case MeasuredChannel::W1: return "w1";
    case MeasuredChannel::W2: return "w2";
    case MeasuredChannel::V1: return "v1";
    case MeasuredChannel::V2: return "v2";
    case MeasuredChannel::M2: return "m2";
  }
  return "?";
}

std::optional<MeasuredChannel> parse_channel_name(std::string_view name) {
  for (MeasuredChannel ch : kMeasuredChannels)
    if (channel_name(ch) == name) return ch;
  return std::nullopt;
}

Dimension channel_dimension(MeasuredChannel ch) {
  switch (ch) {
    case MeasuredChannel::W1:
    case MeasuredChannel::W2: return dimensions::kLength;
    case MeasuredChannel::V1:
    case MeasuredChannel::V2: return dimensions::kVelocity;
    case MeasuredChannel::M2: return dimensions::kMass;
  }
  return dimensions::kDimensionless;
}

std::string_view channel_si_unit(MeasuredChannel ch) {
  switch (ch) {
    case MeasuredChannel::W1:
    case MeasuredChannel::W2: return "m";
    case MeasuredChannel::V1:
    case MeasuredChannel::V2: return "m/s";
    case MeasuredChannel::M2: return "kg";
  }
  return "";
}

std::optional<MeasuredChannel> displacement_of(MeasuredChannel velocity) {
  if (velocity == MeasuredChannel::V1) return MeasuredChannel::W1;
  if (velocity == MeasuredChannel::V2) return MeasuredChannel::W2;
  return std::nullopt;
}

std::vector<MeasuredChannel> MeasuredData::channels() const {
  std::vector<MeasuredChannel> out;
  for (MeasuredChannel ch : kMeasuredChannels)
    if (has(ch)) out.push_back(ch);
  return out;
}

void validate(const MeasuredData& data) {
  const std::string& src = data.source.empty() ? std::string("measured data") : data.source;
  if (data.t_s.size() < 2) throw InputError(fmt::format("{}: needs at least 2 samples, has {}", src, data.t_s.size()));
  for (std::size_t i = 0; i < data.t_s.size(); ++i) {
    if (!std::isfinite(data.t_s[i])) throw InputError(fmt::format("{}: sample {}: time is not finite", src, i + 1));
    if (i > 0 && !(data.t_s[i] > data.t_s[i - 1]))
      throw InputError(fmt::format("{}: sample {}: time {} s is not after the previous sample's {} s", src, i + 1,
                                   data.t_s[i], data.t_s[i - 1]));
  }
  bool any = false;
  for (MeasuredChannel ch : kMeasuredChannels) {
    const auto& v = data[ch];
    if (v.empty()) continue;
    any = true;
    if (v.size() != data.t_s.size())
      throw InputError(fmt::format("{}: channel {} has {} values for {} sample times", src, channel_name(ch), v.size(),
                                   data.t_s.size()));
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i]))
        throw InputError(fmt::format("{}: sample {}: {} is not finite", src, i + 1, channel_name(ch)));
  }
  if (!any) throw InputError(fmt::format("{}: no measured channel (w1, w2, v1, v2, m2)", src));
}

MeasuredData restrict_to_window(const MeasuredData& data, double t_begin_s, double t_end_s) {
  MeasuredData out;
  out.source = data.source;
  out.record_start_s = data.record_start_s
                           ? data.record_start_s
                           : (data.t_s.empty() ? std::nullopt : std::optional<double>(data.t_s.front()));
  for (std::size_t i = 0; i < data.t_s.size(); ++i) {
    const double t = data.t_s[i];
    if (t < t_begin_s || t > t_end_s) continue;
    out.t_s.push_back(t);
    for (MeasuredChannel ch : kMeasuredChannels)
      if (data.has(ch)) out[ch].push_back(data[ch][i]);
  }
  if (out.t_s.size() < 2)
    throw InputError(fmt::format("{}: {} sample(s) in the time window [{}, {}] s, need at least 2",
                                 data.source.empty() ? "measured data" : data.source, out.t_s.size(), t_begin_s,
                                 t_end_s));
  return out;
}

}  // namespace vibroimpact
