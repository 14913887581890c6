// The rest-to-rest smoothing splines (SmoothingSpline::fit_at_rest, cubic,
// and SmoothingSpline::fit_quintic_at_rest): the B-spline basis, the banded
// system and the secant on the multiplier, written once for degree P = 3
// (penalty Int S''^2) and P = 5 (penalty Int S'''^2).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "reference/banded_ldlt.h"
#include "reference/input_error.h"
#include "reference/smoothing_spline.h"
#include "reference/smoothing_spline_internal.h"

namespace coscad {

using smoothing_spline_detail::validate;

namespace {

// Cubic B-splines on the knots x_0..x_n, the knot vector extended by three
// knots at the end spacings on either side: t_{k+3} = x_k. B_j has support
// [t_j, t_{j+4}], j = 0..n+2. At x_0 only B_0, B_1, B_2 are non-zero; S,
// S', S'' there are three independent combinations of their coefficients,
// and the constant start_level satisfies the rest conditions, so rest at x_0
// is alpha_0 = alpha_1 = alpha_2 = start_level (likewise alpha_n..alpha_{n+2}
// = end_level). The free coefficients alpha_3..alpha_{n-1} minimise
//   chi2 + lambda Int S''^2,  (G + lambda R) alpha = G y - (fixed part),
// G = B^T W B (rows: the knots, W = diag(dy^-2)), R = Int B_j'' B_k''; both
// banded with bandwidth 3 (a B-spline overlaps three neighbours each side).

//
// The quintic (P = 5) minimises chi2 + lambda Int S'''^2 on the quintic
// B-splines of the knots with the ends clamped (six knots at x_0 and at
// x_n, t_{k+5} = x_k): B_j, j = 0..n+4; at x_0 S, S', S'' involve only
// alpha_0..alpha_2, so rest is again alpha_0 = alpha_1 = alpha_2 =
// start_level (alpha_{n+2}..alpha_{n+4} = end_level), and S''' and S''''
// at the ends stay free (a jerk at an end stays possible). Half bandwidth 5.

// Values and first D derivatives of B_{s-P}..B_s, the B-splines of degree
// P that are non-zero on [t_s, t_{s+1}], at x in that interval: de Boor's
// recurrence with derivatives (Piegl and Tiller, The NURBS Book, A2.3).
template <int P, int D>
struct BasisAt {
  double v[D + 1][P + 1];  // v[k][r]: k-th derivative of B_{s-P+r}
};

template <int P, int D>
BasisAt<P, D> basis_at(const std::vector<double>& t, std::size_t s, double x) {
  constexpr int p = P;
  double ndu[p + 1][p + 1];
  double left[p + 1], right[p + 1];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = x - t[s + 1 - static_cast<std::size_t>(j)];
    right[j] = t[s + static_cast<std::size_t>(j)] - x;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];  // knot differences
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  BasisAt<P, D> out{};
  for (int j = 0; j <= p; ++j) out.v[0][j] = ndu[j][p];
  double a[2][p + 1] = {};
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= D; ++k) {
      double d = 0.0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = r - 1 <= pk ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      out.v[k][r] = d;
      std::swap(s1, s2);
    }
  }
  double factor = p;
  for (int k = 1; k <= D; ++k) {
    for (int j = 0; j <= p; ++j) out.v[k][j] *= factor;
    factor *= p - k;
  }
  return out;
}

BasisAt<3, 2> cubic_basis_at(const std::vector<double>& t, std::size_t s, double x) {
  return basis_at<3, 2>(t, s, x);
}

// Symmetric banded matrix, row i holding M(i, i + o), o = 0..P (the half
// bandwidth: a B-spline overlaps P neighbours each side).
template <int P>
using Banded = std::vector<std::array<double, P + 1>>;

