// Reinsch smoothing spline (thesis 4.24-4.28; C. H. Reinsch, "Smoothing by
// spline functions", Numerische Mathematik 10, 177-183, 1967). Its use for
// the machined lift and what SM means: docs/model.md section 9.3.
//
// Problem. Given abscissae x_0 < x_1 < ... < x_n, ordinates y_i, standard
// deviations dy_i > 0 and a bound SM >= 0, find the function S minimising
//
//   Int_{x_0}^{x_n} S''(x)^2 dx   subject to   Sum_i ((S(x_i) - y_i)/dy_i)^2 <= SM.
//
// The minimiser is a natural cubic spline with knots at the x_i (4.24):
//
//   S_i(x) = a_i + b_i (x - x_i) + c_i (x - x_i)^2 + d_i (x - x_i)^3,  x_i <= x <= x_{i+1},
//
// with c_0 = c_n = 0. SM = 0 gives the interpolating natural spline; an SM at
// least the chi-square of the weighted least-squares line gives that line.
//
// Equations. (4.24) is the piecewise form above; the remaining equations of
// 4.24-4.28 are Reinsch's system, written here in his notation. With h_i = x_{i+1} - x_i,
// the (n+1) x (n-1) matrix Q of second divided differences,
// (Q^T a)_i = (a_{i+1} - a_i)/h_i - (a_i - a_{i-1})/h_{i-1}, the (n-1) x (n-1)
// tridiagonal T = tridiag(h_{i-1}/3, 2 (h_{i-1} + h_i)/3, h_i/3) and
// D = diag(dy_i), over the interior knots i = 1..n-1:
//   continuity of S'                    T c = Q^T a
//   stationarity of the Lagrangian      a = y - p D^2 Q c
//   hence, banded (pentadiagonal)       (p Q^T D^2 Q + T) c = Q^T y
//   and the constraint as a function of p
//                                       F(p) = ||D^{-1} (y - a)||^2 = p^2 ||D Q c||^2 = SM
// b_i and d_i then follow from a and c: d_i = (c_{i+1} - c_i)/(3 h_i),
// b_i = (a_{i+1} - a_i)/h_i - (c_i + d_i h_i) h_i.
//
// The parameter p. p here is the variable of Reinsch's ALGOL procedure: the
// reciprocal of the Lagrange multiplier of the paper (where the system reads
// (Q^T D^2 Q + p T) c = p Q^T y). Equivalently S minimises
// Sum ((S(x_i) - y_i)/dy_i)^2 + (p/2) Int S''^2, so p = 0 is interpolation and
// p -> infinity the least-squares line. This form is used because it keeps p
// finite at SM = 0, where the paper's multiplier is infinite.
//
// Algorithm. F(p) increases from F(0) = 0 to the least-squares chi-square as
// p goes from 0 to infinity, so for SM below that limit there is one root.
// Every pass solves the pentadiagonal system by an LDL^T factorisation
// (banded_ldlt.h, shared by the three fits), evaluates F, and gets dF/dp
// from one more substitution with the same factor: O(n) per pass, no dense
// matrix.
//   Phase 1 is Reinsch's procedure: from p = 0, Newton steps for
// sqrt(F(p)) = sqrt(SM). For one eigenmode sqrt(F) is concave and the steps
// stay below the root, which Reinsch's stopping rule assumes; with several
// modes (a smooth trend plus a rough, heavily weighted component) it is not,
// and a step can land well above the root. The ALGOL stopping rule accepts
// such a step: on 9 points y = 100 (x/8)^2 +- 1, dy = 1, SM = 40 it returns
// F = 45.4.
//   Phase 2 runs only after such an overshoot. In the multiplier q = 1/p,
// F = Sum beta_k^2/(q + mu_k)^2 (mu_k the eigenvalues of Q^T D^2 Q relative
// to T), and Cauchy-Schwarz makes F^{-1/2} concave in q; so Newton on
// F(q)^{-1/2} = SM^{-1/2}, started where F > SM, decreases F monotonically
// onto SM without passing it.
//
// Convergence criterion. Reinsch's, which has no tolerance. Phase 1 raises F
// and phase 2 lowers it, each monotonically, and each stops at the first pass
// whose F reaches or crosses SM or fails to improve on the previous pass, i.e.
// when rounding, not the iteration, limits F; also when the Newton slope is
// not positive or the step makes no progress (rounding at very large p, when
// the constraint is inactive). The constraint is then met to the accuracy with
// which F can be evaluated: in 20000 random cases with spacing and dy ratios
// up to 100, to 1e-10 relative or better; with ratios of 1e4 and SM just
// below the line's chi-square (p huge, the pentadiagonal system
// ill-conditioned), only to about 1e-4 in the worst case found.
//
// Outside [x_0, x_n] S continues as the straight line of its end value and
// slope: the natural end conditions S'' = 0 make that extension C2, and it is
// what minimising Int S''^2 over the whole line gives.
#pragma once

#include <span>
#include <vector>

