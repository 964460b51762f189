// SPDX-License-Identifier: MIT
#include "vibroimpact/identification/measurement_csv.hpp"

#include "vibroimpact/formats/text_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/units.hpp"

namespace vibroimpact {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

/// Splits one line into fields. `delimiter` 0 means runs of blanks. Double quotes protect
/// delimiters; a doubled quote inside quotes is a literal quote.
std::vector<std::string> split_fields(std::string_view line, char delimiter) {
  std::vector<std::string> fields;
  if (delimiter == '\0') {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      if (i >= line.size()) break;
      std::string field;
      if (line[i] == '"') {
        ++i;
        while (i < line.size() && line[i] != '"') field += line[i++];
        if (i < line.size()) ++i;
      } else {
        while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) field += line[i++];
      }
      fields.push_back(std::move(field));
    }
    return fields;
  }
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') quoted = false;
      else field += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == delimiter) {
      fields.emplace_back(trim(field));
      field.clear();
    } else {
      field += c;
    }
  }
  fields.emplace_back(trim(field));
  return fields;
}

char detect_delimiter(std::string_view header) {
  for (char d : {',', ';', '\t'})
    if (header.find(d) != std::string_view::npos) return d;
  return '\0';
}

/// A header field split into its name and the unit in brackets/parentheses, if any.
struct HeaderField {
  std::string text;  // as written
  std::string name;  // without the unit
  std::string unit;  // empty: none given
};

HeaderField parse_header_field(std::string_view text) {
  HeaderField h{std::string(trim(text)), {}, {}};
  std::string_view t = h.text;
  for (auto [open, close] : {std::pair{'[', ']'}, std::pair{'(', ')'}}) {
    const auto a = t.find(open);
    if (a != std::string_view::npos && !t.empty() && t.back() == close) {
      h.name = std::string(trim(t.substr(0, a)));
      h.unit = std::string(trim(t.substr(a + 1, t.size() - a - 2)));
      return h;
    }
  }
  h.name = h.text;
  return h;
}

/// SI factor of `unit` for `dimension`; `unit` empty means SI (factor 1).
double unit_factor(std::string_view unit, const Dimension& dimension) {
  if (trim(unit).empty()) return 1.0;
  return parse_quantity_as(fmt::format("1 {}", trim(unit)), dimension);
}

/// What one column of the file becomes: the time, a channel, or nothing.
struct ColumnRole {
  std::size_t column = 0;  // 0-based field index
  double factor = 1.0;     // file unit -> SI
  std::string label;       // "column 3 'w2 [mm]'" for messages
};

std::vector<std::string> default_time_names() { return {"t", "time", "t_s"}; }
std::vector<std::string> default_channel_names(MeasuredChannel ch) {
  switch (ch) {
    case MeasuredChannel::W1: return {"w1", "w1_m"};
    case MeasuredChannel::W2: return {"w2", "w2_m"};
    case MeasuredChannel::V1: return {"v1", "v1_mps"};
    case MeasuredChannel::V2: return {"v2", "v2_mps"};
    case MeasuredChannel::M2: return {"m2", "m2_kg"};
  }
  return {};
}

std::string list_columns(const std::vector<HeaderField>& header) {
  std::string out;
  for (const auto& h : header) out += (out.empty() ? "'" : ", '") + h.text + "'";
  return out;
}

class CsvReader {
 public:
  CsvReader(std::string_view text, std::string_view source, const MeasurementCsvOptions& options)
      : text_(text), source_(source), options_(options) {}

