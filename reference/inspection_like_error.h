// An inspection-like random lift error (docs/model.md section 9.6): what an
// inspection machine would print for one more cam of the thesis's kind,
// 360 deviations at 1 degree (thesis 4.5.1), as one draw of a stationary,
// periodic Gaussian process of standard deviation A and correlation length
// l (cam degrees), with circular distance d(j, k) = min(|j - k|, n - |j - k|)
// in knot intervals Delta:
//   Cov(e_j, e_k) = A^2 rho(d Delta),
//   rho(x) = exp(-x / l)              (exponential: rough, Ornstein-Uhlenbeck)
//   rho(x) = exp(-x^2 / (2 l^2))      (squared exponential: smooth)
// drawn exactly by the circulant's spectral form
//   e_k = A sum_{m=0}^{n-1} sqrt(lambda_m / n) (a_m cos(2 pi m k / n) + b_m sin(2 pi m k / n)),
//   lambda_m = sum_{d=0}^{n-1} rho(circ(d) Delta) cos(2 pi m d / n)   (negative rounding clipped to 0),
// a_m, b_m standard normals drawn in the order a_0, b_0, a_1, b_1, ... The
// knots are then splined like measured data (SM = 0: a natural cubic
// spline through every deviation, thesis section 5.3 (a)) and added to the
// ideal lift (reference/lift_error.h: inspection_machined_lift).
#pragma once

#include <cstdint>

#include "reference/lift_error.h"
#include "reference/random_normal.h"

namespace coscad {

enum class ErrorCorrelation { exponential, squared_exponential };

struct InspectionLikeSpec {
  double amplitude_m = 1e-6;     // A: standard deviation of every deviation
  double correlation_deg = 1.0;  // l
  ErrorCorrelation correlation = ErrorCorrelation::exponential;
  double interval_deg = 1.0;     // Delta: the inspection machine's 1 degree; must divide 360
  std::uint64_t seed = 1;
  NormalGenerator generator = NormalGenerator::mt19937_64;
};

// rho(x) above, x and l in degrees.
double error_correlation(ErrorCorrelation kind, double x_deg, double correlation_deg);

// One realisation on theta_k = k Delta, k = 0 .. n, the closing knot at
// 2 pi repeating knot 0 (the error is periodic); sd_m = A at every knot
// (the delta y of (4.26), used only when SM > 0). Throws InputError for a
// non-positive A or l, or a Delta that does not divide 360.
DiscreteLiftError inspection_like_lift_error(const InspectionLikeSpec& spec);

}  // namespace coscad
