// SPDX-License-Identifier: MIT
#include "vibroimpact/formats/mass_table_csv.hpp"
#include "vibroimpact/formats/text_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"

namespace vibroimpact {
namespace {

struct Field {
  std::string_view text;  // trimmed
  std::size_t column;     // 1-based character column of the field's first character
};

std::vector<Field> split_fields(std::string_view line) {
  std::vector<Field> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
    std::size_t b = start, e = end;
    while (b < e && (line[b] == ' ' || line[b] == '\t')) ++b;
    while (e > b && (line[e - 1] == ' ' || line[e - 1] == '\t')) --e;
    fields.push_back({line.substr(b, e - b), b + 1});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

TabulatedMass parse_mass_table_csv(std::string_view text, const std::string& source) {
  TabulatedMass table;
  bool header_seen = false;
  std::size_t line_number = 0;
  std::size_t pos = 0;
  const auto fail = [&source](std::size_t line, std::size_t column, const std::string& why) {
    throw InputError(fmt::format("{}:{}:{}: {}", source, line, column, why));
  };
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line_number == 1 && line.starts_with("\xEF\xBB\xBF")) line.remove_prefix(3);  // UTF-8 BOM
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos || line[first] == '#') continue;

    const std::vector<Field> fields = split_fields(line);
    if (!header_seen) {
      const bool ok = fields.size() == 2 && (fields[0].text == "t" || fields[0].text == "t_s") &&
                      (fields[1].text == "m2" || fields[1].text == "m2_kg");
      if (!ok)
        fail(line_number, first + 1, fmt::format("expected the header 't,m2' (time s, mass kg), got '{}'", line));
      header_seen = true;
      continue;
    }
    if (fields.size() != 2)
      fail(line_number, fields.size() > 2 ? fields[2].column : line.size() + 1,
           fmt::format("expected 2 fields (t,m2), got {}", fields.size()));
    double values[2] = {0.0, 0.0};
    static constexpr const char* kColumnNames[2] = {"t", "m2"};
    for (std::size_t i = 0; i < 2; ++i) {
      const Field& f = fields[i];
      const char* b = f.text.data();
      const char* e = b + f.text.size();
      if (b != e && *b == '+') ++b;
      const auto [ptr, ec] = std::from_chars(b, e, values[i]);
      if (f.text.empty()) fail(line_number, f.column, fmt::format("column '{}' is empty", kColumnNames[i]));
      if (ec != std::errc() || ptr != e)
        fail(line_number, f.column, fmt::format("column '{}': '{}' is not a number", kColumnNames[i], f.text));
      if (!std::isfinite(values[i]))
        fail(line_number, f.column, fmt::format("column '{}': '{}' is not a finite number", kColumnNames[i], f.text));
    }
    if (!table.time_s.empty() && !(values[0] > table.time_s.back()))
      fail(line_number, fields[0].column,
           fmt::format("column 't': time {} s does not increase (previous row {} s)", values[0], table.time_s.back()));
    if (!(values[1] > 0.0))
      fail(line_number, fields[1].column, fmt::format("column 'm2': mass {} kg must be positive", values[1]));
    table.time_s.push_back(values[0]);
    table.mass_kg.push_back(values[1]);
  }
  if (!header_seen) fail(1, 1, "empty file: expected the header 't,m2' and at least 2 rows");
  if (table.time_s.size() < 2)
    fail(line_number, 1, fmt::format("needs at least 2 data rows, has {}", table.time_s.size()));
  return table;
}

TabulatedMass read_mass_table_csv(const std::filesystem::path& csv_file) {
  return parse_mass_table_csv(read_input_file(csv_file, "mass table"), csv_file.string());
}

}  // namespace vibroimpact
