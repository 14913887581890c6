// Running a case end to end: the model of a resolved setup (engine/setup.h)
// integrated with a solver from solvers/, the reported (last) cam cycle
// kept on the output grid, and the criteria computed. The command line, the
// Python module and the validation suites all go through here.
#pragma once

#include <array>
#include <vector>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "engine/case.h"
#include "engine/flights.h"
#include "engine/setup.h"
#include "reference/lift_table.h"
#include "reference/cam_geometry.h"
#include "reference/criteria.h"
#include "reference/theoretical_characteristics.h"
#include "solvers/ode_system.h"

namespace coscad {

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
  SolverFailure(const std::string& message, double time_s, double cam_angle_deg, std::vector<double> state)
      : std::runtime_error(message), time_s(time_s), cam_angle_deg(cam_angle_deg), state(std::move(state)) {}
  // Where the run stopped, when the failure knows it: the time (s) and the
  // nominal cam angle (deg) of the non-finite state, or of the last good
  // state when the solver failed inside a step; the last good state (SI,
  // the state vector's order; empty when none was recorded).
  std::optional<double> time_s;
  std::optional<double> cam_angle_deg;
  std::vector<double> state;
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
  std::shared_ptr<const CamProgram> program;  // the ideal program (segments given or found)
  DerivedProperties derived;
  TheoreticalMaxima maxima;
  NaturalFrequencies frequencies;
  std::vector<double> modal_frequencies;             // translational, ascending
  std::array<double, 3> spring_modes;                // chain alone, eigensolver
  std::array<double, 3> spring_modes_closed_form;    // A.12
  std::vector<TableFitSummary> table_fits;
  std::vector<std::string> program_warnings;
  CamGeometryCheck geometry;  // its warnings also carry the allowable-stress one (contact_stress_warning)
  std::vector<SegmentExtrema> segments;  // SVAJ per segment of the ideal program
  RigidFollowerMargins rigid;            // the rigid follower's contact stress and spring margin
};

TheoryResult theory(const Setup& s);
TheoryResult theory_case(const Case& c);  // theory(resolve(c))

// The warning for a contact stress over cam.contact_allowable_stress_Pa
// (docs/model.md section 12.2), naming the stress, its cam angle and the
// allowable; empty text without an allowable or below it. `whose` says
// which stress it is ("contact stress", "rigid-follower contact stress").
std::string contact_stress_warning(const Case& c, const std::optional<AtAngle>& stress, const std::string& whose);

}  // namespace coscad