template <int P>
struct RestProblem {
  static constexpr std::size_t kBand = P;
  std::size_t n;                 // intervals; n + P basis functions
  std::vector<double> t;         // knot vector (extended for P = 3, clamped for P = 5)
  std::vector<std::array<double, P + 1>> row;  // B_{first..first+P}(x_k)
  std::vector<std::size_t> row_first;          // index of the first of those
  std::vector<double> w, y;
  Banded<P> g, r;                // over all n + P coefficients
  std::vector<double> gy;        // B^T W y
  std::vector<double> fixed;     // the level of each fixed coefficient (NaN: free)
  EnvelopeProfile band;          // G + lambda R's over the free coefficients
};

// The span (t_s <= x < t_{s+1}) of knot x_k; the last knot takes the last interval.
template <int P>
std::size_t knot_span(std::size_t k, std::size_t n) {
  return k < n ? k + P : n + P - 1;
}

template <int P>
RestProblem<P> make_rest_problem(std::span<const double> x, std::span<const double> y,
                                 std::span<const double> dy, double start_level, double end_level) {
  static_assert(P == 3 || P == 5);
  RestProblem<P> pr;
  const std::size_t n = x.size() - 1;
  pr.n = n;
  const std::size_t m = n + P;
  pr.band = EnvelopeProfile::band(m - 6, P);
  pr.t.resize(n + 2 * P + 1);
  for (std::size_t k = 0; k <= n; ++k) pr.t[k + P] = x[k];
  if constexpr (P == 3) {
    const double h0 = x[1] - x[0], h1 = x[n] - x[n - 1];
    for (std::size_t k = 1; k <= 3; ++k) {
      pr.t[3 - k] = x[0] - static_cast<double>(k) * h0;
      pr.t[n + 3 + k] = x[n] + static_cast<double>(k) * h1;
    }
  } else {
    for (std::size_t k = 1; k <= P; ++k) {
      pr.t[P - k] = x[0];
      pr.t[n + P + k] = x[n];
    }
  }
  pr.g.assign(m, {});
  pr.r.assign(m, {});
  pr.gy.assign(m, 0.0);
  pr.fixed.assign(m, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t j = 0; j < 3; ++j) {
    pr.fixed[j] = start_level;
    pr.fixed[m - 3 + j] = end_level;
  }
  pr.y.assign(y.begin(), y.end());
  for (std::size_t k = 0; k <= n; ++k) {
    const std::size_t span = knot_span<P>(k, n);
    const BasisAt<P, 2> b = basis_at<P, 2>(pr.t, span, x[k]);
    const std::size_t first = span - P;
    std::array<double, P + 1> row{};
    for (std::size_t a = 0; a <= P; ++a) row[a] = b.v[0][a];
    pr.row.push_back(row);
    pr.row_first.push_back(first);
    const double w = 1.0 / (dy[k] * dy[k]);
    pr.w.push_back(w);
    for (std::size_t a = 0; a <= P; ++a) {
      pr.gy[first + a] += w * b.v[0][a] * y[k];
      for (std::size_t c = a; c <= P; ++c) pr.g[first + a][c - a] += w * b.v[0][a] * b.v[0][c];
    }
  }
  if constexpr (P == 3) {
    // S'' is linear on each interval: Int f g over it is exact from the ends.
    for (std::size_t i = 0; i < n; ++i) {
      const BasisAt<3, 2> l = basis_at<3, 2>(pr.t, i + 3, x[i]);
      const BasisAt<3, 2> u = basis_at<3, 2>(pr.t, i + 3, x[i + 1]);
      const double h = x[i + 1] - x[i];
      for (std::size_t a = 0; a < 4; ++a) {
        for (std::size_t c = a; c < 4; ++c) {
          const double f0 = l.v[2][a], f1 = u.v[2][a], g0 = l.v[2][c], g1 = u.v[2][c];
          pr.r[i + a][c - a] += h * (f0 * g0 / 3.0 + (f0 * g1 + f1 * g0) / 6.0 + f1 * g1 / 3.0);
        }
      }
    }
  } else {
    // S''' is quadratic on each interval: three-point Gauss-Legendre
    // integrates the quartic products exactly.
    const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
    const double gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    for (std::size_t i = 0; i < n; ++i) {
      const double h = x[i + 1] - x[i], mid = 0.5 * (x[i] + x[i + 1]);
      for (int q = 0; q < 3; ++q) {
        const BasisAt<5, 3> b = basis_at<5, 3>(pr.t, i + 5, mid + 0.5 * h * gx[q]);
        const double wq = 0.5 * h * gw[q];
        for (std::size_t a = 0; a <= 5; ++a) {
          for (std::size_t c = a; c <= 5; ++c) pr.r[i + a][c - a] += wq * b.v[3][a] * b.v[3][c];
        }
      }
    }
  }
  return pr;
}

