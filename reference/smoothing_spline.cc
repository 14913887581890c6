#include "reference/smoothing_spline.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "reference/banded_ldlt.h"
#include "reference/input_error.h"
#include "reference/smoothing_spline_internal.h"

// The natural spline, the input checks and the iteration on p that all three
// fits share (smoothing_spline_internal.h), and evaluation. The periodic fit:
// periodic_smoothing_spline.cc; the rest-to-rest fit: rest_smoothing_spline.cc.

namespace coscad {

namespace {

std::string indexed(const char* name, std::size_t i) {
  return std::string("smoothing spline ") + name + "[" + std::to_string(i) + "]";
}

}  // namespace

namespace smoothing_spline_detail {

void validate(std::span<const double> x, std::span<const double> y, std::span<const double> dy,
              double sm) {
  if (x.size() < 3) {
    throw_input_error("smoothing spline x", "at least 3 points", std::to_string(x.size()));
  }
  const std::string count = std::to_string(x.size()) + " values (one per x)";
  if (y.size() != x.size()) {
    throw_input_error("smoothing spline y", count, std::to_string(y.size()));
  }
  if (dy.size() != x.size()) {
    throw_input_error("smoothing spline dy", count, std::to_string(dy.size()));
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw_input_error(indexed("x", i), "a finite number", format_number(x[i]));
    }
    if (!std::isfinite(y[i])) {
      throw_input_error(indexed("y", i), "a finite number", format_number(y[i]));
    }
    if (!(std::isfinite(dy[i]) && dy[i] > 0.0)) {
      throw_input_error(indexed("dy", i), "a finite standard deviation > 0", format_number(dy[i]));
    }
  }
  for (std::size_t i = 1; i < x.size(); ++i) {
    const std::string previous = "x[" + std::to_string(i - 1) + "] = " + format_number(x[i - 1]);
    if (!(x[i] > x[i - 1])) {
      throw_input_error(indexed("x", i), "> " + previous + " (strictly increasing)",
                        format_number(x[i]));
    }
    // h_i divides everywhere, so the spacing itself must be a finite number.
    if (!std::isfinite(x[i] - x[i - 1])) {
      throw_input_error(indexed("x", i), "a finite distance from " + previous, format_number(x[i]));
    }
  }
  if (!(std::isfinite(sm) && sm >= 0.0)) {
    throw_input_error("smoothing spline SM", "a finite bound >= 0", format_number(sm));
  }
}

}  // namespace smoothing_spline_detail

using smoothing_spline_detail::iterate_on_p;
using smoothing_spline_detail::validate;

namespace {

// All work vectors are indexed by knot, 0..n, with one zero entry beyond x_n.
// The unknowns of the pentadiagonal system sit at the interior knots 1..n-1;
// entries 0 and n stay zero, which is how c_0 = c_n = 0 enters without
// special cases. The system itself goes to the shared solver
// (banded_ldlt.h) with the interior knot i as its unknown i - 1.

// Symmetric pentadiagonal matrix by diagonals: M(i,i), M(i,i+1), M(i,i+2).
struct Pentadiagonal {
  std::vector<double> d0, d1, d2;
};

// The parts of Reinsch's system that do not depend on p.
struct Problem {
  std::size_t n;            // number of intervals
  std::vector<double> h;    // h_i = x_{i+1} - x_i, i < n
  std::vector<double> dy2;  // dy_i^2
  std::vector<double> qty;  // Q^T y
  Pentadiagonal t;          // T (tridiagonal: d2 = 0)
  Pentadiagonal b;          // Q^T D^2 Q
  EnvelopeProfile band;     // M's: half-width 2 over the n - 1 interior knots
};

// One pass of the iteration at a given p.
struct Pass {
  std::vector<double> c;  // solution of (p Q^T D^2 Q + T) c = Q^T y
  std::vector<double> v;  // D^2 Q c, so a = y - p v
  double e = 0.0;         // ||D Q c||^2, F(p) = p^2 e
  double f = 0.0;         // F(p)
  bool finite = true;     // false once p Q^T D^2 Q overflows
  EnvelopeLdlt factor;    // of M = p Q^T D^2 Q + T

