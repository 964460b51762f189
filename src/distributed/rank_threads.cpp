// SPDX-License-Identifier: MIT
#include "rank_threads.hpp"

#include <time.h>

#include <algorithm>

namespace vibroimpact::distributed {
namespace {

/// CPU time of the calling thread.
double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

RankThreads::RankThreads(unsigned threads, const ComputeUnit& compute) : compute_(compute) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  pool_.reserve(threads);
  for (unsigned t = 0; t < threads; ++t) pool_.emplace_back([this] { work(); });
}

RankThreads::~RankThreads() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  work_ready_.notify_all();
  for (auto& t : pool_) t.join();
}

void RankThreads::push(std::uint64_t unit) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(unit);
  }
  work_ready_.notify_one();
}

std::vector<OutboxEntry> RankThreads::take(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (outbox_.empty()) outbox_ready_.wait_for(lock, timeout, [this] { return !outbox_.empty(); });
  std::vector<OutboxEntry> out;
  out.swap(outbox_);
  return out;
}

void RankThreads::post(OutboxEntry entry) {
  {
    std::lock_guard lock(mutex_);
    outbox_.push_back(std::move(entry));
  }
  outbox_ready_.notify_one();
}

void RankThreads::work() {
  for (;;) {
    std::uint64_t unit = 0;
    {
      std::unique_lock lock(mutex_);
      work_ready_.wait(lock, [this] { return closed_ || !queue_.empty(); });
      if (queue_.empty()) return;  // closed and drained
      unit = queue_.front();
      queue_.pop_front();
    }
    const EmitPiece emit = [this, unit](std::string bytes) {
      post({OutboxEntry::Kind::Piece, unit, std::move(bytes), 0.0, 0.0, nullptr});
    };
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = thread_cpu_s();
    OutboxEntry end{OutboxEntry::Kind::Done, unit, {}, 0.0, 0.0, nullptr};
    try {
      compute_(unit, emit);
    } catch (...) {
      end.kind = OutboxEntry::Kind::Failed;
      end.error = std::current_exception();
      end.bytes = error_message(end.error);
    }
    end.busy_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    end.cpu_s = thread_cpu_s() - cpu0;
    post(std::move(end));
  }
}

std::string error_message(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown error";
  }
}

}  // namespace vibroimpact::distributed
