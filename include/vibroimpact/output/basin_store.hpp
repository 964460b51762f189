// SPDX-License-Identifier: MIT
#pragma once
// The resumable result store of a basin map (analysis/basins.hpp): the sweep store's file
// format (sweep_store.hpp: header written atomically, one checksummed JSON line per record,
// each made durable with fdatasync by the store's sync thread, torn or corrupted lines ignored, an exclusive lock), with
// its own format line "# vibroimpact basin store, format 1", the basin definition as the
// study text and the rows as units. Records: {"type":"seeds",...} once, then
// {"type":"row","row":iy,"cells":[...]} per row. Doubles are exact (shortest round trip).
#include <filesystem>
#include <span>
#include <string>

#include "vibroimpact/analysis/basins.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/output/sweep_store.hpp"

namespace vibroimpact {

/// One record as a store line (with checksum and '\n'), and back (false for an invalid line).
std::string basin_record_line(const BasinRecord& record);
bool parse_basin_record_line(std::string_view line, BasinRecord& record);

class BasinStore {
 public:
  using Durability = SweepStore::Durability;

  /// Starts a new store at `file`; an existing one is refused (InputError, key
  /// "basin_store.overwrite") unless `overwrite`. Throws OutputError when it cannot be written.
  static BasinStore create(const std::filesystem::path& file, const CaseFile& base, const BasinDefinition& def,
                           bool overwrite = false, Durability durability = Durability::SyncEveryRecord);
  /// Opens an existing store to continue it; refuses (InputError, key "basin_store.resume") a
  /// missing file, a file without a valid basin-store header, or one made for another case or
  /// definition (naming the lines that differ). Cuts off a torn last line.
  static BasinStore resume(const std::filesystem::path& file, const CaseFile& base, const BasinDefinition& def,
                           Durability durability = Durability::SyncEveryRecord);
  /// Reads the results a store holds (its definition hash must be that of `def`).
  static BasinResults read(const std::filesystem::path& file, const BasinDefinition& def,
                           SweepStoreReadReport* report = nullptr);

  BasinStore(BasinStore&& other) noexcept = default;
  BasinStore& operator=(BasinStore&&) = delete;
  BasinStore(const BasinStore&) = delete;

  /// Appends one record durably. Thread-safe. Throws OutputError when the write fails.
  void append(const BasinRecord& record);
  /// Appends several records with one write and one sync (group commit). Thread-safe.
  void append_all(std::span<const BasinRecord> records);

  const BasinResults& loaded() const { return loaded_; }
  const SweepStoreReadReport& read_report() const { return report_; }

 private:
  explicit BasinStore(RecordFile records);
  RecordFile records_;  // the open, locked file
  BasinResults loaded_;
  SweepStoreReadReport report_;
};

}  // namespace vibroimpact