  explicit Pass(EnvelopeLdlt m) : factor(std::move(m)) {}
};

// The interior entries 1..n-1 of a knot-indexed vector: the solver's unknowns.
std::span<double> interior(const Problem& pr, std::vector<double>& z) {
  return std::span<double>(z).subspan(1, pr.n - 1);
}

// (Q^T z)_i, i = 1..n-1.
std::vector<double> q_transpose_times(const Problem& pr, const std::vector<double>& z) {
  std::vector<double> r(pr.n + 2, 0.0);
  for (std::size_t i = 1; i < pr.n; ++i) {
    r[i] = (z[i + 1] - z[i]) / pr.h[i] - (z[i] - z[i - 1]) / pr.h[i - 1];
  }
  return r;
}

// (Q u)_k, k = 0..n, for u zero at 0 and n: the jumps of the slopes of u.
std::vector<double> q_times(const Problem& pr, const std::vector<double>& u) {
  std::vector<double> r(pr.n + 2, 0.0);
  double slope_left = 0.0;
  for (std::size_t k = 0; k < pr.n; ++k) {
    const double slope_right = (u[k + 1] - u[k]) / pr.h[k];
    r[k] = slope_right - slope_left;
    slope_left = slope_right;
  }
  r[pr.n] = -slope_left;
  return r;
}

Problem make_problem(std::span<const double> x, std::span<const double> y,
                     std::span<const double> dy) {
  Problem pr;
  pr.n = x.size() - 1;
  const std::size_t n = pr.n;
  pr.band = EnvelopeProfile::band(n - 1, 2);
  pr.h.resize(n);
  for (std::size_t i = 0; i < n; ++i) pr.h[i] = x[i + 1] - x[i];
  pr.dy2.assign(n + 2, 0.0);
  for (std::size_t i = 0; i <= n; ++i) pr.dy2[i] = dy[i] * dy[i];

  std::vector<double> yk(y.begin(), y.end());
  yk.push_back(0.0);
  pr.qty = q_transpose_times(pr, yk);

  for (Pentadiagonal* m : {&pr.t, &pr.b}) {
    m->d0.assign(n + 2, 0.0);
    m->d1.assign(n + 2, 0.0);
    m->d2.assign(n + 2, 0.0);
  }
  for (std::size_t i = 1; i < n; ++i) {
    pr.t.d0[i] = 2.0 * (pr.h[i - 1] + pr.h[i]) / 3.0;
    if (i + 1 < n) pr.t.d1[i] = pr.h[i] / 3.0;
  }
  // Row i of Q^T D has dy_{i-1}/h_{i-1}, -dy_i (1/h_{i-1} + 1/h_i), dy_{i+1}/h_i
  // in columns i-1, i, i+1; Q^T D^2 Q holds the inner products of those rows.
  const auto left = [&](std::size_t i) { return dy[i - 1] / pr.h[i - 1]; };
  const auto centre = [&](std::size_t i) {
    return -dy[i] * (1.0 / pr.h[i - 1] + 1.0 / pr.h[i]);
  };
  const auto right = [&](std::size_t i) { return dy[i + 1] / pr.h[i]; };
  for (std::size_t i = 1; i < n; ++i) {
    pr.b.d0[i] = left(i) * left(i) + centre(i) * centre(i) + right(i) * right(i);
    if (i + 1 < n) pr.b.d1[i] = right(i) * centre(i + 1) + centre(i) * left(i + 1);
    if (i + 2 < n) pr.b.d2[i] = right(i) * left(i + 2);
  }
  return pr;
}

// M = p Q^T D^2 Q + T by diagonals at interior knot i: M(i,i), M(i,i-1),
// M(i,i-2) (T is tridiagonal), factored and solved in the order of the
// pentadiagonal solver this fit was written with (SumOrder::outward_grouped).
Pass solve(const Problem& pr, double p) {
  const std::size_t n = pr.n;
  Pass pass(EnvelopeLdlt(pr.band, SumOrder::outward_grouped));
  EnvelopeLdlt& m = pass.factor;
  for (std::size_t i = 1; i < n; ++i) {
    m(i - 1, i - 1) = p * pr.b.d0[i] + pr.t.d0[i];
    if (i >= 2) m(i - 1, i - 2) = p * pr.b.d1[i - 1] + pr.t.d1[i - 1];
    if (i >= 3) m(i - 1, i - 3) = p * pr.b.d2[i - 2];
  }
  m.factor();
  pass.c = pr.qty;
  m.solve(interior(pr, pass.c));
  pass.c[0] = pass.c[n] = pass.c[n + 1] = 0.0;

  const std::vector<double> qc = q_times(pr, pass.c);
  pass.v.assign(n + 2, 0.0);
  for (std::size_t k = 0; k <= n; ++k) {
    pass.v[k] = pr.dy2[k] * qc[k];
    pass.e += pass.v[k] * qc[k];
  }
  pass.f = p * (p * pass.e);  // this order cannot overflow when p is huge and e tiny
  pass.finite = std::isfinite(pass.f) && m.positive_definite();
  return pass;
}

// g = w^T M^{-1} w with w = Q^T D^2 Q c = Q^T v: since dc/dp = -M^{-1} w,
// de/dp = -2 g and dF/dp = 2 p (e - p g). One forward substitution with the
// factor already at hand.
double derivative_term(const Problem& pr, const Pass& pass) {
  std::vector<double> w = q_transpose_times(pr, pass.v);
  return pass.factor.inverse_form(interior(pr, w));
}
}  // namespace

