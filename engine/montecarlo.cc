#include "engine/montecarlo.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "engine/case_keys.h"
#include "engine/json_results.h"
#include "engine/distributed.h"
#include "engine/parallel.h"
#include "engine/run.h"
#include "reference/input_error.h"
#include "reference/random_normal.h"

namespace coscad {
namespace {

// Numeric leaves of a criteria object by dotted name (booleans as 0/1).
void flatten(const nlohmann::json& j, const std::string& prefix, std::map<std::string, double>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) flatten(*it, name, out);
    else if (it->is_boolean()) out[name] = it->get<bool>() ? 1.0 : 0.0;
    else if (it->is_number()) out[name] = it->get<double>();
  }
}

}  // namespace

double percentile_sorted(const std::vector<double>& v, double q) {
  if (v.empty()) return std::nan("");
  const double h = (static_cast<double>(v.size()) - 1.0) * q / 100.0;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::vector<double> criterion_values(const std::vector<CriteriaSample>& samples, const std::string& name) {
  std::vector<double> v;
  for (const CriteriaSample& s : samples) {
    const auto it = s.find(name);
    if (it != s.end()) v.push_back(it->second);
  }
  return v;
}

namespace {
constexpr const char* kRefusedName = "refused";
}  // namespace

std::vector<CriteriaSample> montecarlo_samples(const Case& base, const MonteCarloOptions& o,
                                               std::vector<std::string>* refused) {
  if (!is_random(base.lift_error.mode)) {
    throw_input_error("lift_error.mode", "simulated, inspection_sampled or inspection_like for montecarlo (random realisations)",
                      "'" + to_string(base.lift_error.mode) + "'");
  }
  if (o.samples < 1) throw_input_error("--samples", "a number of realisations >= 1", std::to_string(o.samples));
  // Rank r of an MPI run takes realisations r, r + size, ...; threads
  // share a rank's items; everything is gathered back in index order.
  // The case resolved once: its program (every table fitted once), the
  // error's shape and the inspection data serve every realisation.
  const Setup setup = resolve(base);
  const Distribution d = distribution();
  const std::size_t mine = o.samples / d.size + (static_cast<std::size_t>(d.rank) < o.samples % d.size ? 1 : 0);
  std::vector<std::string> encoded(mine);
  parallel_for(
      mine, o.threads,
      [&](std::size_t k) {
        const std::size_t i = static_cast<std::size_t>(d.rank) + k * static_cast<std::size_t>(d.size);
        const std::uint64_t seed = o.consecutive_seeds ? o.seed + i : realisation_seed(o.seed, i);
        CriteriaSample s;
        try {
          s = criteria_by_name(simulate(with_lift_error_seed(setup, seed)).criteria);
        } catch (const UndercutError& e) {
          // A realisation whose machined cam cannot be cut: counted, left
          // out of the statistics.
          encoded[k] = nlohmann::json{{kRefusedName, e.what()}}.dump();
          return;
        }
        // Exact round trip of the doubles through JSON text (nlohmann
        // writes the shortest representation that reads back the same).
        encoded[k] = nlohmann::json(s).dump();
      },
      o.progress);
  std::vector<CriteriaSample> results;
  for (const std::string& text : gather_in_index_order(encoded, o.samples)) {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (j.contains(kRefusedName)) {
      if (refused) refused->push_back(j[kRefusedName].get<std::string>());
      continue;
    }
    results.push_back(j.get<CriteriaSample>());
  }
  return results;
}

nlohmann::json run_montecarlo(const Case& base, const MonteCarloOptions& o) {
  std::vector<std::string> refused;
  const std::vector<CriteriaSample> results = montecarlo_samples(base, o, &refused);
  if (results.empty()) throw UndercutError("every realisation refused: " + refused.front());
  return montecarlo_to_json(base, o, results, refused);
}

nlohmann::json montecarlo_to_json(const Case& base, const MonteCarloOptions& o,
                                  const std::vector<CriteriaSample>& results,
                                  const std::vector<std::string>& refused) {
  MonteCarloResult r;
  r.samples = o.samples;
  r.seed = o.seed;
  r.statistics = criteria_statistics(results);
  r.refused = refused;
  return montecarlo_to_json(base, r);
}

nlohmann::json montecarlo_to_json(const Case& base, const MonteCarloResult& r) {
  // The statistics nested under the dotted names' parts.
  nlohmann::json criteria = nlohmann::json::object();
  for (const auto& [name, st] : r.statistics) {
    std::string pointer = "/" + name;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    criteria[nlohmann::json::json_pointer(pointer)] = {
        {"mean", st.mean}, {"p2.5", st.p2_5}, {"p50", st.p50}, {"p97.5", st.p97_5}};
  }
  nlohmann::json out{{"samples", r.samples}, {"seed", r.seed}, {"case", case_to_json(base)}, {"criteria", criteria}};
  if (!r.refused.empty()) out["refused"] = {{"realisations", r.refused.size()}, {"first", r.refused.front()}};
  return out;
}

CriteriaSample criteria_by_name(const Criteria& criteria) {
  CriteriaSample s;
  flatten(criteria_to_json(criteria), "", s);
  return s;
}

namespace {

// "a, b, c" of a map's names, for messages.
template <class Map>
std::string names_of(const Map& m) {
  std::string text;
  for (const auto& entry : m) text += (text.empty() ? "" : ", ") + entry.first;
  return text.empty() ? "(none)" : text;
}

}  // namespace

double criterion_value(const CriteriaSample& sample, const std::string& name) {
  const auto it = sample.find(name);
  if (it == sample.end()) throw_input_error("criterion", "one of " + names_of(sample), "'" + name + "'");
  return it->second;
}

std::map<std::string, CriterionStatistics> criteria_statistics(const std::vector<CriteriaSample>& results) {
  std::map<std::string, CriterionStatistics> out;
  if (results.empty()) return out;
  // Names present in every realisation (a criterion omitted for lack of a
  // segment is omitted in all of them).
  for (const auto& [name, value] : results.front()) {
    (void)value;
    std::vector<double> v = criterion_values(results, name);
    double sum = 0.0;
    for (double x : v) sum += x;  // index order: the same bits for any thread count
    std::sort(v.begin(), v.end());
    CriterionStatistics& st = out[name];
    st.count = v.size();
    st.mean = sum / static_cast<double>(v.size());
    st.p2_5 = percentile_sorted(v, 2.5);
    st.p50 = percentile_sorted(v, 50.0);
    st.p97_5 = percentile_sorted(v, 97.5);
  }
  return out;
}

const CriterionStatistics& MonteCarloResult::criterion(const std::string& name) const {
  const auto it = statistics.find(name);
  if (it == statistics.end()) throw_input_error("criterion", "one of " + names_of(statistics), "'" + name + "'");
  return it->second;
}

MonteCarloResult montecarlo(const Case& base, const MonteCarloOptions& o) {
  MonteCarloResult r;
  r.samples = o.samples;
  r.seed = o.seed;
  r.realisations = montecarlo_samples(base, o, &r.refused);
  if (r.realisations.empty()) throw UndercutError("every realisation refused: " + r.refused.front());
  r.statistics = criteria_statistics(r.realisations);
  return r;
}

}  // namespace coscad