template <int P>
double band_at(const Banded<P>& m, std::size_t i, std::size_t j) {
  if (i > j) std::swap(i, j);
  return j - i <= static_cast<std::size_t>(P) ? m[i][j - i] : 0.0;
}

// The coefficients at a given lambda (fixed ones included) and their chi2.
struct RestPass {
  std::vector<double> alpha;
  double chi2 = 0.0;
};

template <int P>
RestPass rest_solve(const RestProblem<P>& pr, double lambda) {
  constexpr std::size_t kBand = P;
  const std::size_t m = pr.n + P;
  const std::size_t lo = 3, hi = m - 3;  // free coefficients lo..hi-1
  const std::size_t nf = hi - lo;
  // (G + lambda R) z = rhs over the free coefficients, banded, in the order
  // of the band solver this fit was written with (SumOrder::outward).
  EnvelopeLdlt a(pr.band, SumOrder::outward);
  std::vector<double> z(nf);
  for (std::size_t i = 0; i < nf; ++i) {
    const std::size_t gi = lo + i;
    double rhs = pr.gy[gi];
    for (std::size_t j = gi >= kBand ? gi - kBand : 0; j <= std::min(gi + kBand, m - 1); ++j) {
      if (std::isnan(pr.fixed[j])) continue;
      rhs -= (band_at<P>(pr.g, gi, j) + lambda * band_at<P>(pr.r, gi, j)) * pr.fixed[j];
    }
    z[i] = rhs;
    for (std::size_t j = pr.band.first(i); j < i; ++j) {
      a(i, j) = band_at<P>(pr.g, gi, lo + j) + lambda * band_at<P>(pr.r, gi, lo + j);
    }
    a(i, i) = pr.g[gi][0] + lambda * pr.r[gi][0];
  }
  a.factor();
  a.solve(z);
  RestPass pass;
  pass.alpha = pr.fixed;
  for (std::size_t i = 0; i < nf; ++i) pass.alpha[lo + i] = z[i];
  for (std::size_t k = 0; k <= pr.n; ++k) {
    double s = 0.0;
    for (std::size_t a = 0; a <= kBand; ++a) s += pr.row[k][a] * pass.alpha[pr.row_first[k] + a];
    pass.chi2 += pr.w[k] * (s - pr.y[k]) * (s - pr.y[k]);
  }
  return pass;
}

