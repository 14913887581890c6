// Running reports/make_figures.py (the report's drawing code) on a folder
// that holds traces/index.json: it writes DIR/figures/NAME.png and .svg.
// Its output goes to DIR/traces/make_figures.log.
#pragma once

#include <optional>
#include <string>

namespace coscad {

// nullopt when the script succeeded; else the text of its log (why: no
// python3, no matplotlib, a bad trace).
std::optional<std::string> run_make_figures(const std::string& script, const std::string& dir);

}  // namespace coscad
