// Output grids for the integrators' integrate(..., output_times, observer, ...).
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "solvers/rk_messages.h"

namespace coscad {

// Builds {t0 + k dt : k = 0..n}, each computed from k (no accumulation).
inline std::vector<double> uniform_grid(double t0, double dt, std::size_t n) {
  if (!std::isfinite(t0)) integrator_detail::bad_setting("uniform_grid", "grid t0", "finite", t0);
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    integrator_detail::bad_setting("uniform_grid", "grid dt", "finite and > 0", dt);
  }
  std::vector<double> times(n + 1);
  for (std::size_t k = 0; k <= n; ++k) times[k] = t0 + static_cast<double>(k) * dt;
  return times;
}

}  // namespace coscad
