// SPDX-License-Identifier: MIT
#pragma once
// The open, locked, append-only file under every durable result store (sweep_store.hpp has
// the format; basin_store.hpp uses it too): a store is this file plus its record codec (how a
// record becomes a line, how lines become results). Opening (create, resume: the lock first,
// the header checks, the torn-tail cut) is shared by every store in output/store_file.hpp.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string_view>

namespace vibroimpact {

/// SyncEveryRecord: every record is made durable (fdatasync) as soon as it is written, by the
/// file's sync thread, so that the study's threads never wait for the disk (a sync takes
/// about 1 ms on an idle disk and can take seconds behind other programs' writes). A record
/// is in the file once append() returns (a killed process loses nothing appended) and on the
/// disk one sync later (a power loss loses at most the records of the sync under way).
/// NoSync: the records are left to the system's write-back.
enum class StoreDurability { SyncEveryRecord, NoSync };

class RecordFile {
 public:
  /// Takes ownership of the open descriptor `fd` (O_APPEND) and of the study's lock `lock_fd`;
  /// `noun` names the store in messages ("sweep store"; a string literal).
  RecordFile(std::filesystem::path file, int fd, int lock_fd, StoreDurability durability, const char* noun);
  RecordFile(RecordFile&& other) noexcept;
  RecordFile& operator=(RecordFile&&) = delete;
  RecordFile(const RecordFile&) = delete;
  ~RecordFile();

  /// Appends complete lines with one write, and (SyncEveryRecord) asks the sync thread for a
  /// sync. Thread-safe: the write is under a lock. Throws OutputError, also for a failed
  /// sync of an earlier record.
  void append(std::string_view lines);
  /// Cuts the file to `bytes` (a torn last line on resume). Throws OutputError.
  void truncate(std::uintmax_t bytes);

  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  int fd_ = -1;
  int lock_fd_ = -1;  // the study's lock (FILE.lock), held while the store is open
  struct SyncThread;  // SyncEveryRecord: the sync thread and its state (outlives moves)
  std::unique_ptr<SyncThread> sync_;
  const char* noun_;
  std::mutex mutex_;
};

}  // namespace vibroimpact
