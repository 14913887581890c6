// JSON views of cases and results: the public names of `coscad theory` and
// `coscad simulate` (README), shared by the command line and the validation
// suites so a check names a quantity exactly as a user scripts it.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "engine/run.h"

namespace coscad {

// The case as a case file (JSON) that runs as it is. With `used` (the
// program a run built from it), program.segment lists the segments the run
// used and program.segments_source says whether they were given or found
// in a whole-cam table; without it, found segments are not listed and
// program.segments_source is written only when the case sets it.
nlohmann::json case_to_json(const Case& c, const CamProgram* used = nullptr);
nlohmann::json criteria_to_json(const Criteria& c);
// include_timing = false leaves out solver.wall_time_s, the one value that
// is not a function of the inputs (for byte-for-byte comparisons).
nlohmann::json simulation_to_json(const SimulationResult& r, bool include_timing = true);
nlohmann::json theory_to_json(const TheoryResult& r);

// The value at a dotted name ("criteria.contact_force_N.rise_min"); a numeric
// part indexes an array ("spring_modes_rad_per_s.0"). Null when absent.
const nlohmann::json* json_at(const nlohmann::json& j, const std::string& dotted);

}  // namespace coscad
