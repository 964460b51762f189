// SPDX-License-Identifier: MIT
#pragma once
// The resumable result store of a parameter study (analysis/sweep.hpp): a text file that
// grows by one line per finished point or bifurcation step, so a study stopped at any moment
// (Ctrl-C, kill -9) loses at most the units that were being computed; a power loss also those
// of the disk sync under way.
//
// Format (UTF-8 text):
//   # vibroimpact sweep store, format 1          header, written atomically (temp + rename)
//   # case_hash <16 hex>                          FNV-1a 64 of case_to_toml(base case)
//   # study_hash <16 hex>                         FNV-1a 64 of sweep_definition_text(study)
//   # points <N>
//   # vary <spec>                                 one per axis, as given
//   # case | <line>                               the case as TOML, one line each
//   # study | <line>                              the study definition, one line each
//   # end of header
//   <json> #<16 hex>                              one record: JSON object, ' #', FNV-1a 64
//                                                 of the JSON text, '\n'
// Each record is written with one write() before append() returns, and made durable with
// fdatasync() by the store's sync thread right after (record_file.hpp, StoreDurability). A record is valid only when its line is complete (ends in '\n') and its checksum
// matches; anything else (a torn last line after kill -9, garbage after a crash) is ignored,
// and on resume an incomplete last line is cut off before new records are appended.
// Records hold exact doubles (shortest round-trip text; NaN as null), so results read back
// are bit-identical to those computed.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/model/case.hpp"
#include "vibroimpact/output/record_file.hpp"

namespace vibroimpact {

/// FNV-1a 64-bit hash.
std::uint64_t fnv1a64(std::string_view text);

/// One record as a store line (with checksum and '\n'), and back. parse returns false for an
/// invalid line (bad checksum, malformed JSON, incomplete).
std::string sweep_record_line(const SweepRecord& record);
bool parse_sweep_record_line(std::string_view line, SweepRecord& record);

/// What reading a store found.
struct SweepStoreReadReport {
  std::size_t records = 0;         // valid records used
  std::size_t invalid_lines = 0;   // torn or corrupted lines ignored
  std::size_t duplicates = 0;      // records for a unit already read (first one kept)
  std::size_t out_of_study = 0;    // records that do not belong to the study (ignored)
  bool torn_tail = false;          // the file did not end with a complete line
  std::uintmax_t valid_bytes = 0;  // length up to the last complete line
};

class SweepStore {
 public:
  using Durability = StoreDurability;

  /// Both create() and resume() first take the study's exclusive lock, FILE.lock beside the
  /// store (kept until the store is closed); another study holding it: InputError "is being
  /// written by another running study". Of studies started at once exactly one proceeds.
  ///
  /// Starts a new store at `file`. An existing store is refused (InputError, key
  /// "sweep_store.overwrite": "already holds a study ...") unless `overwrite`.
  /// Throws OutputError when the file cannot be written.
  static SweepStore create(const std::filesystem::path& file, const CaseFile& base, const SweepDefinition& def,
                           bool overwrite = false, Durability durability = Durability::SyncEveryRecord);

  /// Opens an existing store to continue it. Throws InputError (key "sweep_store.resume")
  /// when the file is missing or
  /// has no valid header, or when it was made for a different case or study: the message
  /// names the store and the first lines that differ (e.g. "support.offset = 0.03" now
  /// "support.offset = 0.031"). Cuts off a torn last line.
  static SweepStore resume(const std::filesystem::path& file, const CaseFile& base, const SweepDefinition& def,
                           Durability durability = Durability::SyncEveryRecord);

  /// Reads the results a store holds, e.g. to write the final CSV from it. Throws InputError
  /// when the file has no valid header or its study hash is not that of `def` (the case is not
  /// checked).
  static SweepResults read(const std::filesystem::path& file, const SweepDefinition& def,
                           SweepStoreReadReport* report = nullptr);

  SweepStore(SweepStore&& other) noexcept = default;
  SweepStore& operator=(SweepStore&&) = delete;
  SweepStore(const SweepStore&) = delete;

  /// Appends one record durably. Thread-safe. Throws OutputError when the write fails.
  void append(const SweepRecord& record);
  /// Appends several records with one write and one sync (group commit). Thread-safe.
  void append_all(std::span<const SweepRecord> records);

  /// The results the file held when opened (empty for a new store).
  const SweepResults& loaded() const { return loaded_; }
  const SweepStoreReadReport& read_report() const { return report_; }
  const std::filesystem::path& file() const { return records_.file(); }

 private:
  explicit SweepStore(RecordFile records);
  RecordFile records_;  // the open, locked file
  SweepResults loaded_;
  SweepStoreReadReport report_;
};

}  // namespace vibroimpact
