// Small systems shared by the integrator tests: the harmonic oscillator
// x'' = -w^2 x as (q, v), with its closed form from (1, 0): q = cos(w t),
// v = -w sin(w t), also with event functions; and a right-hand side that
// turns NaN after t = 0.5.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <span>

namespace coscad::testing {

struct Oscillator {
  double w = 2.0 * std::numbers::pi;
  std::size_t size() const { return 2; }
  void rhs(double, std::span<const double> x, std::span<double> dx) const {
    dx[0] = x[1];
    dx[1] = -w * w * x[0];
  }
};

// Error in the energy norm sqrt(dq^2 + (dv/w)^2) against the closed form.
inline double oscillator_error(const Oscillator& osc, double t, std::span<const double> x) {
  return std::hypot(x[0] - std::cos(osc.w * t), (x[1] + osc.w * std::sin(osc.w * t)) / osc.w);
}

// The oscillator with three event functions, the cam-follower model's shape
// (engine/run.cc's RK4 loop locates the first two): g0 = q, g1 = v (zero at
// t = 0, where no event may be seen) and g2 = q - 0.5.
struct OscillatorWithEvents : Oscillator {
  std::size_t count() const { return 3; }
  void values(double, std::span<const double> x, std::span<double> g) const {
    g[0] = x[0];
    g[1] = x[1];
    g[2] = x[0] - 0.5;
  }
};

// The oscillator with w = 1 until t = 0.5, then dx/dt[1] = NaN.
struct NanAfterHalf {
  std::size_t size() const { return 2; }
  void rhs(double t, std::span<const double> x, std::span<double> dx) const {
    dx[0] = x[1];
    dx[1] = t > 0.5 ? std::numeric_limits<double>::quiet_NaN() : -x[0];
  }
};

}  // namespace coscad::testing