SmoothingSpline SmoothingSpline::fit(std::span<const double> x, std::span<const double> y,
                                     std::span<const double> dy, double sm) {
  validate(x, y, dy, sm);
  const Problem pr = make_problem(x, y, dy);
  const std::size_t n = pr.n;
  double p = 0.0;
  int iterations = 0;
  const Pass pass = iterate_on_p<Pass>(
      sm, [&](double q) { return solve(pr, q); }, [&](const Pass& ps) { return derivative_term(pr, ps); }, p,
      iterations);

  SmoothingSpline s;
  s.x_.assign(x.begin(), x.end());
  s.a_.resize(n + 1);
  s.b_.assign(n + 1, 0.0);
  s.c_.assign(pass.c.begin(), pass.c.begin() + static_cast<std::ptrdiff_t>(n + 1));
  s.d_.assign(n + 1, 0.0);
  for (std::size_t i = 0; i <= n; ++i) s.a_[i] = y[i] - p * pass.v[i];
  for (std::size_t i = 0; i < n; ++i) {
    const double h = pr.h[i];
    s.d_[i] = (s.c_[i + 1] - s.c_[i]) / (3.0 * h);
    s.b_[i] = (s.a_[i + 1] - s.a_[i]) / h - (s.c_[i] + s.d_[i] * h) * h;
  }
  const double h_last = pr.h[n - 1];
  s.b_[n] = s.b_[n - 1] + (2.0 * s.c_[n - 1] + 3.0 * s.d_[n - 1] * h_last) * h_last;

  s.sm_ = sm;
  s.p_ = p;
  s.iterations_ = iterations;
  for (std::size_t i = 0; i <= n; ++i) {
    const double r = (s.a_[i] - y[i]) / dy[i];
    s.constraint_sum_ += r * r;
  }
  return s;
}

namespace {

// upper_bound(k, x) - 1 for k[0] <= x: the interval k[i] <= x < k[i + 1],
// or the last knot's index from it on. Looked for first where the knots'
// mean spacing puts x (exact on equally spaced knots, as a simulated
// error's are, up to rounding), then searched.
std::size_t interval_of(const std::vector<double>& k, double x) {
  const std::size_t last = k.size() - 1;
  if (x >= k[last]) return last;
  const double guess = (x - k[0]) / (k[last] - k[0]) * static_cast<double>(last);
  std::size_t i = guess > 0.0 ? std::min(static_cast<std::size_t>(guess), last - 1) : 0;
  for (int step = 0; step < 2; ++step) {
    if (k[i] > x) --i;  // i > 0: k[0] <= x
    else if (k[i + 1] <= x) ++i;
    else return i;
  }
  if (k[i] <= x && x < k[i + 1]) return i;
  return static_cast<std::size_t>(std::upper_bound(k.begin(), k.end(), x) - k.begin()) - 1;
}

}  // namespace

SplineValue SmoothingSpline::at(double x) const {
  if (!std::isfinite(x)) {
    throw_input_error("smoothing spline abscissa", "a finite number", format_number(x));
  }
  if (period_ > 0.0) {
    x -= period_ * std::floor((x - x_.front()) / period_);
    if (x >= x_.back()) x -= period_;  // rounding of the reduction
    if (x < x_.front()) x = x_.front();
  }
  if (x < x_.front()) {
    return {a_.front() + b_.front() * (x - x_.front()), b_.front(), 0.0};
  }
  const std::size_t i = interval_of(x_, x);
  const double t = x - x_[i];
  if (!e_.empty()) {
    return {a_[i] + t * (b_[i] + t * (c_[i] + t * (d_[i] + t * (e_[i] + t * f_[i])))),
            b_[i] + t * (2.0 * c_[i] + t * (3.0 * d_[i] + t * (4.0 * e_[i] + t * 5.0 * f_[i]))),
            2.0 * c_[i] + t * (6.0 * d_[i] + t * (12.0 * e_[i] + t * 20.0 * f_[i])),
            i + 1 < x_.size() ? 6.0 * d_[i] + t * (24.0 * e_[i] + t * 60.0 * f_[i]) : 0.0};
  }
  return {a_[i] + t * (b_[i] + t * (c_[i] + t * d_[i])),
          b_[i] + t * (2.0 * c_[i] + 3.0 * t * d_[i]),
          2.0 * c_[i] + 6.0 * t * d_[i]};
}

double SmoothingSpline::third_derivative(double x) const {
  if (period_ > 0.0) {
    x -= period_ * std::floor((x - x_.front()) / period_);
    if (x >= x_.back()) x -= period_;
    if (x < x_.front()) x = x_.front();
  }
  if (!(x >= x_.front())) return 0.0;
  const std::size_t i = interval_of(x_, x);
  if (i + 1 >= x_.size()) return 0.0;
  const double t = x - x_[i];
  if (e_.empty()) return 6.0 * d_[i];
  return 6.0 * d_[i] + t * (24.0 * e_[i] + t * 60.0 * f_[i]);
}

}  // namespace coscad
