// The benchmark kit's case files (data/benchmark/cases/) are complete: each
// writes every parameter of the case coscad resolves from it, with the names,
// nesting and types (integers as integers) of the `case` object of
// `coscad simulate --json`, so another tool needs none of coscad's defaults.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "engine/case_file.h"
#include "engine/json_results.h"
#include "reference/input_error.h"
#include "validation/benchmark_compare.h"

#include <unistd.h>

using namespace coscad;
namespace fs = std::filesystem;

namespace {

// The TOML document as JSON, keeping integers integers and floats floats.
nlohmann::json to_json(const toml::node& n) {
  if (const toml::table* t = n.as_table()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [k, v] : *t) j[std::string(k.str())] = to_json(v);
    return j;
  }
  if (const toml::array* a = n.as_array()) {
    nlohmann::json j = nlohmann::json::array();
    for (const toml::node& v : *a) j.push_back(to_json(v));
    return j;
  }
  if (auto v = n.value_exact<std::int64_t>()) return *v;
  if (auto v = n.value_exact<double>()) return *v;
  if (auto v = n.value_exact<bool>()) return *v;
  if (auto v = n.value_exact<std::string>()) return *v;
  FAIL("a TOML value of an unexpected type");
  return nullptr;
}

std::vector<fs::path> case_files() {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(fs::path(COSCAD_DATA_DIR) / "benchmark" / "cases")) {
    if (e.path().extension() == ".toml") v.push_back(e.path());
  }
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

TEST_CASE("benchmark kit: at least 15 cases") { CHECK(case_files().size() >= 15); }

namespace {

nlohmann::json reference_json(const std::string& name) {
  std::ifstream in(fs::path(COSCAD_DATA_DIR) / "benchmark" / "reference" / (name + ".json"));
  return nlohmann::json::parse(in);
}

}  // namespace

TEST_CASE("benchmark kit: every reference names its tier, the kinematic cases theirs") {
  std::size_t kinematic = 0, full = 0;
  for (const fs::path& p : case_files()) {
    const std::string name = p.stem().string();
    INFO(name);
    const nlohmann::json ref = reference_json(name);
    REQUIRE(ref.contains("tier"));
    const std::string tier = ref["tier"].get<std::string>();
    const auto& tiers = benchmark_tiers();
    CHECK(std::find(tiers.begin(), tiers.end(), tier) != tiers.end());
    // The file name says the tier (tier-spec), the case's analysis agrees.
    const bool is_kinematic = name.rfind("kinematics_", 0) == 0;
    CHECK((tier == "kinematics") == is_kinematic);
    CHECK((ref["case"]["analysis"] == "kinematic") == is_kinematic);
    if (name.rfind("one_mass_", 0) == 0) CHECK(tier == "one_mass");
    if (name.rfind("two_mass_", 0) == 0) CHECK(tier == "two_mass");
    kinematic += tier == "kinematics";
    full += tier == "full";
  }
  CHECK(kinematic >= 10);
  CHECK(full == 16);
}

TEST_CASE("benchmark kit: each case's JSON twin is its TOML file") {
  for (const fs::path& p : case_files()) {
    INFO(p.string());
    fs::path twin = p;
    twin.replace_extension(".json");
    std::ifstream in(twin);
    REQUIRE(in);
    const nlohmann::json j = nlohmann::json::parse(in);
    // The dumps compare types too: an integer stays an integer.
    CHECK(j.dump(1) == to_json(toml::parse_file(p.string())).dump(1));
  }
}

TEST_CASE("benchmark kit: each case file is its resolved case") {
  for (const fs::path& p : case_files()) {
    INFO(p.string());
    const nlohmann::json written = to_json(toml::parse_file(p.string()));
    Case c;
    load_case_file(c, p.string());
    nlohmann::json resolved = case_to_json(c);
    // coscad finds an inspection file (or a lift table) beside the case
    // file; the file names it as it is found there.
    for (const auto& [table, key] : {std::pair{"lift_error", "file"}, std::pair{"program", "table_file"}}) {
      if (resolved[table].contains(key)) {
        const fs::path f = resolved[table][key].get<std::string>();
        CHECK(f == (p.parent_path() / written[table][key].get<std::string>()).lexically_normal());
        resolved[table][key] = written[table][key];
      }
    }
    // Segments found in a lift table are the run's (the echo lists them;
    // coscad finds them again from the file and refuses a list that
    // differs): the case as loaded has none yet.
    nlohmann::json expected = written;
    if (written["program"].value("segments_source", "") == "found" && !resolved["program"].contains("segment")) {
      expected["program"].erase("segment");
    }
    // The dumps compare types too: 3 and 3.0 differ.
    CHECK(expected.dump(1) == resolved.dump(1));
  }
}

