#include "reference/smoothing_spline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "reference/input_error.h"

namespace coscad {

namespace {

// All work vectors are indexed by knot, 0..n, with one zero entry beyond x_n.
// The unknowns of the pentadiagonal system sit at the interior knots 1..n-1;
// entries 0 and n stay zero, which is how c_0 = c_n = 0 enters without
// special cases.

// Symmetric pentadiagonal matrix by diagonals: M(i,i), M(i,i+1), M(i,i+2).
struct Pentadiagonal {
  std::vector<double> d0, d1, d2;
};

// M = L diag(pivot) L^T, L unit lower with l1[i] = L(i+1,i), l2[i] = L(i+2,i).
struct LdltFactor {
  std::vector<double> pivot, l1, l2;
};

// The parts of Reinsch's system that do not depend on p.
struct Problem {
  std::size_t n;            // number of intervals
  std::vector<double> h;    // h_i = x_{i+1} - x_i, i < n
  std::vector<double> dy2;  // dy_i^2
  std::vector<double> qty;  // Q^T y
  Pentadiagonal t;          // T (tridiagonal: d2 = 0)
  Pentadiagonal b;          // Q^T D^2 Q
};

// One pass of the iteration at a given p.
struct Pass {
  std::vector<double> c;  // solution of (p Q^T D^2 Q + T) c = Q^T y
  std::vector<double> v;  // D^2 Q c, so a = y - p v
  double e = 0.0;         // ||D Q c||^2, F(p) = p^2 e
  double f = 0.0;         // F(p)
  bool finite = true;     // false once p Q^T D^2 Q overflows
  LdltFactor factor;
};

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

LdltFactor factor(const Problem& pr, double p) {
  const std::size_t n = pr.n;
  LdltFactor L{std::vector<double>(n + 2, 0.0), std::vector<double>(n + 2, 0.0),
               std::vector<double>(n + 2, 0.0)};
  for (std::size_t i = 1; i < n; ++i) {
    const double m0 = p * pr.b.d0[i] + pr.t.d0[i];
    const double m1 = p * pr.b.d1[i] + pr.t.d1[i];
    const double m2 = p * pr.b.d2[i];
    const double back2 = i >= 2 ? L.l2[i - 2] * L.l2[i - 2] * L.pivot[i - 2] : 0.0;
    L.pivot[i] = m0 - L.l1[i - 1] * L.l1[i - 1] * L.pivot[i - 1] - back2;
    L.l1[i] = (m1 - L.l1[i - 1] * L.pivot[i - 1] * L.l2[i - 1]) / L.pivot[i];
    L.l2[i] = m2 / L.pivot[i];
  }
  return L;
}

// z <- L^{-1} z over the interior.
void forward_substitute(const LdltFactor& L, std::size_t n, std::vector<double>& z) {
  for (std::size_t i = 1; i < n; ++i) {
    z[i] -= L.l1[i - 1] * z[i - 1] + (i >= 2 ? L.l2[i - 2] * z[i - 2] : 0.0);
  }
}

Pass solve(const Problem& pr, double p) {
  const std::size_t n = pr.n;
  Pass pass;
  pass.factor = factor(pr, p);
  const LdltFactor& L = pass.factor;
  pass.c = pr.qty;
  forward_substitute(L, n, pass.c);
  for (std::size_t i = n - 1; i >= 1; --i) {
    pass.c[i] = pass.c[i] / L.pivot[i] - L.l1[i] * pass.c[i + 1] - L.l2[i] * pass.c[i + 2];
  }
  pass.c[0] = pass.c[n] = pass.c[n + 1] = 0.0;

  const std::vector<double> qc = q_times(pr, pass.c);
  pass.v.assign(n + 2, 0.0);
  for (std::size_t k = 0; k <= n; ++k) {
    pass.v[k] = pr.dy2[k] * qc[k];
    pass.e += pass.v[k] * qc[k];
  }
  pass.f = p * (p * pass.e);  // this order cannot overflow when p is huge and e tiny
  pass.finite = std::isfinite(pass.f) &&
                std::all_of(L.pivot.begin() + 1, L.pivot.begin() + static_cast<std::ptrdiff_t>(n),
                            [](double d) { return std::isfinite(d) && d > 0.0; });
  return pass;
}

// g = w^T M^{-1} w with w = Q^T D^2 Q c = Q^T v: since dc/dp = -M^{-1} w,
// de/dp = -2 g and dF/dp = 2 p (e - p g). One forward substitution with the
// factor already at hand.
double derivative_term(const Problem& pr, const Pass& pass) {
  std::vector<double> w = q_transpose_times(pr, pass.v);
  forward_substitute(pass.factor, pr.n, w);
  double g = 0.0;
  for (std::size_t i = 1; i < pr.n; ++i) g += w[i] * w[i] / pass.factor.pivot[i];
  return g;
}

std::string indexed(const char* name, std::size_t i) {
  return std::string("smoothing spline ") + name + "[" + std::to_string(i) + "]";
}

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


// ---- Periodic variant -------------------------------------------------
// The same problem on a circle: knots x_0 < ... < x_{n-1} < x_0 + P, every
// index taken modulo n, h_{n-1} = x_0 + P - x_{n-1}. Q and T become cyclic
// (Q is then symmetric), c has no end conditions, and M = p Q D^2 Q + T is
// cyclic pentadiagonal. Its LDL^T factor keeps the band except in the last
// two rows, which fill in (the corner entries): an envelope factorisation
// stores each row from its first non-zero column, O(n) work and storage.

struct CyclicProblem {
  std::size_t n;            // knots in one period = intervals
  std::vector<double> h;    // h_i, i < n, the last one across the wrap
  std::vector<double> dy2;
  std::vector<double> qy;   // Q y
  std::vector<std::array<double, 5>> t, b;  // row i: offsets -2..2 of T and Q D^2 Q
};

// L unit lower triangular by rows: row i holds columns first[i]..i-1.
struct EnvelopeFactor {
  std::vector<std::size_t> first;
  std::vector<std::vector<double>> row;
  std::vector<double> pivot;
};

struct CyclicPass {
  std::vector<double> c, v;
  double e = 0.0, f = 0.0;
  bool finite = true;
  EnvelopeFactor factor;
};

std::vector<double> cyclic_q_times(const CyclicProblem& pr, const std::vector<double>& z) {
  const std::size_t n = pr.n;
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t next = (i + 1) % n, prev = (i + n - 1) % n;
    r[i] = (z[next] - z[i]) / pr.h[i] - (z[i] - z[prev]) / pr.h[prev];
  }
  return r;
}

CyclicProblem make_cyclic_problem(std::span<const double> x, std::span<const double> y,
                                  std::span<const double> dy, double period) {
  CyclicProblem pr;
  const std::size_t n = x.size();
  pr.n = n;
  pr.h.resize(n);
  for (std::size_t i = 0; i + 1 < n; ++i) pr.h[i] = x[i + 1] - x[i];
  pr.h[n - 1] = x[0] + period - x[n - 1];
  pr.dy2.resize(n);
  for (std::size_t i = 0; i < n; ++i) pr.dy2[i] = dy[i] * dy[i];
  pr.qy = cyclic_q_times(pr, std::vector<double>(y.begin(), y.end()));
  pr.t.assign(n, {0, 0, 0, 0, 0});
  pr.b.assign(n, {0, 0, 0, 0, 0});
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t prev = (i + n - 1) % n;
    pr.t[i][2] = 2.0 * (pr.h[prev] + pr.h[i]) / 3.0;
    pr.t[i][3] = pr.h[i] / 3.0;
    pr.t[i][1] = pr.h[prev] / 3.0;
  }
  // Q D^2 Q = sum_k dy_k^2 q_k q_k^T, q_k row k of Q: columns k-1, k, k+1.
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t prev = (k + n - 1) % n;
    const double q[3] = {1.0 / pr.h[prev], -(1.0 / pr.h[prev] + 1.0 / pr.h[k]), 1.0 / pr.h[k]};
    for (int a = 0; a < 3; ++a) {
      for (int bb = 0; bb < 3; ++bb) {
        const std::size_t row = (k + n + static_cast<std::size_t>(a) - 1) % n;
        pr.b[row][static_cast<std::size_t>(bb - a + 2)] += pr.dy2[k] * q[a] * q[bb];
      }
    }
  }
  return pr;
}

