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
#include "reference/lift_table.h"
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
};

struct SimulationResult {
  Case resolved;
  DerivedProperties derived;
  std::size_t state_size = 0;
  std::vector<SystemSample> cycle;   // the reported cycle, one per grid point
  std::vector<double> states;        // cycle.size() x state_size, row-major
  Criteria criteria;
  SolverStats stats;
  std::size_t events_located = 0;    // over the whole run
  std::vector<SolverEvent> events;   // in the reported cycle
  std::size_t lift_error_knots = 0;  // discrete lift-error points (0: none)
  std::vector<TableFitSummary> table_fits;    // lift tables of the program
  std::vector<std::string> program_warnings;  // CamProgram::warnings()
  double wall_time_s = 0.0;
};

// The lift that drives the model: the ideal program, or with
// manufacturing error the spline of section 4.5.3 (throws InputError for a
// bad inspection file).
struct Excitation {
  std::shared_ptr<const LiftProfile> lift;  // null: the ideal program
  std::optional<double> max_rate_of_deviation_mm_per_deg;
  DiscreteLiftError knots;
};
Excitation build_excitation(const Case& c);

// A solver that fails (a non-finite state, a step-size underflow, a
// SUNDIALS error): the message has the time, cam angle, state and the
// solver's own words.
class SolverFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws InputError for an inconsistent case, SolverFailure for a failed run.
// Tables the case names are read first (lift_table_file.h).
SimulationResult simulate_case(const Case& c);

// RK4's stability on the stiffest mode of the case: h w_max for
// the step and the highest undamped modal frequency (translational modes and
// the torsional one), against RK4's limit on the imaginary axis, 2 sqrt(2).
// Empty text when the step is safe (or the method is not rk4); otherwise a
// warning to show before running.
std::string rk4_stability_warning(const Case& c);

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
};

TheoryResult theory_case(const Case& c);

}  // namespace coscad
