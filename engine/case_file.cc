#include "engine/case_file.h"

#include <filesystem>
#include <cctype>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "engine/case_keys.h"
#include "engine/case_tree.h"
#include "reference/input_error.h"

namespace coscad {
namespace {

std::string where(const std::string& source, const toml::node& node) {
  const auto& region = node.source();
  return source + ":" + std::to_string(region.begin.line);
}

// The TOML document as a case tree (case_tree.h): scalars and arrays of
// numbers are values, tables are tables, an array of tables is a list.
CaseNode to_node(const toml::node& node, const std::string& source) {
  CaseNode n;
  n.where = where(source, node);
  if (auto v = node.as_floating_point()) n.kind = CaseNode::Kind::value, n.value = v->get();
  else if (auto v = node.as_integer()) n.kind = CaseNode::Kind::value, n.value = static_cast<double>(v->get());
  else if (auto v = node.as_boolean()) n.kind = CaseNode::Kind::value, n.value = v->get();
  else if (auto v = node.as_string()) n.kind = CaseNode::Kind::value, n.value = v->get();
  else if (auto t = node.as_table()) {
    n.kind = CaseNode::Kind::table;
    for (const auto& [k, child] : *t) {
      n.entries.push_back(to_node(child, source));
      n.entries.back().name = std::string(k.str());
    }
  } else if (auto a = node.as_array()) {
    std::vector<double> numbers;
    bool all_numbers = true;
    for (const toml::node& e : *a) {
      if (auto f = e.as_floating_point()) numbers.push_back(f->get());
      else if (auto i = e.as_integer()) numbers.push_back(static_cast<double>(i->get()));
      else all_numbers = false;
    }
    if (all_numbers) {  // an empty array too: an empty list of numbers, or of segments
      n.kind = CaseNode::Kind::value, n.value = numbers;
    } else {
      n.kind = CaseNode::Kind::list;
      for (const toml::node& e : *a) n.items.push_back(to_node(e, source));
    }
  } else {
    n.what = "a table or date";
  }
  return n;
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

void load_case_text(Case& c, const std::string& text, const std::string& source, const std::string& base_dir) {
  check_key_depth(text, source);
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source + ":" + std::to_string(e.source().begin.line) +
                     ": expected valid TOML, got a syntax error: " + std::string(e.description()));
  }
  CaseNode root;
  root.kind = CaseNode::Kind::table;
  root.where = source;
  for (const auto& [k, child] : table) {
    root.entries.push_back(to_node(child, source));
    root.entries.back().name = std::string(k.str());
  }
  apply_case_tree(c, root, base_dir);
}

void load_case_file(Case& c, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_input_error("case file '" + path + "'", "a readable TOML file", "no such readable file");
  std::ostringstream text;
  text << in.rdbuf();
  // A file named in a case file (inspection, lift or work-load table) is
  // found beside that file (case_tree.h).
  load_case_text(c, text.str(), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace coscad