// lambda with chi2(lambda) = SM: chi2 increases with lambda; bracket in
// log lambda, then the Illinois variant of regula falsi on log chi2, which
// keeps the bracket and converges superlinearly. Stops when chi2 is SM to
// 1e-12 relative or the bracket is a few roundings of log lambda wide.
template <int P>
double rest_lambda(const RestProblem<P>& pr, double sm, RestPass& pass, int& iterations) {
  iterations = 0;
  pass = rest_solve(pr, 0.0);
  if (!(pass.chi2 < sm)) return 0.0;  // SM at or below what the space allows
  double tg = 0.0, tr = 0.0;
  for (std::size_t j = 3; j < pr.n + P - 3; ++j) {
    tg += pr.g[j][0];
    tr += pr.r[j][0];
  }
  constexpr double kStep = 100.0, kRange = 1e40;  // bracket search: factor and reach
  const double scale = tg / tr;
  double mu_lo = std::log(scale), mu_hi = mu_lo;
  RestPass p_hi = rest_solve(pr, scale), p_lo = pass;
  double g_lo = -1.0, g_hi = std::log(p_hi.chi2 / sm);
  bool have_lo = false;
  while (g_hi < 0.0) {  // raise lambda until chi2 passes SM
    mu_lo = mu_hi, p_lo = p_hi, g_lo = g_hi, have_lo = true;
    mu_hi += std::log(kStep);
    if (mu_hi > std::log(scale * kRange)) {
      pass = p_lo;  // SM above the least-curvature spline's chi2
      return std::exp(mu_lo);
    }
    p_hi = rest_solve(pr, std::exp(mu_hi));
    g_hi = std::log(p_hi.chi2 / sm);
    ++iterations;
  }
  while (!have_lo) {  // lower lambda until chi2 is below SM
    mu_lo -= std::log(kStep);
    p_lo = rest_solve(pr, std::exp(mu_lo));
    g_lo = std::log(p_lo.chi2 / sm);
    ++iterations;
    if (g_lo < 0.0) have_lo = true;
    else mu_hi = mu_lo, p_hi = p_lo, g_hi = g_lo;
    if (mu_lo < std::log(scale / kRange)) {
      pass = p_lo;
      return std::exp(mu_lo);
    }
  }
  constexpr int kMaxIterations = 200;
  int side = 0;
  while (iterations < kMaxIterations) {
    const double mu = (mu_lo * g_hi - mu_hi * g_lo) / (g_hi - g_lo);
    if (!(mu > mu_lo && mu < mu_hi)) break;  // the bracket is rounding-wide
    RestPass p = rest_solve(pr, std::exp(mu));
    const double g = std::log(p.chi2 / sm);
    ++iterations;
    if (std::abs(g) <= 1e-12) {
      pass = std::move(p);
      return std::exp(mu);
    }
    if (g < 0.0) {
      mu_lo = mu, p_lo = std::move(p), g_lo = g;
      if (side == -1) g_hi *= 0.5;
      side = -1;
    } else {
      mu_hi = mu, p_hi = std::move(p), g_hi = g;
      if (side == 1) g_lo *= 0.5;
      side = 1;
    }
  }
  const bool take_lo = std::abs(std::log(p_lo.chi2 / sm)) <= std::abs(std::log(p_hi.chi2 / sm));
  pass = take_lo ? p_lo : p_hi;
  return std::exp(take_lo ? mu_lo : mu_hi);
}
// The checks both rest-to-rest fits make, with InputError naming `what`.
void validate_rest(const char* what, std::span<const double> x, std::span<const double> y,
                   std::span<const double> dy, double sm, double start_level, double end_level) {
  validate(x, y, dy, sm);
  constexpr std::size_t kMinRestKnots = 6;  // three fixed coefficients at each end, and some free
  if (x.size() < kMinRestKnots) {
    throw_input_error(std::string(what) + " x", "at least 6 points", std::to_string(x.size()));
  }
  if (!std::isfinite(start_level) || !std::isfinite(end_level)) {
    throw_input_error(std::string(what) + " levels", "finite numbers",
                      format_number(start_level) + ", " + format_number(end_level));
  }
}

// A rest-to-rest fit of degree P: the problem, the final pass, lambda.
template <int P>
struct RestFit {
  RestProblem<P> pr;
  RestPass pass;
  double lambda = 0.0;
  int iterations = 0;
};

template <int P>
RestFit<P> rest_fit(const char* what, std::span<const double> x, std::span<const double> y, std::span<const double> dy,
                    double sm, double start_level, double end_level) {
  validate_rest(what, x, y, dy, sm, start_level, end_level);
  RestFit<P> f{make_rest_problem<P>(x, y, dy, start_level, end_level), {}, 0.0, 0};
  f.lambda = rest_lambda(f.pr, sm, f.pass, f.iterations);
  return f;
}
}  // namespace

