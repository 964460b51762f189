// SPDX-License-Identifier: MIT
#pragma once
// timeseries.csv written while the run produces it: rows are formatted (shortest round-trip,
// the same bytes as write_timeseries_csv) into a fixed buffer and written to a temporary file
// next to the target whenever the buffer fills, so memory does not grow with the run.
// commit() flushes and renames the temporary file over the target (an interrupted or failed
// run never leaves a half-written timeseries.csv); without commit() the destructor removes it.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {

class TimeSeriesCsvWriter {
 public:
  /// Opens the temporary file (creating missing folders) and writes the header.
  /// Throws OutputError naming the file and the OS error when it cannot.
  explicit TimeSeriesCsvWriter(std::filesystem::path file);
  ~TimeSeriesCsvWriter();
  TimeSeriesCsvWriter(const TimeSeriesCsvWriter&) = delete;
  TimeSeriesCsvWriter& operator=(const TimeSeriesCsvWriter&) = delete;

  /// Appends one row. Never throws and never allocates: a write error is kept and reported
  /// by commit(), so a failing disk does not unwind the integrator.
  void add(const TimeSeriesRow& row) noexcept;
  /// Writes what is buffered, closes and renames into place; throws OutputError (with the OS
  /// error of the first failed write) when any write failed.
  void commit();
  std::size_t rows() const { return rows_; }

 private:
  void flush() noexcept;

  static constexpr std::size_t kBufferBytes = 256 * 1024;
  static constexpr std::size_t kMaxRowBytes = 512;  // 9 numbers of at most 24 characters, commas
  std::filesystem::path file_, tmp_;
  int fd_ = -1;
  std::unique_ptr<char[]> buffer_;
  std::size_t used_ = 0;
  std::size_t rows_ = 0;
  int error_ = 0;  // errno of the first failed write
  bool committed_ = false;
};

}  // namespace vibroimpact
