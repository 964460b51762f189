// SPDX-License-Identifier: MIT
// The durable record file of every store, and the opening shared by the stores (create,
// resume, read): output/record_file.hpp, store_file.hpp.
#include "vibroimpact/output/record_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <system_error>
#include <thread>

#include <fmt/format.h>

#include "store_file.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/output/sweep_store.hpp"

namespace vibroimpact {

namespace fs = std::filesystem;

// The sync thread: waits for records, syncs, and keeps the first error for append() to report.
// Records written while a sync is under way are covered by the next one, so syncs batch by
// themselves when the disk is slow.
struct RecordFile::SyncThread {
  int fd = -1;
  std::mutex mutex;
  std::condition_variable changed;
  bool unsynced = false, closing = false;
  int error = 0;  // errno of the first failed sync
  std::thread thread;

  void run() {
    std::unique_lock lock(mutex);
    for (;;) {
      changed.wait(lock, [this] { return unsynced || closing; });
      if (!unsynced) return;  // closing, and everything is synced
      unsynced = false;
      lock.unlock();
      const int failed = ::fdatasync(fd) == 0 ? 0 : errno;
      lock.lock();
      if (failed != 0 && error == 0) error = failed;
    }
  }
  void stop() {
    {
      std::lock_guard lock(mutex);
      closing = true;
    }
    changed.notify_one();
    thread.join();
  }
};

RecordFile::RecordFile(fs::path file, int fd, int lock_fd, StoreDurability durability, const char* noun)
    : file_(std::move(file)), fd_(fd), lock_fd_(lock_fd), noun_(noun) {
  if (durability != StoreDurability::SyncEveryRecord) return;
  sync_ = std::make_unique<SyncThread>();
  sync_->fd = fd_;
  try {
    sync_->thread = std::thread([s = sync_.get()] { s->run(); });
  } catch (const std::system_error& e) {
    ::close(fd_);
    ::close(lock_fd_);
    throw OutputError(fmt::format("cannot start the sync thread of the {} {}: {}", noun_, file_.string(), e.what()));
  }
}

RecordFile::RecordFile(RecordFile&& other) noexcept
    : file_(std::move(other.file_)),
      fd_(other.fd_),
      lock_fd_(other.lock_fd_),
      sync_(std::move(other.sync_)),
      noun_(other.noun_) {
  other.fd_ = -1;
  other.lock_fd_ = -1;
}

RecordFile::~RecordFile() {
  if (sync_) sync_->stop();  // the last records synced before the file closes
  if (fd_ >= 0) ::close(fd_);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void RecordFile::append(std::string_view lines) {
  if (lines.empty()) return;
  {
    std::lock_guard lock(mutex_);
    store_file::write_all(fd_, lines, file_);
  }
  if (!sync_) return;
  {
    std::lock_guard lock(sync_->mutex);
    if (sync_->error != 0)
      throw OutputError(fmt::format("cannot sync the {} {}: {}", noun_, file_.string(), std::strerror(sync_->error)));
    sync_->unsynced = true;
  }
  sync_->changed.notify_one();
}

void RecordFile::truncate(std::uintmax_t bytes) {
  if (::ftruncate(fd_, static_cast<off_t>(bytes)) != 0)
    throw OutputError(fmt::format("cannot cut the torn last line of {}: {}", file_.string(), std::strerror(errno)));
}

namespace store_file {

std::string checksummed_line(std::string_view body) { return fmt::format("{} #{:016x}\n", body, fnv1a64(body)); }

std::optional<std::string_view> checked_line_body(std::string_view line) {
  if (line.empty() || line.back() != '\n') return std::nullopt;
  line.remove_suffix(1);
  if (line.size() < 19 || line[line.size() - 18] != ' ' || line[line.size() - 17] != '#') return std::nullopt;
  const std::string_view body = line.substr(0, line.size() - 18);
  if (fmt::format("{:016x}", fnv1a64(body)) != line.substr(line.size() - 16)) return std::nullopt;
  return body;
}

namespace {

// "sweep store" -> "sweep_store.<action>": the InputError key of a store's create or resume.
std::string store_key(const StoreKind& kind, const char* action) {
  std::string key = kind.noun;
  std::replace(key.begin(), key.end(), ' ', '_');
  return key + "." + action;
}

}  // namespace

RecordFile create_store_file(const fs::path& file, const Header& header, bool overwrite, StoreDurability durability,
                             const StoreKind& kind) {
  std::error_code ec;
  if (file.has_parent_path()) {
    fs::create_directories(file.parent_path(), ec);
    if (ec) throw OutputError(fmt::format("cannot create folder {}: {}", file.parent_path().string(), ec.message()));
  }
  LockGuard lock{lock_study(file)};  // lock first: the checks below are then not racing anyone
  if (fs::exists(file, ec) && !overwrite)
    throw InputError(store_key(kind, "overwrite"), fmt::format(fmt::runtime(kind.exists_message), file.string()));
  // The header goes to a temporary file of this process, made durable, then renamed over the store.
  replace_file(file, header_text(header), durability == StoreDurability::SyncEveryRecord);
  const int fd = open_for_append(file);
  return RecordFile(file, fd, lock.release(), durability, kind.noun);
}

ResumedStoreFile resume_store_file(const fs::path& file, const Header& now, StoreDurability durability,
                                   const StoreKind& kind) {
  std::error_code ec;
  const std::string resume_key = store_key(kind, "resume");
  if (!fs::exists(file, ec))
    throw InputError(resume_key, fmt::format("there is no {} {} to resume", kind.noun, file.string()));
  // Lock first: another study still writing this store must not be read, cut or continued.
  LockGuard lock{lock_study(file)};
  const int fd = open_for_append(file);
  ResumedStoreFile opened{RecordFile(file, fd, lock.release(), durability, kind.noun),
                          read_file_content(file, kind.format_line)};
  const FileContent& fc = opened.content;
  if (!fc.header) throw InputError(resume_key, fmt::format(fmt::runtime(kind.no_header_message), file.string()));
  if (!same_case(*fc.header, now))
    throw InputError(resume_key, fmt::format(fmt::runtime(kind.other_case_message), file.string(),
                                                  describe_differences(fc.header->case_lines, now.case_lines)));
  if (fc.header->study_hash != now.study_hash)
    throw InputError(resume_key, fmt::format(fmt::runtime(kind.other_study_message), file.string(),
                                                  describe_differences(fc.header->study_lines, now.study_lines)));
  // Cut off a torn last line so that new records start on a line of their own.
  if (fc.torn_tail) opened.file.truncate(fc.valid_bytes);
  return opened;
}

FileContent read_store_file(const fs::path& file, std::uint64_t study_hash, const StoreKind& kind) {
  FileContent fc = read_file_content(file, kind.format_line);
  if (!fc.header) throw InputError(fmt::format("{} is not a {} (no valid header)", file.string(), kind.noun));
  if (fc.header->study_hash != study_hash)
    throw InputError(fmt::format(fmt::runtime(kind.other_definition_message), file.string()));
  return fc;
}

}  // namespace store_file
}  // namespace vibroimpact
