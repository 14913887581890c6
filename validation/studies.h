// Numerical studies behind the "solvers" and "analytic" suites,
// each a function of a case returning JSON, so a check spec names its
// quantities like any other result (data/validation/*.toml) and
// `coscad study NAME` prints them.
//
//   solvers      the case by RK4 at 0.025 deg, RK45, CVODE and DOP853 at
//                rtol 1e-8: {"rk4": simulate JSON, "rk45": ..., "cvode": ...,
//                "dop853": ..., "trace": {"dop853_vs_rk45_relative",
//                "dop853_vs_cvode_relative"}}, the largest contact-force
//                difference over the reported cycle relative to the largest
//                force
//   convergence  RK4 step halving 0.2, 0.1, 0.05, 0.025 deg on the case
//                (follower acceleration over the reported cycle on a common
//                0.2 deg grid; max-norm differences of successive steps) and
//                the observed orders; RK45 and CVODE error against tolerance
//                (rtol 1e-5..1e-9 against RK45 at rtol 1e-12) with the
//                log-log slope
//   step_table   for the seven thesis motions, RK4 at 0.2, 0.1, 0.05 deg
//                against 0.025 deg: the largest relative change of the
//                contact forces, torques and RMS deviation
//   ringing      frequency of the residual vibration on the upper dwell of
//                the case, by zero crossings: follower acceleration and cam
//                speed, beside the modal and torsional closed forms
//   surge_pairs  the case's realisations with spring.surge true and false:
//                percentiles of the paired differences of the contact forces
//                and cam torques ("difference.contact_force_N.rise_max", ...)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/case.h"
#include "engine/montecarlo.h"

namespace coscad {

// Least-squares slope of log(y) against log(x) (error against step or tolerance).
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y);

nlohmann::json solvers_study(const Case& c);
nlohmann::json convergence_study(const Case& c);
nlohmann::json step_table_study(const Case& c);
nlohmann::json ringing_study(const Case& c);

// By name; throws InputError for an unknown one. `samples` is the number of
// realisations for studies that take them (ratings with lift error; the
// shifted tables per law of table_rounding), `seed` the seed of those that
// draw their own (table_rounding).
nlohmann::json run_study(const std::string& name, const Case& c, std::size_t samples = 100,
                         std::uint64_t seed = 1);

// Monte Carlo realisations, memoised for the life of the process by the
// resolved case, the count and the seed: the validation suites ask for the
// same realisations from several tables (Tables 6.6-6.8 share theirs).
const std::vector<CriteriaSample>& memoised_montecarlo(const Case& c, std::size_t samples, std::uint64_t seed);

}  // namespace coscad
