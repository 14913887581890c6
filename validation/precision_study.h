// Double precision against Boost.Multiprecision (cpp_bin_float_50):
//   contact  K_h of (4.8)-(4.11) in double (reference/contact.cc, one
//            logarithm) against the printed two-logarithm form evaluated in
//            50 digits, over base-circle, convex, capped, infinite and concave
//            radii: the largest relative difference;
//   rk4      the same RK4 (solvers/rk4_integrator.h) in double and in 50
//            digits on the free three-mass spring chain (A.3, follower held),
//            2 fundamental periods at 500 steps each: the largest difference
//            relative to the displacement amplitude.
#pragma once

#include <nlohmann/json_fwd.hpp>

namespace coscad {

nlohmann::json precision_study();

}  // namespace coscad