EnvelopeFactor cyclic_factor(const CyclicProblem& pr, double p) {
  const std::size_t n = pr.n;
  EnvelopeFactor L;
  L.first.resize(n);
  L.row.resize(n);
  L.pivot.resize(n);
  // Row i's entries of the lower triangle: offsets -1, -2 and, for the last
  // two rows, the wrapped +2, +1 entries at columns 0, 1.
  for (std::size_t i = 0; i < n; ++i) {
    L.first[i] = i + 2 >= n ? 0 : (i >= 2 ? i - 2 : 0);
    std::vector<double>& r = L.row[i];
    r.assign(i - L.first[i] + 1, 0.0);  // columns first..i, the diagonal last
    for (int off = -2; off <= 2; ++off) {
      const std::size_t col = (i + n + static_cast<std::size_t>(off + 2) - 2) % n;
      if (col > i) continue;
      const std::size_t o = static_cast<std::size_t>(off + 2);
      r[col - L.first[i]] += p * pr.b[i][o] + pr.t[i][o];
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double>& r = L.row[i];
    const std::size_t fi = L.first[i];
    for (std::size_t j = fi; j < i; ++j) {
      const std::size_t fj = L.first[j];
      double sum = r[j - fi];
      for (std::size_t k = std::max(fi, fj); k < j; ++k) sum -= r[k - fi] * L.pivot[k] * L.row[j][k - fj];
      r[j - fi] = sum / L.pivot[j];
    }
    double d = r[i - fi];
    for (std::size_t k = fi; k < i; ++k) d -= r[k - fi] * r[k - fi] * L.pivot[k];
    L.pivot[i] = d;
    r.pop_back();  // the diagonal now lives in pivot
  }
  return L;
}

void envelope_forward(const EnvelopeFactor& L, std::vector<double>& z) {
  for (std::size_t i = 0; i < z.size(); ++i) {
    for (std::size_t j = L.first[i]; j < i; ++j) z[i] -= L.row[i][j - L.first[i]] * z[j];
  }
}

CyclicPass cyclic_solve(const CyclicProblem& pr, double p) {
  const std::size_t n = pr.n;
  CyclicPass pass;
  pass.factor = cyclic_factor(pr, p);
  const EnvelopeFactor& L = pass.factor;
  pass.c = pr.qy;
  envelope_forward(L, pass.c);
  for (std::size_t i = 0; i < n; ++i) pass.c[i] /= L.pivot[i];
  for (std::size_t i = n; i-- > 0;) {
    for (std::size_t j = L.first[i]; j < i; ++j) pass.c[j] -= L.row[i][j - L.first[i]] * pass.c[i];
  }
  const std::vector<double> qc = cyclic_q_times(pr, pass.c);
  pass.v.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    pass.v[k] = pr.dy2[k] * qc[k];
    pass.e += pass.v[k] * qc[k];
  }
  pass.f = p * (p * pass.e);
  pass.finite = std::isfinite(pass.f) &&
                std::all_of(L.pivot.begin(), L.pivot.end(), [](double d) { return std::isfinite(d) && d > 0.0; });
  return pass;
}

