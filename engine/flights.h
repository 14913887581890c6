// The follower's flights in the reported cycle, from the located lift-off
// and re-contact events (coscad simulate: the `flights` array and one text
// line per flight). Defined in docs/model.md section 11.4.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace coscad {

struct SimulationResult;  // engine/run.h

// A located event (docs/model.md section 11.2): lift-off (the contact expression g0 falls
// through zero), re-contact (it rises through zero), or a reversal of the
// follower velocity (Coulomb friction changes sign). RK45 and CVODE locate
// them on their dense output; RK4 by linear interpolation of g between its
// steps (grid resolution).
struct SolverEvent {
  std::string kind;  // lift_off, recontact, friction_reversal
  double time_s;
  double cam_angle_deg;  // theta_c wrapped to [0, 360)
  std::size_t segment;   // index into the program
  double drive_angle_deg = 0.0;  // w t wrapped to [0, 360)
  // d(s + y1 - y2)/dt at the event [m/s]: the rate at which the roller
  // and the cam close on each other (positive approaching).
  double closing_velocity_m_per_s = 0.0;
};

// A flight of the follower: from a lift-off to the next re-contact, in the
// reported cycle, which is taken as periodic: a flight that lifts off late
// in the cycle and lands early in it lands in the next cycle (`wraps`).
// Angles are the cam's own angle theta_c and the drive angle w t, both in
// [0, 360). Found by find_flights (engine/flights.h).
struct Flight {
  double lift_off_time_s;
  double lift_off_cam_angle_deg;
  double lift_off_drive_angle_deg;
  std::size_t lift_off_segment;
  bool landed = false;  // false: no re-contact in the reported cycle
  double recontact_time_s = 0.0;  // past the cycle's end when it wraps
  double recontact_cam_angle_deg = 0.0;
  double recontact_drive_angle_deg = 0.0;
  std::size_t recontact_segment = 0;
  bool wraps = false;
  double duration_s = 0.0;
  double duration_deg = 0.0;  // of drive angle, w times the duration
  // The largest gap between roller and cam over the output grid points in
  // the flight, (y2 - s - y1) - F_p / (K_h cos^2 phi) (zero when no grid
  // point falls inside), and the cam angle where it occurs.
  double separation_max_m = 0.0;
  double separation_max_cam_angle_deg = 0.0;
  double recontact_velocity_m_per_s = 0.0;  // closing velocity at re-contact
  // The largest contact force F_c on the output grid within the landing:
  // from re-contact over kLandingWindowDeg of drive angle, cut short by the
  // next lift-off.
  double landing_force_max_N = 0.0;
  double landing_force_max_cam_angle_deg = 0.0;
};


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
  std::size_t segment = 0;     // index into the run's program (SimulationResult::program)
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