namespace {

// Calls f(name, uncertainty, reference value) for every number of a group.
void each_number(const nlohmann::json& u, const nlohmann::json& ref, const std::string& prefix,
                 const std::function<void(const std::string&, double, double)>& f) {
  for (const auto& [k, v] : u.items()) {
    if (v.is_object()) each_number(v, ref.at(k), prefix + k + ".", f);
    else f(prefix + k, v.get<double>(), ref.at(k).get<double>());
  }
}

}  // namespace

TEST_CASE("benchmark kit: each tolerance is at least 10 times the reference's uncertainty") {
  // The margin the kit README states: a submission fails by its own error,
  // never by the reference's.
  constexpr double kMargin = 10.0;
  const BenchmarkTolerances& tol = benchmark_tolerances();
  for (const fs::path& p : case_files()) {
    const std::string name = p.stem().string();
    std::ifstream in(fs::path(COSCAD_DATA_DIR) / "benchmark" / "reference" / (name + ".json"));
    const nlohmann::json ref = nlohmann::json::parse(in);
    // A kinematic reference is closed forms in double precision (its own
    // test: the independent submission agrees within 1e-7 of a tolerance).
    if (ref.at("tier") == "kinematics") continue;
    const nlohmann::json& u = ref.at("uncertainty");
    for (const auto& [column, d] : u.at("trace").items()) {
      INFO(name << " trace " << column);
      CHECK(tol.trace_rms.rtol * d.at("scale").get<double>() >= kMargin * d.at("rms").get<double>());
      CHECK(tol.trace_max.rtol * d.at("scale").get<double>() >= kMargin * d.at("max").get<double>());
    }
    for (const char* group : {"criteria", "extrema"}) {
      each_number(u.at(group), ref.at(group), "", [&](const std::string& q, double unc, double value) {
        if (q.rfind("contact_force_N", 0) != 0 && q.rfind("cam_torque_N_m", 0) != 0 &&
            q != "rms_deviation_m_per_s2") {
          return;  // not scored by the kit
        }
        const Tolerance& t = q == "rms_deviation_m_per_s2" ? tol.rms_deviation : tol.force;
        const double allowed = value == 0.0 ? tol.zero_force_atol_N : t.rtol * std::abs(value);
        INFO(name << " " << group << "." << q << ": uncertainty " << unc << ", tolerance " << allowed);
        CHECK(allowed >= kMargin * unc);
      });
    }
  }
}

namespace {

// A kit folder with one hand-made reduced-tier reference (no traces, no
// criteria: the quantities only the reduced tiers score), for the scorer's
// tests until the kit's own one-mass references are in.
struct ReducedFixture {
  fs::path root = fs::temp_directory_path() / ("coscad_reduced_fixture_" + std::to_string(::getpid()));
  fs::path kit = root / "kit", results = root / "results";
  ReducedFixture() {
    fs::remove_all(root);
    fs::create_directories(kit / "cases");
    fs::create_directories(kit / "reference");
    fs::create_directories(results);
    std::ofstream(kit / "cases" / "one_mass_fixture.toml") << "# a hand-made fixture: only its name is read\n";
    std::ofstream(kit / "reference" / "one_mass_fixture.json") << R"({
      "tier": "one_mass",
      "flights": [
        {"lift_off": {"cam_angle_deg": 95.89}, "duration_deg": 0.713, "separation_max_m": 6.76e-7,
         "recontact_velocity_m_per_s": 0.0431},
        {"lift_off": {"cam_angle_deg": 101.2}, "duration_deg": 0.2, "separation_max_m": 1.0e-7,
         "recontact_velocity_m_per_s": 0.01}],
      "separation_speed_rpm": 1480.0,
      "residual_vibration": {"amplitude_m": 2.0e-6, "frequency_Hz": 2600.0}})";
  }
  ~ReducedFixture() { fs::remove_all(root); }
  void submit(const std::string& json) const { std::ofstream(results / "one_mass_fixture.json") << json; }
  BenchmarkComparison compare() const { return compare_with_benchmark(kit.string(), results.string()); }
};

