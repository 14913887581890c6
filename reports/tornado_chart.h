// Tornado charts of a sensitivity study: DIR/sensitivity.json (the study's
// JSON), reports/tornado_charts.py draws DIR/figures/NAME.png and .svg per
// criterion, and DIR/report.html shows them. Reads the study's JSON; never
// calls the model.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

namespace coscad {

// `study`: the JSON of sensitivity_to_json (engine/sensitivity.h). Throws
// InputError when DIR cannot be created, std::runtime_error with the
// script's log when drawing fails (no python3-matplotlib).
void write_tornado_charts(const std::string& dir, const nlohmann::json& study);
// The same for morris_to_json (engine/morris.h): mu* bars, sigma markers.
void write_morris_charts(const std::string& dir, const nlohmann::json& study);

}  // namespace coscad
