// SPDX-License-Identifier: MIT
#pragma once
// The worker threads of one rank: they take units from a queue the rank's main thread fills,
// compute them, and leave what they produce (pieces of result, "done", failures) in an outbox
// the main thread empties. Only the main thread talks to other ranks.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "vibroimpact/distributed/work_pool.hpp"

namespace vibroimpact::distributed {

struct OutboxEntry {
  enum class Kind { Piece, Done, Failed } kind = Kind::Done;
  std::uint64_t unit = 0;
  std::string bytes;         // Piece: the piece; Failed: the error message
  double busy_s = 0.0;       // Done, Failed: wall time of compute()
  double cpu_s = 0.0;        // Done, Failed: CPU time of compute() on its thread
  std::exception_ptr error;  // Failed
};

class RankThreads {
 public:
  /// threads == 0: all cores.
  RankThreads(unsigned threads, const ComputeUnit& compute);
  ~RankThreads();
  RankThreads(const RankThreads&) = delete;
  RankThreads& operator=(const RankThreads&) = delete;

  unsigned threads() const { return static_cast<unsigned>(pool_.size()); }
  /// Queues one unit for the next free thread.
  void push(std::uint64_t unit);
  /// What the threads produced since the last call; waits up to `timeout` when there is none.
  std::vector<OutboxEntry> take(std::chrono::milliseconds timeout);

 private:
  void work();
  void post(OutboxEntry entry);

  const ComputeUnit& compute_;
  std::mutex mutex_;
  std::condition_variable work_ready_, outbox_ready_;
  std::deque<std::uint64_t> queue_;
  bool closed_ = false;
  std::vector<OutboxEntry> outbox_;
  std::vector<std::thread> pool_;
};

/// The message of an exception (what() or "unknown error").
std::string error_message(const std::exception_ptr& error);

}  // namespace vibroimpact::distributed
