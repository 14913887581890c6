// Monte Carlo over lift-error realisations: the thesis's numbers
// are single random draws; the distribution over many seeds is what a
// production batch will show. Realisation i uses the seed
// realisation_seed(seed, i) (or seed + i, MonteCarloOptions), so the result depends only on (case, samples,
// seed), never on the thread count; statistics are taken in index order.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/case.h"

namespace coscad {

struct MonteCarloOptions {
  std::size_t samples = 200;
  std::uint64_t seed = 1;
  unsigned threads = 0;  // 0: every core
  std::function<void(std::size_t done, std::size_t total)> progress;  // may be empty
  // Realisation i takes lift_error.seed = seed + i instead of the derived
  // realisation_seed(seed, i), so each is a case a user can run again
  // (`--set lift_error.seed=K`); the joint suite's realisations are these.
  bool consecutive_seeds = false;
};

// JSON {"samples", "seed", "criteria": {<simulate's names>: {"mean", "p2.5",
// "p50", "p97.5"}}}; booleans count as 0/1 (their mean is the fraction
// true). Throws InputError unless lift_error.mode is simulated or
// inspection_sampled.
nlohmann::json run_montecarlo(const Case& base, const MonteCarloOptions& options);

// The realisations themselves: per index, the numeric criteria by dotted
// name ("rms_deviation_m_per_s2", "contact_force_N.rise_min", ...).
using CriteriaSample = std::map<std::string, double>;
// Realisations whose machined cam is refused (reference/cam_geometry.h)
// are left out and their messages appended to `refused`, if given.
std::vector<CriteriaSample> montecarlo_samples(const Case& base, const MonteCarloOptions& options,
                                               std::vector<std::string>* refused = nullptr);

// run_montecarlo's JSON from realisations already run (the Python module
// returns both).
nlohmann::json montecarlo_to_json(const Case& base, const MonteCarloOptions& options,
                                  const std::vector<CriteriaSample>& samples,
                                  const std::vector<std::string>& refused = {});

// Values of one criterion over the realisations that have it, in index order.
std::vector<double> criterion_values(const std::vector<CriteriaSample>& samples, const std::string& name);

// Percentile q in [0, 100] of sorted values, linear between order
// statistics (Hyndman-Fan type 7, the default of R and numpy).
double percentile_sorted(const std::vector<double>& sorted, double q);

}  // namespace coscad
