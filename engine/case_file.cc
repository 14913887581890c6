#include "engine/case_file.h"

#include <filesystem>
#include <cctype>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "engine/case_keys.h"
#include "reference/input_error.h"

namespace coscad {
namespace {

std::string where(const std::string& source, const toml::node& node) {
  const auto& region = node.source();
  return source + ":" + std::to_string(region.begin.line);
}

// Converts a scalar or an array of numbers; anything else is reported as a
// type the registry will reject.
CaseValue to_value(const toml::node& node, const std::string& at, const std::string& key) {
  if (auto v = node.as_floating_point()) return v->get();
  if (auto v = node.as_integer()) return static_cast<double>(v->get());
  if (auto v = node.as_boolean()) return v->get();
  if (auto v = node.as_string()) return v->get();
  if (auto a = node.as_array()) {
    std::vector<double> values;
    for (const toml::node& e : *a) {
      if (auto f = e.as_floating_point()) values.push_back(f->get());
      else if (auto i = e.as_integer()) values.push_back(static_cast<double>(i->get()));
      else throw_input_error(at + ": " + key, "an array of numbers", "an array with a non-numeric element");
    }
    return values;
  }
  throw_input_error(at + ": " + key, "a number, boolean, text or array of numbers", "a table or date");
}

void apply_segments(Case& c, const toml::array& array, const std::string& source) {
  c.model.program.segments.clear();
  c.model.program.segments_given = true;
  std::size_t index = 0;
  for (const toml::node& element : array) {
    const std::string at = where(source, element);
    const toml::table* t = element.as_table();
    if (!t) throw_input_error(at + ": program.segment", "[[program.segment]] tables", "a non-table element");
    for (const auto& [field, value] : *t) {
      const std::string name(field.str());
      const std::string field_at = where(source, value);
      apply_segment_value(c, index, name, to_value(value, field_at, "program.segment." + name), field_at);
    }
    if (index == c.model.program.segments.size()) {
      throw_input_error(at + ": program.segment[" + std::to_string(index + 1) + "]",
                        "kind and end_deg", "an empty table");
    }
    ++index;
  }
}

void apply_table(Case& c, const toml::table& table, const std::string& prefix,
                 const std::string& source) {
  for (const auto& [k, node] : table) {
    const std::string key = prefix + std::string(k.str());
    const std::string at = where(source, node);
    if (key == "program.segment") {
      if (const toml::array* a = node.as_array()) {
        apply_segments(c, *a, source);
        continue;
      }
      throw_input_error(at + ": program.segment", "[[program.segment]] tables", "a single value");
    }
    if (const toml::table* sub = node.as_table()) {
      // Only the known sections hold keys: an unknown (or misspelt) table is
      // reported at once, empty or not, and never recursed into.
      if (!is_case_table(key)) {
        throw_input_error(at + ": [" + key + "]",
                          "a known table: cam, camshaft, follower, spring, program, lift_error, solver",
                          "an unknown table");
      }
      apply_table(c, *sub, key + ".", source);
      continue;
    }
    apply_case_value(c, key, to_value(node, at, key), at);
  }
}

}  // namespace

// Case keys nest at most three names deep; toml++ 3.3.0 parses dotted keys
// recursively, so a key of thousands of names would overflow its stack
// (fuzz/regressions). Refuse long chains of names before parsing.
void check_key_depth(const std::string& text, const std::string& source) {
  constexpr int kMaxNames = 32;
  int chain = 0, line = 1;
  std::size_t i = 0;
  auto is_bare = [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'; };
  while (i < text.size()) {
    const char ch = text[i];
    if (ch == '\n') ++line;
    if (is_bare(ch) || ch == '"' || ch == '\'') {  // a name: bare or quoted
      if (ch == '"' || ch == '\'') {
        const std::size_t end = text.find(ch, i + 1);
        i = end == std::string::npos ? text.size() : end + 1;
      } else {
        while (i < text.size() && is_bare(text[i])) ++i;
      }
      std::size_t j = i;
      while (j < text.size() && (text[j] == ' ' || text[j] == '\t')) ++j;
      if (j < text.size() && text[j] == '.') {
        if (++chain > kMaxNames) {
          throw_input_error(source + ":" + std::to_string(line), "keys of at most " + std::to_string(kMaxNames) +
                                                                    " dotted names",
                            "a longer chain of names");
        }
        i = j + 1;
        while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
        continue;
      }
      chain = 0;
      continue;
    }
    chain = 0;
    ++i;
  }
}

void load_case_text(Case& c, const std::string& text, const std::string& source) {
  check_key_depth(text, source);
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source + ":" + std::to_string(e.source().begin.line) +
                     ": expected valid TOML, got a syntax error: " + std::string(e.description()));
  }
  apply_table(c, table, "", source);
}

void load_case_file(Case& c, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_input_error("case file '" + path + "'", "a readable TOML file", "no such readable file");
  std::ostringstream text;
  text << in.rdbuf();
  const Case before = c;
  load_case_text(c, text.str(), path);
  // A file named in a case file (inspection, lift or work-load table) is
  // found beside that file.
  const auto beside = [&](std::string& file, const std::string& file_before) {
    if (file != file_before && !file.empty() && std::filesystem::path(file).is_relative()) {
      file = (std::filesystem::path(path).parent_path() / file).lexically_normal().string();
    }
  };
  beside(c.lift_error.file, before.lift_error.file);
  beside(c.model.program.table_file, before.model.program.table_file);
  beside(c.model.follower.work_load_file, before.model.follower.work_load_file);
  for (std::size_t i = 0; i < c.model.program.segments.size(); ++i) {
    const auto& old = before.model.program.segments;
    beside(c.model.program.segments[i].table_file, i < old.size() ? old[i].table_file : std::string());
  }
}

}  // namespace coscad
