// Parameter sweeps (the sensitivity studies of thesis chapter 6): one case
// key over a list of values, each point simulated (or, with a random lift
// error and samples > 0, summarised over Monte Carlo realisations). Points
// run in parallel; the result is in the order of the values.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/case.h"

namespace coscad {

struct SweepOptions {
  std::string key;                  // a case key, e.g. speed_rpm
  std::vector<std::string> values;  // as --set would take them
  std::size_t samples = 0;          // > 0: Monte Carlo at each point
  std::uint64_t seed = 1;
  unsigned threads = 0;
  // May be empty; called under a lock as points finish (samples = 0) or as
  // realisations finish (samples > 0: total = points x samples).
  std::function<void(std::size_t done, std::size_t total)> progress;
};

// JSON {"key", "values", "points": [{"value", "criteria"}]}; criteria as
// simulate's, or montecarlo's statistics when samples > 0.
nlohmann::json run_sweep(const Case& base, const SweepOptions& o);

}  // namespace coscad
