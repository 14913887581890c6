// Runs that several checks read, made once per process: a value per key
// (the canonical case, its JSON echo, with whatever else selects the run),
// computed by the first thread that asks for it while any other thread
// asking for the same key waits for that result. A value depends only on
// its key, so what a check reads does not depend on which table asked
// first, on the order of the tables or on the thread count.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/case.h"
#include "reference/criteria.h"

namespace coscad {

template <class T>
class OnceCache {
 public:
  // The value of `key`, made by make() on first use. A make() that throws
  // leaves the key unset: the exception reaches this caller, and the next
  // caller tries again.
  template <class Make>
  const T& get(const std::string& key, Make&& make) {
    std::shared_ptr<Slot> slot;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      std::shared_ptr<Slot>& s = slots_[key];
      if (!s) s = std::make_shared<Slot>();
      slot = s;
      ++requests_;
    }
    std::call_once(slot->once, [&] {
      slot->value = make();
      std::lock_guard<std::mutex> lock(mutex_);
      ++made_;
    });
    return slot->value;
  }

  // Work counters: values made, and requests (made + shared).
  std::size_t made() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return made_;
  }
  std::size_t requests() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return requests_;
  }

 private:
  struct Slot {
    std::once_flag once;
    T value{};
  };
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Slot>> slots_;  // a slot, once made, is never moved or freed
  std::size_t made_ = 0, requests_ = 0;
};

// What the checks read of one simulate run: its JSON (as `coscad simulate`
// writes it, with timing) and its criteria.
struct SharedSimulation {
  nlohmann::json json;
  Criteria criteria;
};

// simulate_case(c), integrated once per process per resolved case
// (case_to_json(c), which holds the solver settings).
const SharedSimulation& shared_simulation(const Case& c);

// Work counters of the process's shared runs, for the tests and the
// validation's own profile: simulate runs made and asked for, Monte Carlo
// batches (memoised_montecarlo, validation/studies.h) made and asked for.
struct SharedRunCounts {
  std::size_t simulations_made = 0, simulations_requested = 0;
  std::size_t montecarlo_made = 0, montecarlo_requested = 0;
};
SharedRunCounts shared_run_counts();

}  // namespace coscad
