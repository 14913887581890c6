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

struct Criteria;  // reference/criteria.h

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

// One naming scheme for criteria in C++: a criterion is named by its dotted
// path under simulate's JSON `criteria` ("rms_deviation_m_per_s2",
// "contact_force_N.rise_max", "jump.rise"), whether it is one run's
// (criteria_by_name), one realisation's (CriteriaSample) or a statistic over
// the realisations (MonteCarloResult::statistics). The JSON that
// run_montecarlo returns and `coscad montecarlo` writes nests the same names
// (criteria.contact_force_N.rise_max.p50), so json_at(j, "criteria." + name)
// finds a criterion's statistics object there.

// One run's numeric criteria by dotted name, booleans as 0/1 (the jump
// flags), criteria the run has no segment for left out: exactly a
// realisation's CriteriaSample.
CriteriaSample criteria_by_name(const Criteria& criteria);

// The value of the named criterion; throws InputError naming the criterion
// and the names `sample` has when it has no such criterion.
double criterion_value(const CriteriaSample& sample, const std::string& name);

// One criterion over the realisations. The fields are the JSON's "mean",
// "p2.5", "p50" and "p97.5" (percentile_sorted), to the bit.
struct CriterionStatistics {
  std::size_t count = 0;  // realisations that have the criterion
  double mean = 0.0;      // summed in index order: the same bits for any thread count
  double p2_5 = 0.0;
  double p50 = 0.0;
  double p97_5 = 0.0;
};

// The statistics of every criterion of the first realisation (a criterion
// left out for lack of a segment is left out in every one), by dotted name.
std::map<std::string, CriterionStatistics> criteria_statistics(const std::vector<CriteriaSample>& samples);

// A Monte Carlo as C++ values: what run_montecarlo writes as JSON, plus the
// realisations themselves, all under the dotted names. The result owns
// everything it holds (plain values, no reference into the case).
struct MonteCarloResult {
  std::size_t samples = 0;  // asked for (refused realisations included)
  std::uint64_t seed = 0;
  std::vector<CriteriaSample> realisations;  // in index order, the refused left out
  std::map<std::string, CriterionStatistics> statistics;
  std::vector<std::string> refused;  // messages of the realisations whose cam cannot be cut

  // statistics.at(name), but throws InputError naming the criterion and the
  // names there are.
  const CriterionStatistics& criterion(const std::string& name) const;
};

// montecarlo_samples and criteria_statistics in one call. Throws InputError
// as montecarlo_samples does, and UndercutError when every realisation is
// refused (as run_montecarlo).
MonteCarloResult montecarlo(const Case& base, const MonteCarloOptions& options);

// run_montecarlo's JSON from a MonteCarloResult: the same text as
// run_montecarlo(base, options) for the options the result was run with.
nlohmann::json montecarlo_to_json(const Case& base, const MonteCarloResult& result);

}  // namespace coscad