  MeasuredData read() {
    options_.validate();
    MeasuredData data;
    data.source = std::string(source_);
    if (!next_content_line()) throw InputError(fmt::format("{}: empty file: no header line", source_));
    const std::string_view header_line = line_;
    header_line_number_ = line_number_;
    delimiter_ = detect_delimiter(header_line);
    for (const auto& f : split_fields(header_line, delimiter_)) header_.push_back(parse_header_field(f));
    if (header_.empty()) throw InputError(where("no columns in the header line"));
    refuse_duplicate_columns();
    assign_columns();

    std::vector<double> t_all;
    std::array<std::vector<double>, kMeasuredChannelCount> all;
    double previous_t = 0.0;
    long previous_line = 0;
    while (next_content_line()) {
      const auto fields = split_fields(line_, delimiter_);
      if (fields.size() != header_.size())
        throw InputError(where(fmt::format("the row has {} field(s), the header has {} ({})", fields.size(),
                                           header_.size(), list_columns(header_))));
      const double t = number(fields, time_);
      if (!t_all.empty() && !(t > previous_t))
        throw InputError(
            where(fmt::format("{}: time {} s is not after the previous row's time {} s "
                              "(line {}): times must strictly increase",
                              time_.label, t, previous_t, previous_line)));
      previous_t = t;
      previous_line = line_number_;
      t_all.push_back(t);
      for (MeasuredChannel ch : kMeasuredChannels)
        if (const auto& role = channels_[channel_index(ch)]) all[channel_index(ch)].push_back(number(fields, *role));
    }
    if (t_all.size() < 2)
      throw InputError(fmt::format("{}: {} data row(s) after the header, need at least 2", source_, t_all.size()));

    data.record_start_s = t_all.front();
    for (std::size_t i = 0; i < t_all.size(); ++i) {
      if (t_all[i] < options_.t_begin_s || t_all[i] > options_.t_end_s) continue;
      data.t_s.push_back(t_all[i]);
      for (MeasuredChannel ch : kMeasuredChannels)
        if (channels_[channel_index(ch)]) data[ch].push_back(all[channel_index(ch)][i]);
    }
    if (data.t_s.size() < 2)
      throw InputError(
          fmt::format("{}: {} row(s) in the time window [{}, {}] s (the file covers [{}, {}] s), "
                      "need at least 2",
                      source_, data.t_s.size(), options_.t_begin_s, options_.t_end_s, t_all.front(), t_all.back()));
    return data;
  }

 private:
  /// Advances to the next line that is neither blank nor a comment. False at the end.
  bool next_content_line() {
    while (pos_ <= text_.size()) {
      if (pos_ == text_.size()) {
        pos_ = text_.size() + 1;
        return false;
      }
      const auto end = text_.find('\n', pos_);
      std::string_view raw = text_.substr(pos_, end == std::string_view::npos ? std::string_view::npos : end - pos_);
      pos_ = end == std::string_view::npos ? text_.size() + 1 : end + 1;
      ++line_number_;
      if (line_number_ == 1 && raw.starts_with("\xEF\xBB\xBF")) raw.remove_prefix(3);  // UTF-8 BOM
      if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
      const std::string_view t = trim(raw);
      if (t.empty() || t.front() == '#') continue;
      line_ = raw;
      return true;
    }
    return false;
  }

  std::string where(const std::string& message) const {
    return fmt::format("{}:{}: {}", source_, line_number_, message);
  }

  /// Two columns of one name would make the channel read ambiguous: refused.
  void refuse_duplicate_columns() const {
    for (std::size_t i = 0; i < header_.size(); ++i)
      for (std::size_t j = i + 1; j < header_.size(); ++j)
        if (!header_[i].name.empty() && lower(header_[i].name) == lower(header_[j].name))
          throw InputError(fmt::format("{}:{}: columns {} and {} are both named '{}'", source_, header_line_number_,
                                       i + 1, j + 1, header_[i].name));
  }

  std::optional<std::size_t> find_column(const std::vector<std::string>& names) const {
    for (const auto& n : names)
      for (std::size_t i = 0; i < header_.size(); ++i)
        if (lower(header_[i].name) == lower(n)) return i;
    return std::nullopt;
  }

  ColumnRole make_role(std::size_t column, const Dimension& dimension, const std::string& option_unit,
                       std::string_view option_name) {
    ColumnRole r;
    r.column = column;
    r.label = fmt::format("column {} '{}'", column + 1, header_[column].text);
    const bool from_header = !header_[column].unit.empty();
    const std::string unit = from_header ? header_[column].unit : option_unit;
    try {
      r.factor = unit_factor(unit, dimension);
    } catch (const InputError& e) {
      if (from_header)
        throw InputError(fmt::format("{}:{}: {}: unit '{}' does not fit: {}", source_, header_line_number_, r.label,
                                     unit, e.what()));
      throw InputError(
          fmt::format("{}: {}: unit '{}' given by {} does not fit: {}", source_, r.label, unit, option_name, e.what()));
    }
    return r;
  }

