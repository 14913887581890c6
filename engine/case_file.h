// Case files (TOML). Keys are the registry's (case_keys.h), grouped in
// tables: `speed_rpm = 1900`, `[follower] mass_kg = 0.34`, and
// `[[program.segment]]` tables with kind, end_deg, motion, lift_m. A file
// that lists segments replaces the default program's segments.
#pragma once

#include <string>

#include "engine/case.h"

namespace coscad {

// Reads `path` over the defaults in `c`; throws InputError naming the file,
// the line and the key for a missing file, bad TOML, an unknown key, a wrong
// type or a value out of range.
void load_case_file(Case& c, const std::string& path);

// The same from text already in memory (`source` names it in messages;
// relative paths in it are taken from `base_dir`, empty: the working
// directory).
void load_case_text(Case& c, const std::string& text, const std::string& source,
                    const std::string& base_dir = "");

}  // namespace coscad
