// SPDX-License-Identifier: MIT
#include "vibroimpact/output/timeseries_csv_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/output/result_writers.hpp"

namespace vibroimpact {

TimeSeriesCsvWriter::TimeSeriesCsvWriter(std::filesystem::path file)
    : file_(std::move(file)), buffer_(new char[kBufferBytes]) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (file_.has_parent_path()) {
    fs::create_directories(file_.parent_path(), ec);
    if (ec) throw OutputError(fmt::format("cannot create folder {}: {}", file_.parent_path().string(), ec.message()));
  }
  std::random_device rd;
  tmp_ = file_.string() + fmt::format(".tmp{:08x}", rd());
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError(fmt::format("cannot write {}: {}", tmp_.string(), std::strerror(errno)));
  const std::string_view header = timeseries_csv_header();
  std::memcpy(buffer_.get(), header.data(), header.size());
  used_ = header.size();
}

TimeSeriesCsvWriter::~TimeSeriesCsvWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void TimeSeriesCsvWriter::add(const TimeSeriesRow& row) noexcept {
  if (kBufferBytes - used_ < kMaxRowBytes) flush();
  used_ += format_timeseries_row(buffer_.get() + used_, row);
  ++rows_;
}

void TimeSeriesCsvWriter::flush() noexcept {
  std::size_t done = 0;
  while (done < used_ && error_ == 0) {
    const ssize_t w = ::write(fd_, buffer_.get() + done, used_ - done);
    if (w > 0) done += static_cast<std::size_t>(w);
    else if (w < 0 && errno != EINTR) error_ = errno;
  }
  used_ = 0;
}

void TimeSeriesCsvWriter::commit() {
  flush();
  if (error_ == 0 && ::close(fd_) != 0) error_ = errno;
  fd_ = -1;
  if (error_ != 0) throw OutputError(fmt::format("cannot write {}: {}", tmp_.string(), std::strerror(error_)));
  std::error_code ec;
  std::filesystem::rename(tmp_, file_, ec);
  if (ec) throw OutputError(fmt::format("cannot rename {} to {}: {}", tmp_.string(), file_.string(), ec.message()));
  committed_ = true;
}

}  // namespace vibroimpact
