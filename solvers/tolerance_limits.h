// The tolerances an adaptive solver accepts, as data: Rk45Options::kLimits,
// Dop853Options::kLimits (solvers/rk_controller.h) and CvodeOptions::kLimits
// (solvers/cvode_integrator.h). Each range is closed, [min, max], with min
// and max the smallest and largest values the solver's constructor accepts
// (a strict "> 0" is min = the smallest positive double); every other value,
// NaN included, it refuses with std::invalid_argument. A caller can check
// its own inputs against them first and name its own key.
#pragma once

namespace coscad {

struct ToleranceLimits {
  double min_rtol;
  double max_rtol;
  double min_atol;
  double max_atol;

  constexpr bool accepts_rtol(double rtol) const { return rtol >= min_rtol && rtol <= max_rtol; }
  constexpr bool accepts_atol(double atol) const { return atol >= min_atol && atol <= max_atol; }
};

}  // namespace coscad