SmoothingSpline SmoothingSpline::fit_at_rest(std::span<const double> x, std::span<const double> y,
                                             std::span<const double> dy, double sm, double start_level,
                                             double end_level) {
  const RestFit<3> fit = rest_fit<3>("rest-to-rest smoothing spline", x, y, dy, sm, start_level, end_level);
  const RestProblem<3>& pr = fit.pr;
  const RestPass& pass = fit.pass;
  const std::size_t n = pr.n;
  SmoothingSpline s;
  s.x_.assign(x.begin(), x.end());
  s.a_.assign(n + 1, 0.0);
  s.b_.assign(n + 1, 0.0);
  s.c_.assign(n + 1, 0.0);
  s.d_.assign(n + 1, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    const BasisAt<3, 2> b = cubic_basis_at(pr.t, i + 3, x[i]);
    for (std::size_t a = 0; a < 4; ++a) {
      const double alpha = pass.alpha[i + a];
      s.a_[i] += b.v[0][a] * alpha;
      s.b_[i] += b.v[1][a] * alpha;
      s.c_[i] += 0.5 * b.v[2][a] * alpha;
    }
  }
  // The ends are at rest by construction; set them so to the bit.
  s.a_[0] = start_level;
  s.a_[n] = end_level;
  for (std::size_t i = 0; i < n; ++i) s.d_[i] = (s.c_[i + 1] - s.c_[i]) / (3.0 * (x[i + 1] - x[i]));
  s.sm_ = sm;
  s.p_ = 2.0 * fit.lambda;  // S minimises chi2 + (p/2) Int S''^2, as for fit()
  s.iterations_ = fit.iterations;
  s.constraint_sum_ = pass.chi2;
  return s;
}

SmoothingSpline SmoothingSpline::fit_quintic_at_rest(std::span<const double> x, std::span<const double> y,
                                                     std::span<const double> dy, double sm, double start_level,
                                                     double end_level) {
  const RestFit<5> fit = rest_fit<5>("rest-to-rest quintic smoothing spline", x, y, dy, sm, start_level, end_level);
  const RestProblem<5>& pr = fit.pr;
  const RestPass& pass = fit.pass;
  const std::size_t n = pr.n;
  SmoothingSpline s;
  s.x_.assign(x.begin(), x.end());
  for (auto* v : {&s.a_, &s.b_, &s.c_, &s.d_, &s.e_, &s.f_}) v->assign(n + 1, 0.0);
  // The Taylor coefficients of each interval's quintic at its left knot.
  for (std::size_t i = 0; i < n; ++i) {
    const BasisAt<5, 5> b = basis_at<5, 5>(pr.t, i + 5, x[i]);
    double deriv[6] = {};
    for (std::size_t k = 0; k <= 5; ++k) {
      for (std::size_t a = 0; a <= 5; ++a) deriv[k] += b.v[k][a] * pass.alpha[i + a];
    }
    s.a_[i] = deriv[0];
    s.b_[i] = deriv[1];
    s.c_[i] = deriv[2] / 2.0;
    s.d_[i] = deriv[3] / 6.0;
    s.e_[i] = deriv[4] / 24.0;
    s.f_[i] = deriv[5] / 120.0;
  }
  // The ends are at rest by construction; set them so to the bit (entry n:
  // the end level held beyond x_n).
  s.a_[0] = start_level;
  s.b_[0] = s.c_[0] = 0.0;
  s.a_[n] = end_level;
  s.sm_ = sm;
  s.p_ = 2.0 * fit.lambda;  // S minimises chi2 + (p/2) Int S'''^2
  s.iterations_ = fit.iterations;
  s.constraint_sum_ = pass.chi2;
  return s;
}

}  // namespace coscad