const CheckResult* check_named(const BenchmarkComparison& c, const std::string& id) {
  for (const TableResult& t : c.tables) {
    for (const CheckResult& r : t.checks) {
      if (r.id == id) return &r;
    }
  }
  return nullptr;
}

}  // namespace

TEST_CASE("benchmark compare: the reduced tiers' flights, separation speed and residual vibration") {
  const ReducedFixture f;
  SECTION("the reference's own numbers pass, the tier table counts the case") {
    f.submit(R"({"flights": [{"lift_off": {"cam_angle_deg": 95.89}, "duration_deg": 0.713,
                 "separation_max_m": 6.76e-7, "recontact_velocity_m_per_s": 0.0431}],
                 "separation_speed_rpm": 1480.0,
                 "residual_vibration": {"amplitude_m": 2.0e-6, "frequency_Hz": 2600.0}})");
    const BenchmarkComparison c = f.compare();
    REQUIRE(c.cases.size() == 1);
    CHECK(c.cases[0].tier == "one_mass");
    CHECK(c.cases[0].failed == 0);
    CHECK(c.cases[0].passed == 7);  // 4 numbers of the first flight, the speed, 2 of the vibration
    // The second flight was not given: listed, not failed.
    CHECK(std::find(c.cases[0].not_submitted.begin(), c.cases[0].not_submitted.end(), "flights.2") !=
          c.cases[0].not_submitted.end());
    REQUIRE(c.tiers.size() == 1);
    CHECK(c.tiers[0].tier == "one_mass");
    CHECK(c.tiers[0].passed == 1);
  }
  SECTION("each quantity outside its tolerance fails by name") {
    // The stated tolerances, just outside: 0.1 deg on the lift-off angle,
    // 0.5 % on the separation speed, 1 % on the frequency.
    f.submit(R"({"flights": [{"lift_off": {"cam_angle_deg": 96.0}, "duration_deg": 0.713,
                 "separation_max_m": 6.76e-7, "recontact_velocity_m_per_s": 0.0431}],
                 "separation_speed_rpm": 1488.0,
                 "residual_vibration": {"amplitude_m": 2.0e-6, "frequency_Hz": 2630.0}})");
    const BenchmarkComparison c = f.compare();
    for (const char* id : {"one_mass_fixture.flights.1.lift_off.cam_angle_deg", "one_mass_fixture.separation_speed_rpm",
                           "one_mass_fixture.residual_vibration.frequency_Hz"}) {
      INFO(id);
      const CheckResult* r = check_named(c, id);
      REQUIRE(r);
      CHECK_FALSE(r->passed);
    }
    const CheckResult* inside = check_named(c, "one_mass_fixture.flights.1.duration_deg");
    REQUIRE(inside);
    CHECK(inside->passed);
    CHECK(c.cases[0].failed == 3);
  }
  SECTION("a subset is scored; what it omits is listed as not submitted") {
    f.submit(R"({"separation_speed_rpm": 1481.0})");
    const BenchmarkComparison c = f.compare();
    CHECK(c.cases[0].passed == 1);
    CHECK(c.cases[0].failed == 0);
    for (const char* q : {"flights", "residual_vibration.amplitude_m", "residual_vibration.frequency_Hz"}) {
      INFO(q);
      CHECK(std::find(c.cases[0].not_submitted.begin(), c.cases[0].not_submitted.end(), q) !=
            c.cases[0].not_submitted.end());
    }
  }
  SECTION("a flight's numbers may be a subset; a quantity that is not a number fails") {
    f.submit(R"({"flights": [{"lift_off": {"cam_angle_deg": 95.9}}], "separation_speed_rpm": "1480"})");
    const BenchmarkComparison c = f.compare();
    const CheckResult* angle = check_named(c, "one_mass_fixture.flights.1.lift_off.cam_angle_deg");
    REQUIRE(angle);
    CHECK(angle->passed);
    const CheckResult* speed = check_named(c, "one_mass_fixture.separation_speed_rpm");
    REQUIRE(speed);
    CHECK_FALSE(speed->passed);
    const auto& missing = c.cases[0].not_submitted;
    CHECK(std::find(missing.begin(), missing.end(), "flights.1.duration_deg") != missing.end());
    CHECK(c.cases[0].failed == 1);
  }
  SECTION("a flight where the reference stays in contact fails") {
    std::ofstream(f.kit / "reference" / "one_mass_fixture.json") << R"({"tier": "one_mass", "flights": []})";
    f.submit(R"({"flights": [{"lift_off": {"cam_angle_deg": 95.89}, "duration_deg": 0.1}]})");
    const BenchmarkComparison c = f.compare();  // kept: check_named points into it
    const CheckResult* r = check_named(c, "one_mass_fixture.flights.count");
    REQUIRE(r);
    CHECK_FALSE(r->passed);
  }
  SECTION("a reference without a tier is a broken kit") {
    std::ofstream(f.kit / "reference" / "one_mass_fixture.json") << R"({"flights": []})";
    f.submit("{}");
    CHECK_THROWS_AS(f.compare(), InputError);
  }
}

