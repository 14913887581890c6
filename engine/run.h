// Running a case end to end: build the model from reference/, integrate it
// with a solver from solvers/, keep the reported (last) cam cycle on the
// output grid, and compute the criteria. The command line and the
// validation suites both go through here.
#pragma once

#include <array>
#include <vector>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "engine/case.h"
#include "engine/setup.h"
#include "reference/lift_table.h"
#include "reference/cam_geometry.h"
#include "reference/criteria.h"
#include "reference/theoretical_characteristics.h"
#include "solvers/ode_system.h"

namespace coscad {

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

struct SimulationResult {
  Case resolved;
  // The ideal program the run used: its segments (given, or found in a
  // whole-cam table) are the ones the results name.
  std::shared_ptr<const CamProgram> program;
  DerivedProperties derived;
  std::size_t state_size = 0;
  std::vector<SystemSample> cycle;   // the reported cycle, one per grid point
  std::vector<double> states;        // cycle.size() x state_size, row-major
  Criteria criteria;
  SolverStats stats;
  std::size_t events_located = 0;    // over the whole run
  std::vector<SolverEvent> events;   // in the reported cycle
  std::vector<Flight> flights;       // in the reported cycle, by lift-off
  std::size_t lift_error_knots = 0;  // discrete lift-error points (0: none)
  std::vector<TableFitSummary> table_fits;    // lift tables of the program
  std::vector<std::string> program_warnings;  // CamProgram::warnings()
  double wall_time_s = 0.0;
  std::vector<std::string> warnings;  // pressure angles over cam.pressure_angle_limit_deg
};

// A solver that fails (a non-finite state, a step-size underflow, a
// SUNDIALS error): the message has the time, cam angle, state and the
// solver's own words.
class SolverFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The dynamics of a resolved setup (engine/setup.h). Throws UndercutError
// for a cam that cannot be cut, SolverFailure for a failed run.
SimulationResult simulate(const Setup& s);
// simulate(resolve(c)): throws InputError for a bad case as well.
SimulationResult simulate_case(const Case& c);

// RK4's stability on the stiffest mode of the case: h w_max for
// the step and the highest undamped modal frequency (translational modes and
// the torsional one), against RK4's limit on the imaginary axis, 2 sqrt(2).
// Empty text when the step is safe (or the method is not rk4); otherwise a
// warning to show before running.
std::string rk4_stability_warning(const Setup& s);

struct TheoryResult {
  Case resolved;
  DerivedProperties derived;
  TheoreticalMaxima maxima;
  NaturalFrequencies frequencies;
  std::vector<double> modal_frequencies;             // translational, ascending
  std::array<double, 3> spring_modes;                // chain alone, eigensolver
  std::array<double, 3> spring_modes_closed_form;    // A.12
  std::vector<TableFitSummary> table_fits;
  std::vector<std::string> program_warnings;
  CamGeometryCheck geometry;
};

TheoryResult theory(const Setup& s);
TheoryResult theory_case(const Case& c);  // theory(resolve(c))

}  // namespace coscad
