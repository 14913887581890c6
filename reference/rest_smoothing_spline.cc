// The rest-to-rest smoothing spline (SmoothingSpline::fit_at_rest): the
// B-spline basis, the banded system and the secant on the multiplier.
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

constexpr int kBand = 3;  // half bandwidth of G and R

// Values and first two derivatives of B_{s-3}..B_s, the cubic B-splines
// that are non-zero on [t_s, t_{s+1}], at x in that interval: de Boor's
// recurrence with derivatives (Piegl and Tiller, The NURBS Book, A2.3).
struct BasisAt {
  double v[3][4];  // v[k][r]: k-th derivative of B_{s-3+r}
};

BasisAt cubic_basis_at(const std::vector<double>& t, std::size_t s, double x) {
  constexpr int p = 3;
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
  BasisAt out{};
  for (int j = 0; j <= p; ++j) out.v[0][j] = ndu[j][p];
  double a[2][p + 1] = {};
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= 2; ++k) {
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
  for (int k = 1; k <= 2; ++k) {
    for (int j = 0; j <= p; ++j) out.v[k][j] *= factor;
    factor *= p - k;
  }
  return out;
}

// Symmetric banded matrix, row i holding M(i, i + o), o = 0..kBand.
using Banded = std::vector<std::array<double, kBand + 1>>;

struct RestProblem {
  std::size_t n;                 // intervals; n + 3 basis functions
  std::vector<double> t;         // extended knot vector
  std::vector<std::array<double, 4>> row;  // B_{k..k+3}(x_k) (k = n: B_{n-1..n+2})
  std::vector<std::size_t> row_first;      // index of the first of those four
  std::vector<double> w, y;
  Banded g, r;                   // over all n + 3 coefficients
  std::vector<double> gy;        // B^T W y
  std::vector<double> fixed;     // the level of each fixed coefficient (NaN: free)
  EnvelopeProfile band;          // G + lambda R's over the free coefficients
};

RestProblem make_rest_problem(std::span<const double> x, std::span<const double> y,
                              std::span<const double> dy, double start_level, double end_level) {
  RestProblem pr;
  const std::size_t n = x.size() - 1;
  pr.n = n;
  pr.band = EnvelopeProfile::band(n - 3, kBand);
  const double h0 = x[1] - x[0], h1 = x[n] - x[n - 1];
  pr.t.resize(n + 7);
  for (std::size_t k = 0; k <= n; ++k) pr.t[k + 3] = x[k];
  for (std::size_t k = 1; k <= 3; ++k) {
    pr.t[3 - k] = x[0] - static_cast<double>(k) * h0;
    pr.t[n + 3 + k] = x[n] + static_cast<double>(k) * h1;
  }
  const std::size_t m = n + 3;
  pr.g.assign(m, {0, 0, 0, 0});
  pr.r.assign(m, {0, 0, 0, 0});
  pr.gy.assign(m, 0.0);
  pr.fixed.assign(m, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t j = 0; j < 3; ++j) {
    pr.fixed[j] = start_level;
    pr.fixed[n + j] = end_level;
  }
  pr.y.assign(y.begin(), y.end());
  for (std::size_t k = 0; k <= n; ++k) {
    const std::size_t span = k < n ? k + 3 : n + 2;
    const BasisAt b = cubic_basis_at(pr.t, span, x[k]);
    const std::size_t first = span - 3;
    pr.row.push_back({b.v[0][0], b.v[0][1], b.v[0][2], b.v[0][3]});
    pr.row_first.push_back(first);
    const double w = 1.0 / (dy[k] * dy[k]);
    pr.w.push_back(w);
    for (std::size_t a = 0; a < 4; ++a) {
      pr.gy[first + a] += w * b.v[0][a] * y[k];
      for (std::size_t c = a; c < 4; ++c) pr.g[first + a][c - a] += w * b.v[0][a] * b.v[0][c];
    }
  }
  // S'' is linear on each interval: Int f g over it is exact from the ends.
  for (std::size_t i = 0; i < n; ++i) {
    const BasisAt l = cubic_basis_at(pr.t, i + 3, x[i]);
    const BasisAt u = cubic_basis_at(pr.t, i + 3, x[i + 1]);
    const double h = x[i + 1] - x[i];
    for (std::size_t a = 0; a < 4; ++a) {
      for (std::size_t c = a; c < 4; ++c) {
        const double f0 = l.v[2][a], f1 = u.v[2][a], g0 = l.v[2][c], g1 = u.v[2][c];
        pr.r[i + a][c - a] += h * (f0 * g0 / 3.0 + (f0 * g1 + f1 * g0) / 6.0 + f1 * g1 / 3.0);
      }
    }
  }
  return pr;
}

