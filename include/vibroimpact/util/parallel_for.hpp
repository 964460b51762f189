// SPDX-License-Identifier: MIT
#pragma once
// A deterministic parallel loop over [0, count): work items are handed out dynamically to
// `threads` std::threads, but each item writes only its own result slot, so the results do
// not depend on the thread count or on scheduling. Exceptions thrown by an item are captured
// and the first one (lowest index) is rethrown after all threads have joined.
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace vibroimpact {

/// threads == 0: std::thread::hardware_concurrency().
inline void parallel_for(std::size_t count, unsigned threads, const std::function<void(std::size_t index)>& body) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  if (threads == 1 || count <= 1) {
    for (std::size_t i = 0; i < count; ++i) body(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::size_t error_index = count;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      try {
        body(i);
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (i < error_index) {
          error_index = i;
          error = std::current_exception();
        }
      }
    }
  };
  std::vector<std::thread> pool;
  const unsigned n = static_cast<unsigned>(std::min<std::size_t>(threads, count));
  pool.reserve(n);
  for (unsigned t = 0; t < n; ++t) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace vibroimpact
