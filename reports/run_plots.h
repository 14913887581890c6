// The figures of one simulate run (coscad plot, simulate --plot): the trace
// goes to DIR/traces/run.csv, the figure list to DIR/traces/index.json,
// reports/make_figures.py draws DIR/figures/NAME.png and .svg, and
// DIR/report.html shows them. Reads the run's JSON and trace; never calls
// the model.
//
// The figures: the program's lift, velocity, acceleration and jerk (svaj),
// follower and theoretical acceleration, contact force (its axis from 0)
// and pressure angle, contact stress, spring force against the force
// required and their margin, cam torque and speed, and the lift error. A
// figure whose trace columns are absent (a trace of an older coscad) and the
// lift error of a run without one are not drawn: report.html says why in
// their place. Titles name the program as it is: its law, "table FILE" for
// a whole-cam table, "mixed: LAW, LAW" when the rises and returns differ.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

namespace coscad {

// `run`: the JSON of coscad simulate (its case, solver.reported_cycle,
// flights, lift_error.mode and lift_tables[i].breaks_deg); `csv_text`: its
// trace CSV; `source`: the name of the JSON in messages. Flights are marked
// at their drive angles, the trace's cam_angle_deg axis. Throws InputError
// naming `source` and the key when the JSON lacks what the figures need, or
// when DIR cannot be created (before anything is written),
// std::runtime_error when the script fails.
void write_run_plots(const std::string& dir, const std::string& csv_text, const nlohmann::json& run,
                     const std::string& source = "the run's JSON");

}  // namespace coscad
