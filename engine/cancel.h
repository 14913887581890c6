// Stopping a long run from outside it (the Python module's Ctrl-C and
// progress callback): the caller installs a flag for its thread with
// CancelScope, and the engine's long loops call throw_if_cancelled(), which
// throws Cancelled once the flag is set: every RK4 step and every output
// point of simulate (engine/run.cc), every item of parallel_for
// (engine/parallel.h hands the flag to its worker threads, which are joined
// as for any other exception). Without a scope nothing is ever cancelled:
// the command line installs none.
#pragma once

#include <atomic>
#include <exception>

namespace coscad {

// Not a std::runtime_error, so that no layer takes it for a solver's failure.
class Cancelled : public std::exception {
 public:
  const char* what() const noexcept override { return "coscad: the run was cancelled"; }
};

// The calling thread's flag (nullptr: none installed).
inline thread_local const std::atomic<bool>* cancel_flag = nullptr;

class CancelScope {
 public:
  explicit CancelScope(const std::atomic<bool>* flag) : saved_(cancel_flag) { cancel_flag = flag; }
  ~CancelScope() { cancel_flag = saved_; }
  CancelScope(const CancelScope&) = delete;
  CancelScope& operator=(const CancelScope&) = delete;

 private:
  const std::atomic<bool>* saved_;
};

inline void throw_if_cancelled() {
  if (cancel_flag != nullptr && cancel_flag->load(std::memory_order_relaxed)) throw Cancelled();
}

}  // namespace coscad
