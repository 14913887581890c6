#include "reference/inspection_like_error.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "reference/input_error.h"

namespace coscad {

double error_correlation(ErrorCorrelation kind, double x, double l) {
  const double r = x / l;
  return kind == ErrorCorrelation::exponential ? std::exp(-r) : std::exp(-0.5 * r * r);
}

DiscreteLiftError inspection_like_lift_error(const InspectionLikeSpec& spec) {
  if (!(spec.amplitude_m > 0.0) || !std::isfinite(spec.amplitude_m)) {
    throw_input_error("lift_error.amplitude_m", "a standard deviation > 0 m", std::to_string(spec.amplitude_m));
  }
  if (!(spec.correlation_deg > 0.0) || !std::isfinite(spec.correlation_deg)) {
    throw_input_error("lift_error.correlation_deg", "a correlation length > 0 deg",
                      std::to_string(spec.correlation_deg));
  }
  const double count = 360.0 / spec.interval_deg;
  const int n = static_cast<int>(std::lround(count));
  if (!(spec.interval_deg > 0.0) || n < 4 || std::abs(count - n) > 1e-9 * count) {
    throw_input_error("lift_error.interval_deg", "an interval that divides 360 deg into at least 4",
                      std::to_string(spec.interval_deg));
  }
  const double two_pi_over_n = 2.0 * std::numbers::pi / n;
  // cos and sin of 2 pi q / n, q = 0 .. n-1: every product m k is taken mod n.
  std::vector<double> cos_q(n), sin_q(n);
  for (int q = 0; q < n; ++q) cos_q[q] = std::cos(two_pi_over_n * q), sin_q[q] = std::sin(two_pi_over_n * q);
  std::vector<double> rho(n);
  for (int d = 0; d < n; ++d) rho[d] = error_correlation(spec.correlation, std::min(d, n - d) * spec.interval_deg, spec.correlation_deg);
  std::vector<double> weight(n);  // A sqrt(lambda_m / n)
  for (int m = 0; m < n; ++m) {
    double lambda = 0.0;
    for (int d = 0; d < n; ++d) lambda += rho[d] * cos_q[(static_cast<long>(m) * d) % n];
    weight[m] = spec.amplitude_m * std::sqrt(std::max(lambda, 0.0) / n);
  }
  NormalSource normal(spec.seed, spec.generator);
  std::vector<double> a(n), b(n);
  for (int m = 0; m < n; ++m) a[m] = normal.standard(), b[m] = normal.standard();
  DiscreteLiftError e;
  e.angle_rad.resize(n + 1), e.error_m.resize(n + 1), e.sd_m.assign(n + 1, spec.amplitude_m);
  for (int k = 0; k < n; ++k) {
    double x = 0.0;
    for (int m = 0; m < n; ++m) {
      const int q = static_cast<int>((static_cast<long>(m) * k) % n);
      x += weight[m] * (a[m] * cos_q[q] + b[m] * sin_q[q]);
    }
    e.angle_rad[k] = two_pi_over_n * k;
    e.error_m[k] = x;
  }
  e.angle_rad[n] = 2.0 * std::numbers::pi;
  e.error_m[n] = e.error_m[0];
  return e;
}

}  // namespace coscad
