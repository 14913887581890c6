#include "engine/api.h"

#include <nlohmann/json.hpp>

#include "engine/case_file.h"
#include "engine/case_keys.h"
#include "engine/case_tree.h"
#include "engine/json_results.h"
#include "reference/input_error.h"

namespace coscad {
namespace {

// The object as a case tree (case_tree.h), every node placed at `source`
// (an object has no lines): numbers, booleans, texts and arrays of numbers
// are values, objects tables, other arrays lists.
CaseNode to_node(const nlohmann::json& v, const std::string& source) {
  CaseNode n;
  n.where = source;
  if (v.is_boolean()) n.kind = CaseNode::Kind::value, n.value = v.get<bool>();
  else if (v.is_number()) n.kind = CaseNode::Kind::value, n.value = v.get<double>();
  else if (v.is_string()) n.kind = CaseNode::Kind::value, n.value = v.get<std::string>();
  else if (v.is_object()) {
    n.kind = CaseNode::Kind::table;
    for (auto it = v.begin(); it != v.end(); ++it) {
      n.entries.push_back(to_node(*it, source));
      n.entries.back().name = it.key();
    }
  } else if (v.is_array()) {
    std::vector<double> numbers;
    bool all_numbers = true;
    for (const nlohmann::json& e : v) {
      if (e.is_number() && !e.is_boolean()) numbers.push_back(e.get<double>());
      else all_numbers = false;
    }
    if (all_numbers) {
      n.kind = CaseNode::Kind::value, n.value = numbers;
    } else {
      n.kind = CaseNode::Kind::list;
      for (const nlohmann::json& e : v) n.items.push_back(to_node(e, source));
    }
  } else {
    n.what = v.is_null() ? "null" : "a value of another type";
  }
  return n;
}

}  // namespace

void apply_case_json(Case& c, const nlohmann::json& object, const std::string& source) {
  if (!object.is_object()) throw_input_error(source, "an object of case keys", object.dump());
  apply_case_tree(c, to_node(object, source), "");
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
