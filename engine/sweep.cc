#include "engine/sweep.h"

#include <nlohmann/json.hpp>

#include "engine/case_keys.h"
#include "engine/json_results.h"
#include "engine/montecarlo.h"
#include "engine/parallel.h"
#include "engine/run.h"
#include "reference/input_error.h"

namespace coscad {

nlohmann::json run_sweep(const Case& base, const SweepOptions& o) {
  if (o.values.empty()) throw_input_error("sweep " + o.key, "at least one value (KEY=V1,V2,...)", "none");
  std::vector<Case> cases;
  std::vector<Setup> setups;
  for (const std::string& v : o.values) {
    Case c = base;
    apply_assignment(c, o.key + "=" + v);  // every value is checked before anything runs
    if (o.samples > 0) check_case(c);
    else setups.push_back(resolve(c));
    cases.push_back(c);
  }
  std::vector<nlohmann::json> points(cases.size());
  // A point whose cam cannot be cut is reported as such; the others run.
  std::vector<std::string> refused(cases.size());
  if (o.samples > 0) {
    // Monte Carlo parallelises over realisations; the points go one by one.
    for (std::size_t i = 0; i < cases.size(); ++i) {
      MonteCarloOptions mo{o.samples, o.seed, o.threads, {}, false};
      if (o.progress) {
        const std::size_t before = i * o.samples, total = cases.size() * o.samples;
        mo.progress = [&o, before, total](std::size_t done, std::size_t) { o.progress(before + done, total); };
      }
      try {
        points[i] = run_montecarlo(cases[i], mo)["criteria"];
      } catch (const UndercutError& e) {
        refused[i] = e.what();
      }
    }
  } else {
    parallel_for(cases.size(), o.threads, [&](std::size_t i) {
      try {
        points[i] = criteria_to_json(simulate(setups[i]).criteria);
      } catch (const UndercutError& e) {
        refused[i] = e.what();
      }
    }, o.progress);
  }
  nlohmann::json out{{"key", o.key}, {"values", o.values}, {"points", nlohmann::json::array()}};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (refused[i].empty()) out["points"].push_back({{"value", o.values[i]}, {"criteria", points[i]}});
    else out["points"].push_back({{"value", o.values[i]}, {"refused", refused[i]}});
  }
  if (o.samples > 0) out["samples"] = o.samples, out["seed"] = o.seed;
  return out;
}

}  // namespace coscad
