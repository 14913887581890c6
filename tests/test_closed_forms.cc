// The residual-vibration closed forms of validation/closed_forms.h against a
// direct quadrature of Duhamel's integral, and their known zeros.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <functional>
#include <numbers>

#include "validation/closed_forms.h"

using namespace coscad;

namespace {

constexpr double kPi = std::numbers::pi;

// (1/b) |integral_0^1 P''(u) exp(-i b u) du|, b = 2 pi r, by composite
// Simpson on 20000 intervals (error ~1e-14 for these smooth integrands).
double quadrature(double r, const std::function<double(double)>& accel) {
  const double b = 2.0 * kPi * r;
  constexpr int kIntervals = 20000;
  std::complex<double> sum = 0.0;
  for (int i = 0; i <= kIntervals; ++i) {
    const double u = static_cast<double>(i) / kIntervals;
    const double w = (i == 0 || i == kIntervals) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * accel(u) * std::exp(std::complex<double>(0.0, -b * u));
  }
  return std::abs(sum / (3.0 * kIntervals)) / b;
}

constexpr double kQuadratureAgreement = 1e-9;  // Simpson's error is ~1e-14 here; rounding of the sums

}  // namespace

TEST_CASE("cycloidal residual amplitude equals Duhamel's integral", "[closed_forms]") {
  auto accel = [](double u) { return 2.0 * kPi * std::sin(2.0 * kPi * u); };
  for (double r : {0.7, 1.5, 2.3, 3.49, 5.25}) {
    CHECK(cycloidal_residual_amplitude(r) == Approx(quadrature(r, accel)).epsilon(kQuadratureAgreement));
  }
  // No residual when the rise lasts a whole number (>= 2) of natural periods.
  CHECK(cycloidal_residual_amplitude(3.0) < 1e-15);
}

TEST_CASE("3-4-5 residual amplitude equals Duhamel's integral", "[closed_forms]") {
  auto accel = [](double u) { return 60.0 * u - 180.0 * u * u + 120.0 * u * u * u; };
  for (double r : {0.7, 1.5, 2.3, 3.49, 5.25}) {
    CHECK(polynomial_345_residual_amplitude(r) == Approx(quadrature(r, accel)).epsilon(kQuadratureAgreement));
  }
}