double band_at(const Banded& m, std::size_t i, std::size_t j) {
  if (i > j) std::swap(i, j);
  return j - i <= kBand ? m[i][j - i] : 0.0;
}

// The coefficients at a given lambda (fixed ones included) and their chi2.
struct RestPass {
  std::vector<double> alpha;
  double chi2 = 0.0;
};

RestPass rest_solve(const RestProblem& pr, double lambda) {
  const std::size_t m = pr.n + 3;
  const std::size_t lo = 3, hi = pr.n;  // free coefficients lo..hi-1
  const std::size_t nf = hi - lo;
  // (G + lambda R) z = rhs over the free coefficients, banded, in the order
  // of the band solver this fit was written with (SumOrder::outward).
  EnvelopeLdlt a(pr.band, SumOrder::outward);
  std::vector<double> z(nf);
  for (std::size_t i = 0; i < nf; ++i) {
    const std::size_t gi = lo + i;
    double rhs = pr.gy[gi];
    for (std::size_t j = gi - kBand; j <= std::min(gi + kBand, m - 1); ++j) {  // gi >= 3 = kBand
      if (std::isnan(pr.fixed[j])) continue;
      rhs -= (band_at(pr.g, gi, j) + lambda * band_at(pr.r, gi, j)) * pr.fixed[j];
    }
    z[i] = rhs;
    for (std::size_t j = pr.band.first(i); j < i; ++j) {
      a(i, j) = band_at(pr.g, gi, lo + j) + lambda * band_at(pr.r, gi, lo + j);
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
    for (std::size_t a = 0; a < 4; ++a) s += pr.row[k][a] * pass.alpha[pr.row_first[k] + a];
    pass.chi2 += pr.w[k] * (s - pr.y[k]) * (s - pr.y[k]);
  }
  return pass;
}

// lambda with chi2(lambda) = SM: chi2 increases with lambda; bracket in
// log lambda, then the Illinois variant of regula falsi on log chi2, which
// keeps the bracket and converges superlinearly. Stops when chi2 is SM to
// 1e-12 relative or the bracket is a few roundings of log lambda wide.
double rest_lambda(const RestProblem& pr, double sm, RestPass& pass, int& iterations) {
  iterations = 0;
  pass = rest_solve(pr, 0.0);
  if (!(pass.chi2 < sm)) return 0.0;  // SM at or below what the space allows
  double tg = 0.0, tr = 0.0;
  for (std::size_t j = 3; j < pr.n; ++j) {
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
}  // namespace

SmoothingSpline SmoothingSpline::fit_at_rest(std::span<const double> x, std::span<const double> y,
                                             std::span<const double> dy, double sm, double start_level,
                                             double end_level) {
  validate(x, y, dy, sm);
  constexpr std::size_t kMinRestKnots = 6;  // three fixed coefficients at each end, and some free
  if (x.size() < kMinRestKnots) {
    throw_input_error("rest-to-rest smoothing spline x", "at least 6 points", std::to_string(x.size()));
  }
  if (!std::isfinite(start_level) || !std::isfinite(end_level)) {
    throw_input_error("rest-to-rest smoothing spline levels", "finite numbers",
                      format_number(start_level) + ", " + format_number(end_level));
  }
  const RestProblem pr = make_rest_problem(x, y, dy, start_level, end_level);
  RestPass pass;
  int iterations = 0;
  const double lambda = rest_lambda(pr, sm, pass, iterations);
  const std::size_t n = pr.n;
  SmoothingSpline s;
  s.x_.assign(x.begin(), x.end());
  s.a_.assign(n + 1, 0.0);
  s.b_.assign(n + 1, 0.0);
  s.c_.assign(n + 1, 0.0);
  s.d_.assign(n + 1, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    const BasisAt b = cubic_basis_at(pr.t, i + 3, x[i]);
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
  s.p_ = 2.0 * lambda;  // S minimises chi2 + (p/2) Int S''^2, as for fit()
  s.iterations_ = iterations;
  s.constraint_sum_ = pass.chi2;
  return s;
}

}  // namespace coscad
