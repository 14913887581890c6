// The follower's flights in the reported cycle, from the located lift-off
// and re-contact events (coscad simulate: the `flights` array and one text
// line per flight). Defined in docs/model.md section 11.4.
#pragma once

#include <optional>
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

// Where the follower first loses contact in the reported cycle.
struct ContactLoss {
  std::size_t segment = 0;     // index into the run's program (CamProgram of r.resolved)
  double cam_angle_deg = 0.0;  // theta_c wrapped to [0, 360)
  bool located = false;        // a located lift-off event, not a grid sample
};

// The one definition of "the run jumps" (docs/model.md section 12, "The run
// jumps"; coscad jump-speed decides by it): the contact is lost anywhere in
// the reported cycle, on any segment, dwell included: a lift-off or
// re-contact event lies in the cycle, or a sample of the output grid has
// F_v <= 0. Empty when the run keeps contact. The place reported is the
// earliest located lift-off; without one (a cycle that starts in a flight
// that lifted off before it, a run without event location) the first
// sample with F_v <= 0, else the cycle's first sample (a re-contact ends a
// flight that was under way when the cycle began).
std::optional<ContactLoss> first_contact_loss(const SimulationResult& r);

}  // namespace coscad