TEST_CASE("benchmark kit: the reduced tiers' tolerances are at least 10 times their references' uncertainty") {
  // Where a reduced-tier reference states the uncertainty of its own
  // quantities (data/benchmark/README.md, "Reduced tiers": uncertainty.flights
  // parallel to flights, uncertainty.separation_speed_rpm,
  // uncertainty.residual_vibration) and the bisection resolution of its
  // separation speed (sampling.separation_speed_resolution_rpm), each
  // tolerance is at least 10 times it.
  constexpr double kMargin = 10.0;
  const BenchmarkTolerances& tol = benchmark_tolerances();
  auto allowed = [](const Tolerance& t, double value) { return std::max(t.atol, t.rtol * std::abs(value)); };
  for (const fs::path& p : case_files()) {
    const std::string name = p.stem().string();
    const nlohmann::json ref = reference_json(name);
    if (ref.at("tier") != "one_mass" && ref.at("tier") != "two_mass") continue;
    const nlohmann::json u = ref.value("uncertainty", nlohmann::json::object());
    if (ref.contains("separation_speed_rpm")) {
      const double v = ref["separation_speed_rpm"].get<double>();
      INFO(name << " separation_speed_rpm " << v);
      REQUIRE(ref["sampling"].contains("separation_speed_resolution_rpm"));
      CHECK(allowed(tol.separation_speed, v) >= kMargin * ref["sampling"]["separation_speed_resolution_rpm"].get<double>());
      if (u.contains("separation_speed_rpm")) {
        CHECK(allowed(tol.separation_speed, v) >= kMargin * u["separation_speed_rpm"].get<double>());
      }
    }
    if (u.contains("flights")) {
      const nlohmann::json& flights = ref.at("flights");
      REQUIRE(u["flights"].size() == flights.size());
      for (std::size_t i = 0; i < flights.size(); ++i) {
        for (const auto& [q, t] : {std::pair{"lift_off.cam_angle_deg", tol.lift_off_angle},
                                   std::pair{"duration_deg", tol.flight_duration},
                                   std::pair{"separation_max_m", tol.separation_max},
                                   std::pair{"recontact_velocity_m_per_s", tol.recontact_velocity}}) {
          const nlohmann::json* r = json_at(flights[i], q);
          const nlohmann::json* e = json_at(u["flights"][i], q);
          if (!r || !e) continue;
          INFO(name << " flight " << i + 1 << " " << q);
          CHECK(allowed(t, r->get<double>()) >= kMargin * e->get<double>());
        }
      }
    }
    if (u.contains("residual_vibration")) {
      for (const auto& [q, t] : {std::pair{"amplitude_m", tol.vibration_amplitude},
                                 std::pair{"frequency_Hz", tol.vibration_frequency}}) {
        if (!u["residual_vibration"].contains(q)) continue;
        INFO(name << " residual_vibration." << q);
        CHECK(allowed(t, ref.at("residual_vibration").at(q).get<double>()) >=
              kMargin * u["residual_vibration"][q].get<double>());
      }
    }
  }
}
