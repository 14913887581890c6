// Jump onset: the lowest cam speed at which the follower loses
// contact in the reported cycle, on any segment (first_contact_loss,
// engine/flights.h; docs/model.md section 12, "The run jumps"), by
// bracketing and bisection on speed_rpm.
// From the case's speed the bracket grows by 10 % per try (down if that
// speed already jumps, up otherwise), then bisection narrows it to the
// resolution; the onset is the slowest speed found to jump. Assumes the
// jump region above the onset is connected (the thesis's Tables 6.20-6.21
// show contact force falling steadily with speed).
#pragma once

#include <functional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "engine/case.h"

namespace coscad {

struct JumpOnset {
  bool found = false;
  double onset_rpm = 0.0;           // slowest speed seen to jump
  double no_jump_rpm = 0.0;         // fastest speed seen not to jump, just below
  std::size_t segment = 0;          // segment of the first lift-off at the onset (0-based)
  std::string segment_kind;         // rise, return or dwell, of the run's program
  double lift_off_deg = 0.0;        // its cam angle
  std::size_t simulations = 0;
};

// Throws InputError for resolution_rpm <= 0 or an inconsistent case.
// `progress` (may be empty) is called after each run with the runs done and
// the runs known to be needed: done + 1 while the bracket grows, done plus
// the bisections left once it is found, done at the end.
JumpOnset find_jump_onset(const Case& c, double resolution_rpm = 1.0,
                          const std::function<void(std::size_t done, std::size_t total)>& progress = {});

nlohmann::json jump_onset_to_json(const JumpOnset& j);

}  // namespace coscad
