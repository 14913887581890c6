// Reading the spec files: the text elements of a TOML array (the `set = [...]` lists of check specs
// and of the report's figure list); other elements are skipped. Included
// only by the readers of those files, which already use toml++.
#pragma once

#include <string>
#include <vector>

#include <toml++/toml.h>

#include "reference/input_error.h"

namespace coscad {

// A spec file parsed, or InputError naming the file and line of a syntax error.
inline toml::table parse_spec_file(const std::string& file) {
  try {
    return toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw InputError(file + ":" + std::to_string(e.source().begin.line) +
                     ": expected valid TOML, got a syntax error: " + std::string(e.description()));
  }
}

// The text value of a key, or InputError naming the file and key.
inline std::string required_text(const toml::table& t, const char* key, const std::string& file) {
  if (auto v = t[key].value<std::string>()) return *v;
  throw_input_error(file + ": " + key, "a text value", "nothing");
}

inline std::vector<std::string> toml_strings(const toml::node_view<const toml::node> node) {
  std::vector<std::string> out;
  if (const toml::array* a = node.as_array()) {
    for (const toml::node& e : *a) {
      if (auto s = e.value<std::string>()) out.push_back(*s);
    }
  }
  return out;
}

}  // namespace coscad
