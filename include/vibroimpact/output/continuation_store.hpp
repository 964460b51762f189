// SPDX-License-Identifier: MIT
#pragma once
// The resumable store of a continuation run (analysis/continuation.hpp): the sweep store's
// file format (sweep_store.hpp: header written atomically, one checksummed JSON line per
// record made durable with fdatasync by the store's sync thread, torn or corrupted lines ignored, an exclusive lock),
// with its own format line "# vibroimpact continuation store, format 1", the continuation's
// definition (continuation_definition_text) as the study text and max_points as the units.
// Records:
//   {"type":"point","index":i,"parameter":...,"orbit":{...},"bifurcations":[...],"state":{...}}
//     one per accepted branch point (a ContinuationCheckpoint), in order
//   {"type":"end","stop_reason":"...","orbits_computed":n}
//     once, when the run ended by itself (not when it was interrupted)
// Doubles are exact (shortest round trip; NaN and infinities as the strings "nan", "inf",
// "-inf"), so a resumed run goes on from bit-identical state and writes identical files.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "vibroimpact/analysis/continuation.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/output/sweep_store.hpp"

namespace vibroimpact {

/// A canonical text of what decides the branch besides the case: every field of `options`
/// that the branch depends on (not the callbacks) and the start guess, exact.
std::string continuation_definition_text(const ContinuationOptions& options, const MachineState& start);

struct ContinuationEnd {
  std::string stop_reason;
  int orbits_computed = 0;
};

struct ContinuationRecord {
  std::optional<ContinuationCheckpoint> point;
  std::size_t index = 0;  // of the point along the branch
  std::optional<ContinuationEnd> end;
};

/// One record as a store line (with checksum and '\n'), and back (false for an invalid line).
std::string continuation_record_line(const ContinuationRecord& record);
bool parse_continuation_record_line(std::string_view line, ContinuationRecord& record);

/// What a store holds: the contiguous run of points 0, 1, ... and the end record, if any.
struct ContinuationStoreContent {
  std::vector<ContinuationCheckpoint> points;
  std::optional<ContinuationEnd> end;
};

class ContinuationStore {
 public:
  using Durability = SweepStore::Durability;

  /// Starts a new store at `file`; an existing one is refused (InputError, key
  /// "continuation_store.overwrite") unless `overwrite`. Throws OutputError when it cannot
  /// be written. Takes the study's lock first, as the sweep store does.
  static ContinuationStore create(const std::filesystem::path& file, const CaseFile& base,
                                  const std::string& definition_text, std::size_t max_points, bool overwrite = false,
                                  Durability durability = Durability::SyncEveryRecord);
  /// Opens an existing store to continue it; refuses (InputError, key
  /// "continuation_store.resume") a missing file, a file without a valid header, or one made
  /// for another case or definition (naming the lines that differ). Cuts off a torn last line.
  static ContinuationStore resume(const std::filesystem::path& file, const CaseFile& base,
                                  const std::string& definition_text, std::size_t max_points,
                                  Durability durability = Durability::SyncEveryRecord);
  /// Reads what a store holds (its definition hash must be that of `definition_text`).
  static ContinuationStoreContent read(const std::filesystem::path& file, const std::string& definition_text,
                                       SweepStoreReadReport* report = nullptr);

  ContinuationStore(ContinuationStore&& other) noexcept = default;
  ContinuationStore& operator=(ContinuationStore&&) = delete;
  ContinuationStore(const ContinuationStore&) = delete;

  /// Appends one record durably. Throws OutputError when the write fails.
  void append(const ContinuationRecord& record);

  const ContinuationStoreContent& loaded() const { return loaded_; }
  const SweepStoreReadReport& read_report() const { return report_; }

 private:
  explicit ContinuationStore(RecordFile records);
  RecordFile records_;  // the open, locked file (output/record_file.hpp)
  ContinuationStoreContent loaded_;
  SweepStoreReadReport report_;
};

}  // namespace vibroimpact
