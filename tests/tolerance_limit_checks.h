// The checks every adaptive solver's ToleranceLimits (solvers/tolerance_limits.h)
// must pass: at each limit the constructor accepts, one double past it (and
// NaN) it refuses, and the data's own accepts_*() agree. One definition for
// test_rk45, test_dop853 and test_cvode.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "solvers/tolerance_limits.h"

namespace coscad::testing {

template <class Integrator, class Options>
void check_tolerance_limits(const std::string& name) {
  constexpr ToleranceLimits limits = Options::kLimits;
  auto build = [](double rtol, double atol) {
    Options o;
    o.rtol = rtol;
    o.atol = atol;
    return Integrator(o);
  };
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double atol = 1e-9;  // well inside both limits
  const double rtol = 1e-6;
  CHECK_NOTHROW(build(limits.min_rtol, atol));
  CHECK_THROWS_WITH(build(std::nextafter(limits.min_rtol, -inf), atol), Catch::Contains(name + ": rtol must be"));
  CHECK_NOTHROW(build(limits.max_rtol, atol));
  CHECK_THROWS_AS(build(std::nextafter(limits.max_rtol, inf), atol), std::invalid_argument);
  CHECK_THROWS_AS(build(nan, atol), std::invalid_argument);
  CHECK_NOTHROW(build(rtol, limits.min_atol));
  CHECK_THROWS_WITH(build(rtol, std::nextafter(limits.min_atol, -inf)), Catch::Contains(name + ": atol must be"));
  CHECK_NOTHROW(build(rtol, limits.max_atol));
  CHECK_THROWS_AS(build(rtol, std::nextafter(limits.max_atol, inf)), std::invalid_argument);
  CHECK_THROWS_AS(build(rtol, nan), std::invalid_argument);
  // The data's own test agrees with the constructor.
  CHECK(limits.accepts_rtol(limits.min_rtol));
  CHECK(!limits.accepts_rtol(std::nextafter(limits.min_rtol, -inf)));
  CHECK(!limits.accepts_rtol(inf));
  CHECK(!limits.accepts_rtol(nan));
  CHECK(limits.accepts_atol(limits.min_atol));
  CHECK(!limits.accepts_atol(std::nextafter(limits.min_atol, -inf)));
  CHECK(!limits.accepts_atol(nan));
}

}  // namespace coscad::testing
