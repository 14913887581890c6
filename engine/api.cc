#include "engine/api.h"

#include <nlohmann/json.hpp>

#include "engine/case_file.h"
#include "engine/case_keys.h"
#include "engine/json_results.h"
#include "reference/input_error.h"

namespace coscad {
namespace {

CaseValue to_value(const nlohmann::json& v, const std::string& at) {
  if (v.is_boolean()) return v.get<bool>();
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {
    std::vector<double> values;
    for (const nlohmann::json& e : v) {
      if (!e.is_number() || e.is_boolean()) {
        throw_input_error(at, "an array of numbers", "an array with a non-numeric element");
      }
      values.push_back(e.get<double>());
    }
    return values;
  }
  throw_input_error(at, "a number, boolean, text or array of numbers", v.is_null() ? "null" : "an object");
}

void apply_segments(Case& c, const nlohmann::json& array, const std::string& source) {
  if (!array.is_array()) throw_input_error(source + ": program.segment", "a list of segment objects", array.dump());
  c.model.program.segments.clear();
  std::size_t index = 0;
  for (const nlohmann::json& seg : array) {
    const std::string at = source + ": program.segment[" + std::to_string(index + 1) + "]";
    if (!seg.is_object()) throw_input_error(at, "a segment object", seg.dump());
    for (auto it = seg.begin(); it != seg.end(); ++it) {
      apply_segment_value(c, index, it.key(), to_value(*it, source + ": program.segment." + it.key()), source);
    }
    if (index == c.model.program.segments.size()) throw_input_error(at, "kind and end_deg", "an empty object");
    ++index;
  }
}

void apply_object(Case& c, const nlohmann::json& object, const std::string& prefix, const std::string& source) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    const std::string key = prefix + it.key();
    if (key == "program.segment") {
      apply_segments(c, *it, source);
    } else if (it->is_object()) {
      if (!is_case_table(key)) {
        throw_input_error(source + ": " + key,
                          "a known table: cam, camshaft, follower, spring, program, lift_error, solver",
                          "an unknown table");
      }
      apply_object(c, *it, key + ".", source);
    } else {
      apply_case_value(c, key, to_value(*it, source + ": " + key), source);
    }
  }
}

}  // namespace

void apply_case_json(Case& c, const nlohmann::json& object, const std::string& source) {
  if (!object.is_object()) throw_input_error(source, "an object of case keys", object.dump());
  apply_object(c, object, "", source);
}

Case case_from_inputs(const std::string& toml_path, const nlohmann::json& object,
                      const std::vector<std::string>& assignments) {
  Case c;
  if (!toml_path.empty()) load_case_file(c, toml_path);
  if (!object.is_null()) apply_case_json(c, object, "case");
  for (const std::string& a : assignments) apply_assignment(c, a);
  return c;
}

nlohmann::json case_keys_json() {
  const nlohmann::json defaults = case_to_json(Case{});
  nlohmann::json keys = nlohmann::json::array();
  for (const CaseKeyInfo& k : case_key_info()) {
    const nlohmann::json* d = json_at(defaults, k.key);
    keys.push_back({{"name", k.key}, {"expected", k.description}, {"symbol", k.symbol},
                    {"default", d ? *d : nlohmann::json()}});
  }
  for (const CaseKeyInfo& k : segment_key_info()) {
    keys.push_back({{"name", k.key}, {"expected", k.description}, {"symbol", k.symbol}, {"default", nullptr}});
  }
  return keys;
}

}  // namespace coscad