namespace coscad {

struct SplineValue {
  double s;    // S(x)
  double ds;   // S'(x)
  double d2s;  // S''(x)
  double d3s = 0.0;  // S'''(x) of a quintic fit (the cubic fits leave it 0: third_derivative())
};

class SmoothingSpline {
 public:
  // Throws InputError for fewer than 3 points, sizes that differ, x not
  // strictly increasing, non-finite values, dy <= 0, SM < 0 or non-finite;
  // std::runtime_error if the iteration on p failed to stop (never observed).
  static SmoothingSpline fit(std::span<const double> x, std::span<const double> y,
                             std::span<const double> dy, double sm);

  // The periodic variant (docs/model.md section 5.4): x_0 < ... < x_{n-1} <
  // x_0 + period, S, S', S'' continuous across the wrap (no natural end
  // conditions), at least 6 points; x is reduced into [x_0, x_0 + period)
  // by at(). knots() then has n + 1 entries, the last x_0 + period, and the
  // coefficients' entry n repeats entry 0.
  static SmoothingSpline fit_periodic(std::span<const double> x, std::span<const double> y,
                                      std::span<const double> dy, double sm, double period);

  // Rest to rest (docs/lift-tables.md, "Segment ends"): the smoothest cubic
  // spline on the knots x_0 < ... < x_n (least Int S''^2 over [x_0, x_n])
  // that starts at rest at start_level (S = start_level, S' = S'' = 0 at
  // x_0), ends at rest at end_level, and meets Sum ((S(x_i) - y_i)/dy_i)^2
  // <= SM. This is Reinsch's problem on a smaller space, the splines that
  // join a constant on either side with S, S' and S'' continuous; a jerk
  // step at an end stays possible. In the B-spline basis of the knots the
  // end conditions fix the three coefficients nearest each end to the level,
  // the rest follow from a banded system (bandwidth 3), and the multiplier
  // is found by a safeguarded secant on log chi-square against log lambda.
  // When SM is below the least chi-square the space allows (at lambda = 0)
  // or above the one of the least-curvature spline (lambda -> infinity),
  // the nearer limit is returned; constraint_sum() tells which. At least 6
  // points; beyond the ends S is the end level.
  static SmoothingSpline fit_at_rest(std::span<const double> x, std::span<const double> y,
                                     std::span<const double> dy, double sm, double start_level,
                                     double end_level);

  // The quintic rest-to-rest fit (docs/lift-tables.md, "The quintic fit"):
  // as fit_at_rest, but the smoothest quintic spline in the sense of least
  // Int S'''^2 (the jerk), on the quintic B-splines of the knots with
  // clamped ends: S, S', S'' continuous at rest at both ends, S''' and
  // S'''' free there, C4 inside. SM, the levels and the limits as for
  // fit_at_rest; p() is 2 lambda of chi2 + lambda Int S'''^2. e() and f()
  // then hold the quartic and quintic coefficients.
  static SmoothingSpline fit_quintic_at_rest(std::span<const double> x, std::span<const double> y,
                                             std::span<const double> dy, double sm, double start_level,
                                             double end_level);

  // Value and first two derivatives at any finite x (linear beyond the ends);
  // throws InputError for a non-finite x.
  SplineValue at(double x) const;

  // x_0..x_n and the coefficients of (4.24). Each has n + 1 entries: entry n
  // describes the right extension line (a_n = S(x_n), b_n = S'(x_n),
  // c_n = d_n = 0), so index i serves x_i <= x < x_{i+1} and x >= x_n alike.
  std::span<const double> knots() const { return x_; }
  std::span<const double> a() const { return a_; }
  std::span<const double> b() const { return b_; }
  std::span<const double> c() const { return c_; }
  std::span<const double> d() const { return d_; }
  // The quintic's further coefficients, S_i(x) = ... + e_i t^4 + f_i t^5
  // (empty for the cubic fits).
  std::span<const double> e() const { return e_; }
  std::span<const double> f() const { return f_; }
  int degree() const { return e_.empty() ? 3 : 5; }
  // S'''(x): 6 d_i for a cubic, of the interval's quintic otherwise; 0
  // beyond the ends.
  double third_derivative(double x) const;

  double period() const { return period_; }  // 0: not periodic
  double smoothing_bound() const { return sm_; }  // SM
  // Sum ((S(x_i) - y_i)/dy_i)^2 of the result: SM to rounding when the
  // constraint is active, less when SM exceeds the least-squares line's.
  double constraint_sum() const { return constraint_sum_; }
  double p() const { return p_; }  // Reinsch's p (see above); 0 for interpolation
  int iterations() const { return iterations_; }  // updates of p; 0 when SM = 0

 private:
  SmoothingSpline() = default;

  std::vector<double> x_, a_, b_, c_, d_, e_, f_;
  double period_ = 0.0;
  double sm_ = 0.0;
  double constraint_sum_ = 0.0;
  double p_ = 0.0;
  int iterations_ = 0;
};

}  // namespace coscad
