// The follower's flights in the reported cycle, from the located lift-off
// and re-contact events (coscad simulate: the `flights` array and one text
// line per flight). Defined in docs/model.md section 11.4.
#pragma once

#include <vector>

#include "engine/run.h"

namespace coscad {

// The landing window after a re-contact [deg of drive angle]: it covers the
// impact and its first rebound (the follower mode's period is about 6 deg at
// 2200 rpm), and stays short of the rise of the stroke's own force that
// follows.
inline constexpr double kLandingWindowDeg = 10.0;

// Pairs each lift-off with the next re-contact in time. The reported cycle
// is taken as periodic: a re-contact before the cycle's first lift-off ends
// the flight that lifts off last, one cycle later (Flight::wraps).
std::vector<Flight> find_flights(const SimulationResult& r);

}  // namespace coscad