  void assign_columns() {
    // Time column.
    {
      const bool named = !options_.time_column.empty();
      const auto names = named ? std::vector<std::string>{options_.time_column} : default_time_names();
      const auto col = find_column(names);
      if (!col)
        throw InputError(fmt::format("{}:{}: no time column {} (columns: {})", source_, header_line_number_,
                                     named ? "'" + options_.time_column + "'" : std::string("'t', 'time' or 't_s'"),
                                     list_columns(header_)));
      time_ = make_role(*col, dimensions::kTime, options_.time_unit, "the time unit option");
    }
    bool any = false;
    for (MeasuredChannel ch : kMeasuredChannels) {
      const std::size_t k = channel_index(ch);
      const bool named = !options_.channel_columns[k].empty();
      const auto names = named ? std::vector<std::string>{options_.channel_columns[k]} : default_channel_names(ch);
      const auto col = find_column(names);
      const bool required =
          named || std::find(options_.required.begin(), options_.required.end(), ch) != options_.required.end();
      if (!col) {
        if (required)
          throw InputError(fmt::format("{}:{}: missing column '{}' for channel {} (columns: {})", source_,
                                       header_line_number_, names.front(), channel_name(ch), list_columns(header_)));
        continue;
      }
      if (*col == time_.column)
        throw InputError(fmt::format("{}:{}: column {} '{}' cannot be both the time and channel {}", source_,
                                     header_line_number_, *col + 1, header_[*col].text, channel_name(ch)));
      channels_[k] = make_role(*col, channel_dimension(ch), options_.channel_units[k],
                               fmt::format("the {} unit option", channel_name(ch)));
      any = true;
    }
    if (!any)
      throw InputError(
          fmt::format("{}:{}: no measured channel: expected a column w1, w2, v1, v2 or m2 "
                      "(columns: {})",
                      source_, header_line_number_, list_columns(header_)));
  }

  double number(const std::vector<std::string>& fields, const ColumnRole& role) const {
    const std::string_view text = trim(fields[role.column]);
    if (text.empty()) throw InputError(where(fmt::format("{}: empty field, expected a number", role.label)));
    double value = 0.0;
    std::string_view digits = text;
    if (digits.front() == '+') digits.remove_prefix(1);
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ec == std::errc::result_out_of_range)
      throw InputError(where(fmt::format("{}: \"{}\" is out of the range of a double", role.label, text)));
    if (ec != std::errc() || end != digits.data() + digits.size())
      throw InputError(where(fmt::format("{}: \"{}\" is not a number", role.label, text)));
    if (!std::isfinite(value))
      throw InputError(
          where(fmt::format("{}: \"{}\" is not a finite number (NaN and infinity are not "
                            "allowed: remove the row, or choose a time window without it)",
                            role.label, text)));
    return value * role.factor;
  }

  std::string_view text_;
  std::string_view source_;
  const MeasurementCsvOptions& options_;
  std::size_t pos_ = 0;
  long line_number_ = 0;
  long header_line_number_ = 0;
  std::string_view line_;
  char delimiter_ = ',';
  std::vector<HeaderField> header_;
  ColumnRole time_;
  std::array<std::optional<ColumnRole>, kMeasuredChannelCount> channels_{};
};

}  // namespace

void MeasurementCsvOptions::validate() const {
  if (!(t_begin_s < t_end_s))
    throw InputError(fmt::format("time window: begin {} s must be before end {} s", t_begin_s, t_end_s));
  if (std::isnan(t_begin_s) || std::isnan(t_end_s)) throw InputError("time window: NaN bound");
  try {
    unit_factor(time_unit, dimensions::kTime);
  } catch (const InputError& e) {
    throw InputError(fmt::format("time unit '{}': {}", time_unit, e.what()));
  }
  for (MeasuredChannel ch : kMeasuredChannels) {
    const auto& u = channel_units[channel_index(ch)];
    try {
      unit_factor(u, channel_dimension(ch));
    } catch (const InputError& e) {
      throw InputError(fmt::format("unit of {} '{}': {}", channel_name(ch), u, e.what()));
    }
  }
}

MeasuredData parse_measurement_csv(std::string_view text, std::string_view source,
                                   const MeasurementCsvOptions& options) {
  return CsvReader(text, source, options).read();
}

MeasuredData read_measurement_csv(const std::filesystem::path& file, const MeasurementCsvOptions& options) {
  return parse_measurement_csv(read_input_file(file, "measurement file"), file.string(), options);
}

void write_measurement_csv(const std::filesystem::path& file, const MeasuredData& data) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(fmt::format("{}: cannot open the file for writing", file.string()));
  const auto channels = data.channels();
  out << "t [s]";
  for (MeasuredChannel ch : channels) out << ',' << channel_name(ch) << " [" << channel_si_unit(ch) << ']';
  out << '\n';
  for (std::size_t i = 0; i < data.size(); ++i) {
    out << fmt::format("{:.17g}", data.t_s[i]);
    for (MeasuredChannel ch : channels) out << fmt::format(",{:.17g}", data[ch][i]);
    out << '\n';
  }
  if (!out) throw InputError(fmt::format("{}: write error", file.string()));
}

}  // namespace vibroimpact
