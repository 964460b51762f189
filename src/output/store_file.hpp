// SPDX-License-Identifier: MIT
#pragma once
// Private to output/: the durable, checksummed record file under the sweep store
// (sweep_store.hpp has the format), shared by every store of that format (sweep_store.cpp,
// basin_store.cpp). A store is a header (its own format line, the case and study texts and
// their hashes, the unit count) and then one "<json> #<FNV-1a 64>" line per record.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vibroimpact::store_file {

struct Header {
  std::string format_line;  // e.g. "# vibroimpact sweep store, format 1"
  std::uint64_t case_hash = 0, study_hash = 0;
  std::size_t points = 0;  // units of the study (points; rows of a basin map)
  std::vector<std::string> vary, case_lines, study_lines;
};

struct FileContent {
  std::optional<Header> header;
  std::vector<std::string> record_lines;  // complete lines after the header (with '\n')
  bool torn_tail = false;
  std::uintmax_t valid_bytes = 0;  // offset just after the last complete line
};

std::vector<std::string> lines_of(const std::string& text);
std::string header_text(const Header& h);
/// The file's header (when its first line is `format_line` and the header is complete) and
/// its complete record lines. Throws InputError when the file cannot be read.
FileContent read_file_content(const std::filesystem::path& file, std::string_view format_line);
/// The same case: the same text, or the same values with other comments.
bool same_case(const Header& stored, const Header& now);
/// The first few lines that differ, for a refused resume.
std::string describe_differences(const std::vector<std::string>& was, const std::vector<std::string>& now);
/// Writes all of data. Throws OutputError.
void write_all(int fd, std::string_view data, const std::filesystem::path& file);
void sync_directory(const std::filesystem::path& dir);
/// Opens for appending under an exclusive advisory lock. Throws OutputError / InputError
/// (another run holds the lock).
int open_for_append(const std::filesystem::path& file);

}  // namespace vibroimpact::store_file
