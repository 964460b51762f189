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
#include <utility>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

namespace vibroimpact::store_file {

/// One record line of a store: "<body> #<16 hex digits of fnv1a64(body)>\n".
std::string checksummed_line(std::string_view body);
/// The body of a record line whose checksum matches; nullopt for a torn or altered line.
std::optional<std::string_view> checked_line_body(std::string_view line);
/// Parses a record line: its checked body as JSON, then `record_of(json)` into `record`; false
/// for a torn, altered or unparsable line (`record` is then unchanged).
template <class Record, class RecordOf>
bool parse_json_record_line(std::string_view line, Record& record, RecordOf record_of) {
  const std::optional<std::string_view> body = checked_line_body(line);
  if (!body) return false;
  try {
    record = record_of(nlohmann::json::parse(*body));
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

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
/// Opens the store for appending (the study's lock, lock_study(), is held by then). Throws
/// OutputError.
int open_for_append(const std::filesystem::path& file);
/// Takes the study's exclusive lock, FILE.lock beside the store, before the store is looked
/// at; returns its descriptor. Throws InputError when another running study holds it.
int lock_study(const std::filesystem::path& file);
/// Closes a lock descriptor unless released to a store.
struct LockGuard {
  int fd;
  ~LockGuard() {
    if (fd >= 0) ::close(fd);
  }
  int release() { return std::exchange(fd, -1); }
};
/// Writes `text` as the whole of `file`: a temporary file of this process (created
/// exclusively), synced when `sync`, renamed over `file`. The caller holds the study's lock.
void replace_file(const std::filesystem::path& file, std::string_view text, bool sync);

}  // namespace vibroimpact::store_file

#include "vibroimpact/output/record_file.hpp"

namespace vibroimpact::store_file {

/// How one kind of store names itself: its format line, error keys and messages (fmt
/// formats; the first {} is the store's path, the second the lines that differ).
struct StoreKind {
  // The noun gives the rest: the InputError keys "sweep_store.overwrite" and
  // "sweep_store.resume", "there is no sweep store {file} to resume" and "{file} is not a
  // sweep store (no valid header)" (record_file.cpp).
  const char* format_line;         // "# vibroimpact sweep store, format 1"
  const char* noun;                // "sweep store"
  const char* exists_message;      // {file}
  const char* no_header_message;   // {file}
  const char* other_case_message;  // {file} {differences}
  const char* other_study_message;       // {file} {differences}
  const char* other_definition_message;  // read(): {file}
};

/// A new store at `file` holding `header`: its folder made, the study's lock taken first, an
/// existing store refused unless `overwrite`, the header written atomically (replace_file).
RecordFile create_store_file(const std::filesystem::path& file, const Header& header, bool overwrite,
                             StoreDurability durability, const StoreKind& kind);

struct ResumedStoreFile {
  RecordFile file;
  FileContent content;  // what the file held (its torn last line, if any, is cut off the file)
};
/// An existing store to continue: the lock taken first, the header checked against `now`
/// (same case: same_case(); same study: the study hash), a torn last line cut off.
ResumedStoreFile resume_store_file(const std::filesystem::path& file, const Header& now, StoreDurability durability,
                                   const StoreKind& kind);

/// The content of a store to read (no lock): its header must be valid and its study hash
/// `study_hash`.
FileContent read_store_file(const std::filesystem::path& file, std::uint64_t study_hash, const StoreKind& kind);

}  // namespace vibroimpact::store_file
