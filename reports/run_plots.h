// The figures of one simulate run (coscad plot, simulate --plot): the trace
// goes to DIR/traces/run.csv, the figure list to DIR/traces/index.json,
// reports/make_figures.py draws DIR/figures/NAME.png and .svg, and
// DIR/report.html shows them. Reads the run's JSON and trace; never calls
// the model.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace coscad {

// `run`: the JSON of coscad simulate (its case, solver.reported_cycle and
// flights); `csv_text`: its trace CSV. Flights are marked at their drive
// angles, the trace's cam_angle_deg axis. Throws InputError when DIR cannot
// be created, std::runtime_error when the script fails.
void write_run_plots(const std::string& dir, const std::string& csv_text, const nlohmann::json& run);

}  // namespace coscad
