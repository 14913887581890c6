// The engine as a library for other languages (python/): a case from the
// three inputs a caller gives (a TOML file, an object shaped like the JSON
// `case` echo, --set style assignments), and the case keys as JSON. Every
// input goes through the key registry, so messages are the CLI's.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/case.h"

namespace coscad {

// Applies a JSON object shaped like case_to_json's (nested tables,
// "program": {"segment": [{...}, ...]} replacing the segments) over `c`.
// Throws InputError ("<source>: <key>: expected ..., got ...") for an
// unknown key or table, a wrong type or a value out of range.
void apply_case_json(Case& c, const nlohmann::json& object, const std::string& source);

// The basic data, then the TOML file (when not empty), then the object
// (when not null), then the assignments ("key=value", as --set).
Case case_from_inputs(const std::string& toml_path, const nlohmann::json& object,
                      const std::vector<std::string>& assignments);

// coscad keys as data: [{"name", "expected", "symbol", "default"}], the
// default (the basic data's value) null for segment fields.
nlohmann::json case_keys_json();

}  // namespace coscad
