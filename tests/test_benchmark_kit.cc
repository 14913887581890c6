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
#include "validation/benchmark_compare.h"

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

TEST_CASE("benchmark kit: each case file is its resolved case") {
  for (const fs::path& p : case_files()) {
    INFO(p.string());
    const nlohmann::json written = to_json(toml::parse_file(p.string()));
    Case c;
    load_case_file(c, p.string());
    nlohmann::json resolved = case_to_json(c);
    // coscad finds an inspection file beside the case file; the file names
    // it as it is found there.
    if (resolved["lift_error"].contains("file")) {
      const fs::path f = resolved["lift_error"]["file"].get<std::string>();
      CHECK(f == (p.parent_path() / written["lift_error"]["file"].get<std::string>()).lexically_normal());
      resolved["lift_error"]["file"] = written["lift_error"]["file"];
    }
    // The dumps compare types too: 3 and 3.0 differ.
    CHECK(written.dump(1) == resolved.dump(1));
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
