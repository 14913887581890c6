// Local sensitivity of the criteria to the case keys (docs/sensitivity.md):
// for each numeric key x and criterion f, the derivative df/dx by central
// differences and its elasticity e = (x / f) df/dx (per cent of f per per
// cent of x), with an error estimate from two steps (Richardson):
//   D(h) = (f(x + h) - f(x - h)) / 2h,  D = D(h/2) + (D(h/2) - D(h)) / 3,
//   error = |D(h/2) - D(h)| / 3 (the estimated error of D(h/2), a bound
//   for D's on a smooth f).
// h = relative_step |x|, shrunk (halved) until x +- h lies inside the key's
// range. Extrema of the output grid (contact force, cam torque, stress,
// spring margin, speed variation) are differentiated at the nominal run's
// argmax: the perturbed runs are read at the nominal's grid sample, and the
// result says when a perturbed run's own extremum is at another sample.
// The jump onset (engine/jump_speed.h) is a criterion when asked.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/case.h"

namespace coscad {

struct SensitivityOptions {
  std::vector<std::string> keys;      // empty: default_sensitivity_keys(case)
  std::vector<std::string> criteria;  // empty: every numeric criterion of the nominal run
  double relative_step = 1e-3;        // h / |x| of the larger step
  // The jump onset as a criterion: its own (larger) step, since the onset
  // is known only to the bisection's resolution, resolution_relative x onset.
  bool jump_speed = false;
  double jump_relative_step = 1e-2;
  double jump_resolution_relative = 1e-6;
  // false: every run on rk45 at rtol 1e-10, atol 1e-13 (sensitivity_case);
  // true: the case's own solver.
  bool keep_solver = false;
  unsigned threads = 0;  // 0: every core
  std::function<void(std::size_t done, std::size_t total)> progress;  // may be empty
};

// The case as every run of the study is made: its solver replaced by
// rk45 at rtol 1e-10, atol 1e-13 unless keep_solver.
Case sensitivity_case(const Case& c, const SensitivityOptions& o);

// The model's physical numeric keys with a nonzero value in the case:
// speed, lift, cam, camshaft, follower and spring keys (not the warning
// limits cam.pressure_angle_limit_deg and cam.contact_allowable_stress_Pa,
// nor the numerical cap cam.contact_radius_cap_m), and the lift-error
// tolerances when the case has a simulated lift error.
std::vector<std::string> default_sensitivity_keys(const Case& c);

struct CriterionDerivative {
  std::string criterion;
  double value = 0.0;       // nominal f
  double derivative = 0.0;  // D, per unit of the key
  double error = 0.0;       // estimated |error| of D
  double elasticity = 0.0;  // (x / f) D; 0 when f = 0
  double coarse = 0.0;      // D(h)
  double fine = 0.0;        // D(h/2)
  bool fixed_argmax = false;  // an extremum read at the nominal's grid sample
  bool argmax_moved = false;  // some perturbed run has its extremum at another sample
  double argmax_cam_angle_deg = 0.0;  // the nominal's sample (fixed_argmax)
  std::vector<double> moved_to_deg;   // the perturbed runs' own argmax angles where they moved
  // Where the argmax moved: the central difference of the grid extremum
  // itself at h/2 (the runs' own criteria, as a sweep differences them);
  // error is then at least the distance of either step's such difference
  // from derivative.
  double grid_derivative = 0.0;
};

struct KeySensitivity {
  std::string key;
  double value = 0.0;
  double step = 0.0;  // h (the fine step is h / 2)
  double jump_step = 0.0;
  std::vector<CriterionDerivative> criteria;
};

struct SensitivityResult {
  Case case_run;  // sensitivity_case
  std::vector<std::string> criteria;  // in the order of every KeySensitivity's
  std::vector<KeySensitivity> keys;
  std::vector<std::pair<std::string, std::string>> skipped;  // key, why
  std::optional<double> jump_onset_rpm;  // nominal, with jump_speed
  std::size_t simulations = 0;
};

// Throws InputError for an unknown or non-numeric key, a key whose value
// is 0 (the step is relative to it) or whose range leaves no room for a
// step, an unknown criterion, or a bad step.
SensitivityResult local_sensitivity(const Case& c, const SensitivityOptions& o);

nlohmann::json sensitivity_to_json(const SensitivityResult& r);

// One block per criterion, keys sorted by |elasticity|, largest first.
std::string sensitivity_table(const SensitivityResult& r);

// The name of the jump onset criterion ("jump_onset_rpm").
inline constexpr const char* kJumpOnsetCriterion = "jump_onset_rpm";

}  // namespace coscad
