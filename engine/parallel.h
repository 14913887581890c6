// Index-parallel loops whose results do not depend on the thread count:
// fn(i) fills slot i; the work is handed out by an atomic counter and the
// first exception stops the rest and is rethrown on the calling thread.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "engine/cancel.h"

namespace coscad {

// threads = 0: every core. progress(done, n) is called under a lock. The
// caller's cancel flag (engine/cancel.h) holds in the workers too, and is
// checked before each item.
inline void parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& fn,
                         const std::function<void(std::size_t, std::size_t)>& progress = {}) {
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex mutex;
  std::exception_ptr error;
  const std::atomic<bool>* const cancel = cancel_flag;
  auto worker = [&] {
    const CancelScope scope(cancel);
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        throw_if_cancelled();
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        next = n;  // stop handing out work
        return;
      }
      const std::size_t d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(mutex);
        progress(d, n);
      }
    }
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned count = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads ? threads : hw, n)));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < count; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace coscad
