// A case: the model parameters plus how to run them. Built from the
// defaults (the thesis's basic data), then a case file, then --set
// overrides, all through the key registry (case_keys.h).
#pragma once

#include <string>
#include <vector>

#include <optional>

#include "reference/inspection_like_error.h"
#include "reference/lift_error.h"
#include "reference/model_kind.h"
#include "reference/parameters.h"
#include "solvers/cvode_method.h"

namespace coscad {

// The closed choices of a case. Their names (the case keys' values) are
// parsed and printed only by the key registry (engine/case_keys.h:
// parse_solver_method, to_string, ...).
enum class SolverMethod { rk4, rk45, dop853, cvode };
enum class LiftErrorMode { none, simulated, inspection, inspection_sampled, inspection_like };
enum class Analysis { dynamic, kinematic };

struct SolverSettings {
  SolverMethod method = SolverMethod::rk4;  // RK4 is the thesis's (section 5.2)
  double step_deg = 0.1;       // RK4 step; section 5.2: 0.1 degree of cam angle
  double output_step_deg = 0.1;  // the output grid every solver reports on
  double rtol = 1e-8;          // rk45, dop853, cvode
  double atol = 1e-12;         // rk45, dop853, cvode; every state (rad, m, rad/s, m/s)
  CvodeMethod cvode_method = CvodeMethod::bdf;
  // rk45's step-size controller: Lund stabilisation beta of the PI form
  // (solvers/rk45_integrator.h); 0.04 is DOPRI5's, 0 the plain I controller
  // of scipy's solve_ivp and MATLAB's ode45.
  double rk45_beta = 0.04;
};

// Manufacturing lift error (thesis 4.5, 5.3): none, simulated, inspection
// (a measured table), or inspection_sampled (a realisation drawn from the
// mean and variance of several measured ones, 4.21-4.22).
struct LiftErrorCase {
  LiftErrorMode mode = LiftErrorMode::none;
  LiftErrorSpec spec;               // basic data of section 5.4
  std::optional<double> smoothing;  // SM; unset: 35 simulated, 0 inspection
  std::string file;                 // inspection CSV
  int column = 1;                   // which error column, mode inspection
  // Motion whose pressure angle shapes the mean size error; "program" is
  // the case's own. The comparison studies fix one so that every motion
  // sees the same realisation, as the thesis does.
  std::string reference_motion = "program";
  // inspection_like (docs/model.md section 9.6): a stationary Gaussian
  // process at 1 degree; the defaults are the estimates from the thesis's
  // Table 6.12 (validation/inspection_estimate.h).
  double amplitude_m = 0.9007e-6;
  double correlation_deg = 1.548;
  ErrorCorrelation correlation = ErrorCorrelation::squared_exponential;
};

// A mode that draws a new error for every lift_error.seed (montecarlo,
// lift-error).
inline bool is_random(LiftErrorMode m) {
  return m == LiftErrorMode::simulated || m == LiftErrorMode::inspection_sampled || m == LiftErrorMode::inspection_like;
}

// The files a case names (the path-valued keys, engine/case_keys.h:
// is_path_key), as given: resolve() reads them (engine/setup.h); the model
// receives their rows, never a path.
struct CaseFiles {
  std::string program_table;                // program.table_file
  // program.table_start_deg: the cam angle of the table's 0 deg (unset: 0),
  // applied as the table is read (engine/lift_table_file.h).
  std::optional<double> program_table_start_deg;
  // program.segment.N.table_file by segment ("": none), kept aligned with
  // model.program.segments by the case walker and apply_segment_value (set
  // it too when replacing the segments by hand).
  std::vector<std::string> segment_tables;
  std::string work_load;                    // follower.work_load_file
};

struct Case {
  CamFollowerParameters model = thesis_basic_parameters();
  int cycles = 3;  // Tables 6.2 onwards report the third cycle
  // model.kind: the full seven-degree-of-freedom model, or a reduced one
  // (docs/model.md section 18).
  ModelKind model_kind = ModelKind::seven_dof;
  // dynamic: the 7-DOF model; kinematic: a perfectly rigid system, the
  // tolerance effects alone (Table 6.5).
  Analysis analysis = Analysis::dynamic;
  LiftErrorCase lift_error;
  SolverSettings solver;
  // Set when a case file, --set or a JSON object gives program segments
  // (the default's D-R-D-R-D are the thesis's, not a table's): a whole-cam
  // table without them finds its own from the fitted lift; with them, an
  // empty list is refused.
  bool program_segments_given = false;
  // program.segments_source: "" (unset), "given" or "found". "found" finds
  // a whole-cam table's segments even when segments are listed, and the
  // listed ones must then be the found ones (the JSON echo of a run with
  // found segments reads back as the same run).
  std::string program_segments_source;
  CaseFiles files;
};

// A whole-cam table whose segments are found in it (none listed, or
// program.segments_source = found), not given.
inline bool finds_program_segments(const Case& c) {
  return c.model.program.motion == "table" && (!c.program_segments_given || c.program_segments_source == "found");
}

// SM in effect for the case's lift-error mode.
double effective_smoothing(const LiftErrorCase& e);

}  // namespace coscad
