// The coscad C++ API: `#include <coscad/coscad.h>` and link coscad::engine
// (docs/api.md is the guide; `cmake --build build --target doc` renders the
// reference of these headers).
//
// The public headers, the API, are the ones this header includes:
//
// - cases: engine/case.h (Case and its settings), engine/case_keys.h (keys
//   by name, `--set` assignments, check_case, the closed choices by name),
//   engine/case_file.h (TOML case files), engine/api.h (a case from a file,
//   a JSON object and assignments; the keys as data);
// - running: engine/setup.h (resolve: a checked case made runnable once),
//   engine/run.h (simulate, theory, SimulationResult, TheoryResult);
// - studies: engine/montecarlo.h, engine/sweep.h, engine/jump_speed.h;
// - results: engine/json_results.h (the CLI's JSON names), engine/flights.h,
//   engine/trace_csv.h (the trace as columns or CSV), engine/resources.h
//   (version, data folder);
// - errors: reference/input_error.h (InputError), reference/cam_geometry.h
//   (UndercutError), SolverFailure in engine/run.h.
//
// The types these take and return come from the model's headers, which they
// include: reference/parameters.h (CamFollowerParameters, the case's
// model), reference/cam_program.h (SegmentSpec, SegmentKind, CamProgram),
// reference/lift_error.h (LiftErrorSpec), reference/criteria.h (Criteria),
// reference/cam_follower_system.h (SystemSample, DerivedProperties),
// reference/theoretical_characteristics.h and solvers/ode_system.h
// (SolverStats). Their fields are part of the API as data; their functions
// and every other header of reference/, solvers/, validation/, reports/
// and engine/ (the model's equations, the integrators, the parallel loop,
// the readers of CSV files) are internals that may change between minor
// versions.
//
// Nothing heavy comes in: no Eigen, no SUNDIALS, no toml++, and of
// nlohmann/json only its forward declarations (<nlohmann/json_fwd.hpp>).
// The functions that return JSON (run_montecarlo, run_sweep, the *_to_json
// views) need <nlohmann/json.hpp> in the file that reads the result.
#pragma once

#include "engine/api.h"
#include "engine/case.h"
#include "engine/case_file.h"
#include "engine/case_keys.h"
#include "engine/flights.h"
#include "engine/json_results.h"
#include "engine/jump_speed.h"
#include "engine/montecarlo.h"
#include "engine/resources.h"
#include "engine/run.h"
#include "engine/setup.h"
#include "engine/sweep.h"
#include "engine/trace_csv.h"
#include "reference/cam_geometry.h"
#include "reference/input_error.h"
