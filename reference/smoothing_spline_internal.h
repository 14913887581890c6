// Shared by the three smoothing-spline fits (smoothing_spline.cc, the natural
// spline and evaluation; periodic_smoothing_spline.cc; rest_smoothing_spline.cc):
// input validation (all three) and Reinsch's iteration on p (the natural and
// the periodic fit). Not an interface.
#pragma once

#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <utility>

namespace coscad::smoothing_spline_detail {

// The checks every fit makes, with InputError naming the input (see
// SmoothingSpline::fit).
void validate(std::span<const double> x, std::span<const double> y, std::span<const double> dy,
              double sm);

// Reinsch's iteration on p, shared by the natural and the periodic spline:
// `solve(p)` gives a pass (c, v, e, f, finite) and `derivative(pass)` its
// g = w^T M^{-1} w. Returns the final pass and sets p and the count.
template <class PassT, class Solve, class Derivative>
PassT iterate_on_p(double sm, Solve solve, Derivative derivative, double& p, int& iterations) {
  constexpr int kMaxIterations = 200;  // each phase converges quadratically, far sooner
  p = 0.0;
  PassT pass = solve(p);
  iterations = 0;
  // Refuses a p at which p Q^T D^2 Q overflows: that needs SM far above the
  // line's chi-square, and the current pass is that line to rounding already.
  const auto advance = [&](double p_next) {
    PassT next = solve(p_next);
    if (!next.finite) return false;
    if (++iterations > kMaxIterations) {
      throw std::runtime_error("smoothing spline: Newton iteration on p did not converge");
    }
    p = p_next;
    pass = std::move(next);
    return true;
  };

  // Phase 1, Reinsch's procedure: Newton for sqrt(F(p)) = sqrt(SM) from p = 0.
  // f_previous starts below any F so that the first pass (F(0) = 0) stops
  // only when SM = 0.
  double f_previous = -sm;
  while (pass.f < sm && pass.f > f_previous) {
    const double slope = pass.e - p * derivative(pass);  // sqrt(e) d sqrt(F)/dp
    if (!(slope > 0.0)) break;
    const double p_next = p + (sm - pass.f) / ((std::sqrt(sm) / std::sqrt(pass.e) + p) * slope);
    if (!(p_next > p && std::isfinite(p_next))) break;
    f_previous = pass.f;
    if (!advance(p_next)) break;
  }

  // Phase 2, only after a phase-1 step has overshot the root, which Reinsch's
  // test F >= SM would accept: Newton on F(q)^{-1/2} = SM^{-1/2} in q = 1/p,
  // monotone from this side because F^{-1/2} is concave in q (see the header).
  // Same tolerance-free stop: F reaches SM or fails to decrease.
  f_previous = std::numeric_limits<double>::infinity();
  while (pass.f > sm && pass.f < f_previous) {
    const double g = derivative(pass);
    const double slope = pass.e - p * g;
    if (!(slope > 0.0)) break;
    // q + (SM^{-1/2} - F^{-1/2}) / (dF^{-1/2}/dq), simplified with F = p^2 e.
    const double q_next = (pass.e * std::sqrt(pass.e / sm) - g) / slope;
    const double p_next = 1.0 / q_next;
    if (!(p_next < p && p_next > 0.0)) break;
    f_previous = pass.f;
    if (!advance(p_next)) break;
  }
  return pass;
}
}  // namespace coscad::smoothing_spline_detail
