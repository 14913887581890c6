// The C++ API's one naming scheme for criteria (engine/montecarlo.h): a
// criterion's name is its dotted path under simulate's JSON `criteria`, for
// one run (criteria_by_name), one realisation (montecarlo_samples) and the
// statistics (montecarlo), and the JSON of run_montecarlo nests the same
// names with the same numbers, to the bit. Compiled through the umbrella
// header, as a user includes it.
#include <catch2/catch.hpp>

#include <coscad/coscad.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/input_error_message.h"

using namespace coscad;

namespace {

// Every number of a JSON object by dotted name (booleans as 0/1): the
// reading of the JSON a user scripts against, independent of the code
// under test.
void leaves(const nlohmann::json& j, const std::string& prefix, std::map<std::string, double>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) leaves(*it, name, out);
    else if (it->is_boolean()) out[name] = it->get<bool>() ? 1.0 : 0.0;
    else if (it->is_number()) out[name] = it->get<double>();
  }
}

Case random_lift_error_case() {
  Case c;
  c.cycles = 1;  // statistics over realisations, not the thesis's third cycle
  c.lift_error.mode = LiftErrorMode::simulated;
  return c;
}

}  // namespace

TEST_CASE("criteria_by_name gives every number of simulate's criteria JSON under its dotted path", "[api]") {
  Case c;
  c.cycles = 1;
  const SimulationResult r = simulate_case(c);
  const CriteriaSample named = criteria_by_name(r.criteria);
  const nlohmann::json j = simulation_to_json(r, false);
  std::map<std::string, double> want;
  leaves(j.at("criteria"), "", want);
  REQUIRE(!want.empty());
  CHECK(named == want);
  // The names read the JSON back through json_at, the dotted reader.
  for (const auto& [name, value] : named) {
    const nlohmann::json* at = json_at(j, "criteria." + name);
    REQUIRE(at != nullptr);
    CHECK((at->is_boolean() ? (at->get<bool>() ? 1.0 : 0.0) : at->get<double>()) == value);
  }
  CHECK(named.count("contact_force_N.rise_max") == 1);
  CHECK(criterion_value(named, "contact_force_N.rise_max") == *r.criteria.contact_force_rise_max_N);
  CHECK(named.count("jump.return") == 1);  // a boolean criterion, as 0/1
}

TEST_CASE("montecarlo's statistics are run_montecarlo's JSON numbers under the same dotted names", "[api]") {
  const Case c = random_lift_error_case();
  const MonteCarloOptions o{8, 11, 2, {}, false};
  const MonteCarloResult r = montecarlo(c, o);
  const nlohmann::json j = run_montecarlo(c, o);
  CHECK(r.samples == 8);
  CHECK(r.seed == 11);
  CHECK(r.realisations.size() == 8);
  CHECK(r.refused.empty());
  CHECK(montecarlo_to_json(c, r).dump() == j.dump());  // the same text

  // One name for a criterion everywhere: a realisation's keys are the
  // statistics' keys, each statistics object is the JSON's at criteria.NAME.
  REQUIRE(!r.statistics.empty());
  for (const auto& [name, value] : r.realisations.front()) {
    (void)value;
    REQUIRE(r.statistics.count(name) == 1);
  }
  for (const auto& [name, st] : r.statistics) {
    const nlohmann::json& stats = j.at("criteria").at(nlohmann::json::json_pointer("/" + [&] {
      std::string p = name;
      std::replace(p.begin(), p.end(), '.', '/');
      return p;
    }()));
    CHECK(st.count == 8);
    CHECK(st.mean == stats.at("mean").get<double>());
    CHECK(st.p2_5 == stats.at("p2.5").get<double>());
    CHECK(st.p50 == stats.at("p50").get<double>());
    CHECK(st.p97_5 == stats.at("p97.5").get<double>());
    // and the statistics are those of the realisations' values
    std::vector<double> v = criterion_values(r.realisations, name);
    std::sort(v.begin(), v.end());
    CHECK(st.p50 == percentile_sorted(v, 50.0));
    CHECK(st.p2_5 >= v.front());
    CHECK(st.p97_5 <= v.back());
  }
  const CriterionStatistics& force = r.criterion("contact_force_N.rise_max");
  CHECK(force.p2_5 <= force.p50);
  CHECK(force.p50 <= force.p97_5);
}

TEST_CASE("an unknown criterion name is refused with the names there are", "[api]") {
  const Case c = random_lift_error_case();
  const MonteCarloResult r = montecarlo(c, MonteCarloOptions{2, 1, 1, {}, false});
  const std::string m = test::message_of([&] { (void)r.criterion("contact_force.rise_max"); });
  CHECK(m.find("criterion: expected one of ") == 0);
  CHECK(m.find("contact_force_N.rise_max") != std::string::npos);
  CHECK(m.find("got 'contact_force.rise_max'") != std::string::npos);
  const std::string m2 = test::message_of([&] { (void)criterion_value(r.realisations.front(), "rms"); });
  CHECK(m2.find("got 'rms'") != std::string::npos);
}
