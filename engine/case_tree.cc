#include "engine/case_tree.h"

#include <filesystem>

#include "reference/input_error.h"

namespace coscad {
namespace {

const char* const kKnownTables = "a known table: cam, camshaft, follower, spring, program, lift_error, solver";

// A relative path written in a case file names a file beside it.
CaseValue located(const CaseValue& v, const std::string& base_dir) {
  const auto* text = std::get_if<std::string>(&v);
  if (!text || text->empty() || base_dir.empty() || !std::filesystem::path(*text).is_relative()) return v;
  return (std::filesystem::path(base_dir) / *text).lexically_normal().string();
}

CaseValue scalar(const CaseNode& node, const std::string& key) {
  if (node.kind == CaseNode::Kind::value) return node.value;
  if (node.kind == CaseNode::Kind::list) {
    // A list of numbers arrives as a value; a list here holds something else.
    throw_input_error(node.where + ": " + key, "an array of numbers", "an array with a non-numeric element");
  }
  throw_input_error(node.where + ": " + key, "a number, boolean, text or array of numbers", node.what);
}

void apply_segments(Case& c, const CaseNode& list, const std::string& base_dir) {
  const auto* numbers = std::get_if<std::vector<double>>(&list.value);
  const bool empty = list.kind == CaseNode::Kind::value && numbers && numbers->empty();  // segment = []
  if (list.kind != CaseNode::Kind::list && !empty) {
    throw_input_error(list.where + ": program.segment", "[[program.segment]] tables",
                      "a single value");
  }
  c.model.program.segments.clear();
  c.files.segment_tables.clear();
  c.program_segments_given = true;
  for (std::size_t index = 0; index < list.items.size(); ++index) {
    const CaseNode& element = list.items[index];
    const std::string at = element.where + ": program.segment[" + std::to_string(index + 1) + "]";
    if (element.kind != CaseNode::Kind::table) throw_input_error(at, "[[program.segment]] tables", "a non-table element");
    if (element.entries.empty()) throw_input_error(at, "kind and end_deg", "an empty table");
    for (const CaseNode& value : element.entries) {
      const std::string& field = value.name;
      CaseValue v = scalar(value, "program.segment." + field);
      if (is_path_key("program.segment." + field)) v = located(v, base_dir);
      apply_segment_value(c, index, field, v, value.where);
    }
  }
}

void apply_table(Case& c, const CaseNode& table, const std::string& prefix, const std::string& base_dir) {
  for (const CaseNode& node : table.entries) {
    const std::string key = prefix + node.name;
    if (key == "program.segment") {
      apply_segments(c, node, base_dir);
      continue;
    }
    if (node.kind == CaseNode::Kind::table) {
      // Only the known sections hold keys: an unknown (or misspelt) table is
      // reported at once, empty or not, and never walked into.
      if (!is_case_table(key)) throw_input_error(node.where + ": [" + key + "]", kKnownTables, "an unknown table");
      apply_table(c, node, key + ".", base_dir);
      continue;
    }
    CaseValue v = scalar(node, key);
    if (is_path_key(key)) v = located(v, base_dir);
    apply_case_value(c, key, v, node.where);
  }
}

}  // namespace

void apply_case_tree(Case& c, const CaseNode& root, const std::string& base_dir) {
  if (root.kind != CaseNode::Kind::table) throw_input_error(root.where, "an object of case keys", root.what);
  apply_table(c, root, "", base_dir);
}

}  // namespace coscad