double cyclic_derivative_term(const CyclicProblem& pr, const CyclicPass& pass) {
  std::vector<double> w = cyclic_q_times(pr, pass.v);
  envelope_forward(pass.factor, w);
  double g = 0.0;
  for (std::size_t i = 0; i < pr.n; ++i) g += w[i] * w[i] / pass.factor.pivot[i];
  return g;
}


// ---- Rest-to-rest variant ---------------------------------------------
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
};

RestProblem make_rest_problem(std::span<const double> x, std::span<const double> y,
                              std::span<const double> dy, double start_level, double end_level) {
  RestProblem pr;
  const std::size_t n = x.size() - 1;
  pr.n = n;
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
  // Banded LDL^T of (G + lambda R) over the free coefficients.
  std::vector<std::array<double, kBand + 1>> l(nf, {0, 0, 0, 0});  // l[i][o] = L(i, i - o)
  std::vector<double> pivot(nf), z(nf);
  for (std::size_t i = 0; i < nf; ++i) {
    const std::size_t gi = lo + i;
    double rhs = pr.gy[gi];
    for (std::size_t j = gi - kBand; j <= std::min(gi + kBand, m - 1); ++j) {  // gi >= 3 = kBand
      if (std::isnan(pr.fixed[j])) continue;
      rhs -= (band_at(pr.g, gi, j) + lambda * band_at(pr.r, gi, j)) * pr.fixed[j];
    }
    z[i] = rhs;
    for (std::size_t o = std::min<std::size_t>(kBand, i); o >= 1; --o) {
      const std::size_t j = i - o;
      double sum = band_at(pr.g, gi, lo + j) + lambda * band_at(pr.r, gi, lo + j);
      for (std::size_t k = (i > kBand ? i - kBand : 0); k < j; ++k) {
        if (j - k > kBand) continue;
        sum -= l[i][i - k] * pivot[k] * l[j][j - k];
      }
      l[i][o] = sum / pivot[j];
    }
    double d = pr.g[gi][0] + lambda * pr.r[gi][0];
    for (std::size_t o = 1; o <= std::min<std::size_t>(kBand, i); ++o) d -= l[i][o] * l[i][o] * pivot[i - o];
    pivot[i] = d;
  }
  for (std::size_t i = 0; i < nf; ++i) {
    for (std::size_t o = 1; o <= std::min<std::size_t>(kBand, i); ++o) z[i] -= l[i][o] * z[i - o];
  }
  for (std::size_t i = 0; i < nf; ++i) z[i] /= pivot[i];
  for (std::size_t i = nf; i-- > 0;) {
    for (std::size_t o = 1; o <= kBand && i + o < nf; ++o) z[i] -= l[i + o][o] * z[i + o];
  }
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

SmoothingSpline SmoothingSpline::fit_periodic(std::span<const double> x, std::span<const double> y,
                                              std::span<const double> dy, double sm, double period) {
  validate(x, y, dy, sm);
  constexpr std::size_t kMinPeriodicKnots = 6;  // the cyclic band must not overlap itself
  if (x.size() < kMinPeriodicKnots) {
    throw_input_error("periodic smoothing spline x", "at least 6 points", std::to_string(x.size()));
  }
  if (!(std::isfinite(period) && x.back() < x.front() + period)) {
    throw_input_error("periodic smoothing spline period",
                      "a period longer than x[n-1] - x[0] = " + format_number(x.back() - x.front()),
                      format_number(period));
  }
  const CyclicProblem pr = make_cyclic_problem(x, y, dy, period);
  const std::size_t n = pr.n;
  double p = 0.0;
  int iterations = 0;
  const CyclicPass pass = iterate_on_p<CyclicPass>(
      sm, [&](double q) { return cyclic_solve(pr, q); },
      [&](const CyclicPass& ps) { return cyclic_derivative_term(pr, ps); }, p, iterations);
  SmoothingSpline s;
  s.x_.assign(x.begin(), x.end());
  s.x_.push_back(x.front() + period);
  s.a_.resize(n + 1);
  s.b_.resize(n + 1);
  s.c_.resize(n + 1);
  s.d_.resize(n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    s.a_[i] = y[i] - p * pass.v[i];
    s.c_[i] = pass.c[i];
  }
  s.a_[n] = s.a_[0];
  s.c_[n] = s.c_[0];
  for (std::size_t i = 0; i < n; ++i) {
    const double h = pr.h[i];
    s.d_[i] = (s.c_[i + 1] - s.c_[i]) / (3.0 * h);
    s.b_[i] = (s.a_[i + 1] - s.a_[i]) / h - (s.c_[i] + s.d_[i] * h) * h;
  }
  s.b_[n] = s.b_[0];
  s.d_[n] = s.d_[0];
  s.period_ = period;
  s.sm_ = sm;
  s.p_ = p;
  s.iterations_ = iterations;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = (s.a_[i] - y[i]) / dy[i];
    s.constraint_sum_ += r * r;
  }
  return s;
}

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
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) - 1;
  const double t = x - x_[i];
  return {a_[i] + t * (b_[i] + t * (c_[i] + t * d_[i])),
          b_[i] + t * (2.0 * c_[i] + 3.0 * t * d_[i]),
          2.0 * c_[i] + 6.0 * t * d_[i]};
}

}  // namespace coscad

namespace coscad {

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
