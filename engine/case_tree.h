// A case as a tree of tables, whatever its syntax: a TOML case file
// (case_file.cc) and a JSON object or Python dict (api.cc) are each turned
// into a CaseNode, and one walker applies the tree through the key registry
// (case_keys.h), so both accept and refuse exactly the same cases with the
// same messages. Path-valued keys (lift and work-load tables, inspection
// data) resolve against the tree's base folder: the case file's folder for
// a file, the working directory for an object (and for --set).
#pragma once

#include <string>
#include <vector>

#include "engine/case.h"
#include "engine/case_keys.h"

namespace coscad {

struct CaseNode {
  enum class Kind { value, table, list, other };
  Kind kind = Kind::other;
  std::string where;  // where it was written: "case.toml:12", or "case"
  CaseValue value;    // Kind::value
  std::string name;               // its key in the table that holds it
  std::vector<CaseNode> entries;  // Kind::table, in document order
  std::vector<CaseNode> items;                            // Kind::list
  std::string what;  // Kind::other: what it is, for the message ("a date", "null")
};

// Applies `root` (a table) over `c`. Relative paths are taken from
// `base_dir` (empty: the working directory). Throws InputError
// ("<where>: <key>: expected ..., got ...").
void apply_case_tree(Case& c, const CaseNode& root, const std::string& base_dir);

}  // namespace coscad
