// Reinsch smoothing spline (thesis 4.24-4.28): interpolation against a dense
// natural-spline solver, the constraint, the least-squares-line limit,
// agreement with a dense penalised least-squares formulation at the same p,
// exact reproduction of lines and natural splines, continuity and end
// conditions, bad input, and a case shaped like the thesis's machined lift.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "reference/banded_ldlt.h"
#include "reference/input_error.h"
#include "reference/smoothing_spline.h"

using namespace coscad;

namespace {

using Vector = std::vector<double>;

struct Data {
  Vector x, y, dy;
};

// Unequally spaced data, h_i = 0.1 + 0.4 (1 + sin 1.3 i) in 0.1..0.9, of
// y = sin x + x/2 plus N(0, dy_i) noise, dy_i = 0.1 (2 + cos x) in 0.1..0.3.
constexpr int kUnequalPoints = 41;
constexpr std::uint64_t kUnequalSeed = 12345;
Data noisy_unequal_data() {
  Data d;
  std::mt19937_64 rng(kUnequalSeed);
  std::normal_distribution<double> unit(0.0, 1.0);
  double x = 0.0;
  for (int i = 0; i < kUnequalPoints; ++i) {
    d.x.push_back(x);
    d.dy.push_back(0.1 * (2.0 + std::cos(x)));
    d.y.push_back(std::sin(x) + 0.5 * x + d.dy.back() * unit(rng));
    x += 0.1 + 0.4 * (1.0 + std::sin(1.3 * i));
  }
  return d;
}

// y_i = 100 (i/8)^2 -+ 1 at x_i = i, dy = 1: a smooth trend plus a zigzag only
// a rough spline can follow. Newton for sqrt(F(p)) = sqrt(SM) (Reinsch's
// procedure) steps past the root here; the ALGOL stopping rule accepts
// F = 45.4 for SM = 40.
constexpr int kZigzagPoints = 9;
constexpr double kZigzagSm = 40.0;
Data trend_plus_zigzag() {
  Data d;
  for (int i = 0; i < kZigzagPoints; ++i) {
    const double t = static_cast<double>(i) / (kZigzagPoints - 1);
    d.x.push_back(i);
    d.y.push_back(100.0 * t * t + (i % 2 == 0 ? -1.0 : 1.0));
    d.dy.push_back(1.0);
  }
  return d;
}

// Machined-lift error as the thesis smooths it: 2-degree steps over one
// revolution, noise of the measuring sd, lift held tight on the dwells.
constexpr int kThesisPoints = 181;
constexpr double kThesisStepDeg = 2.0;
constexpr double kFlankSd = 0.762e-6;  // m, rise/return
constexpr double kDwellSd = 0.020e-6;  // m
constexpr double kThesisSm = 35.0;
constexpr std::uint64_t kThesisSeed = 1983;
constexpr std::array<std::array<double, 2>, 3> kDwellsDeg{{{0, 30}, {150, 210}, {330, 360}}};
Data thesis_like_data() {
  Data d;
  std::mt19937_64 rng(kThesisSeed);
  std::normal_distribution<double> noise(0.0, kFlankSd);
  for (int i = 0; i < kThesisPoints; ++i) {
    const double deg = kThesisStepDeg * i;
    const bool dwell = std::any_of(kDwellsDeg.begin(), kDwellsDeg.end(),
                                   [&](const auto& r) { return r[0] <= deg && deg <= r[1]; });
    d.x.push_back(deg);
    d.y.push_back(noise(rng));
    d.dy.push_back(dwell ? kDwellSd : kFlankSd);
  }
  return d;
}

// A natural cubic spline held as knot values and knot second derivatives and
// evaluated in the textbook form, independent of the a, b, c, d of (4.24).
struct DenseSpline {
  Vector x, value, second;

  SplineValue at(double t) const {
    const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(x.size()) - 2;
    const std::ptrdiff_t above = std::upper_bound(x.begin(), x.end(), t) - x.begin();
    const auto i = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(above - 1, 0, last));
    const double h = x[i + 1] - x[i];
    const double A = (x[i + 1] - t) / h, B = (t - x[i]) / h;
    const double m0 = second[i], m1 = second[i + 1];
    const double curvature_term = ((A * A - 1) * A * m0 + (B * B - 1) * B * m1) * h * h / 6;
    return {A * value[i] + B * value[i + 1] + curvature_term,
            (value[i + 1] - value[i]) / h + ((3 * B * B - 1) * m1 - (3 * A * A - 1) * m0) * h / 6,
            A * m0 + B * m1};
  }
};

Eigen::VectorXd to_eigen(const Vector& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
Vector to_vector(const Eigen::VectorXd& v) { return Vector(v.data(), v.data() + v.size()); }

// R with m = R v: knot second derivatives of the natural spline through
// values v, from continuity of S' and m_0 = m_n = 0, solved densely.
Eigen::MatrixXd second_derivative_map(const Vector& x) {
  const Eigen::Index n = static_cast<Eigen::Index>(x.size()) - 1;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 1, n + 1), G = Eigen::MatrixXd::Zero(n + 1, n + 1);
  A(0, 0) = A(n, n) = 1.0;
  for (Eigen::Index i = 1; i < n; ++i) {
    const double hl = x[i] - x[i - 1], hr = x[i + 1] - x[i];
    A(i, i - 1) = hl;
    A(i, i) = 2 * (hl + hr);
    A(i, i + 1) = hr;
    G(i, i - 1) = 6 / hl;
    G(i, i) = -6 / hl - 6 / hr;
    G(i, i + 1) = 6 / hr;
  }
  return A.partialPivLu().solve(G);
}

DenseSpline dense_interpolant(const Vector& x, const Vector& y) {
  return {x, y, to_vector(second_derivative_map(x) * to_eigen(y))};
}

// The smoothing problem as penalised least squares in the knot values a:
// minimise (a - y)^T D^-2 (a - y) + (p/2) Int S''^2 with Int S''^2 = m^T W m,
// m = R a, W the exact Gram matrix of the piecewise-linear S''. Normal
// equations (D^-2 + (p/2) R^T W R) a = D^-2 y, solved densely.
DenseSpline dense_smoothing(const Data& d, double p) {
  const Eigen::Index n = static_cast<Eigen::Index>(d.x.size()) - 1;
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n + 1, n + 1);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double h = d.x[i + 1] - d.x[i];
    W(i, i) += h / 3;
    W(i + 1, i + 1) += h / 3;
    W(i, i + 1) += h / 6;
    W(i + 1, i) += h / 6;
  }
  const Eigen::MatrixXd R = second_derivative_map(d.x);
  const Eigen::VectorXd weight = to_eigen(d.dy).array().square().inverse();
  Eigen::MatrixXd H = 0.5 * p * R.transpose() * W * R;
  H.diagonal() += weight;
  const Eigen::VectorXd a = H.ldlt().solve(weight.cwiseProduct(to_eigen(d.y)));
  return {d.x, to_vector(a), to_vector(R * a)};
}

struct WeightedLine {
  double intercept, slope;
  double at(double t) const { return intercept + slope * t; }
};

// Closed-form weighted least-squares line, weights 1/dy^2, about the
// weighted mean of x to keep the sums well conditioned.
WeightedLine weighted_line(const Data& d) {
  double sw = 0, swx = 0, swy = 0;
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    const double w = 1 / (d.dy[i] * d.dy[i]);
    sw += w;
    swx += w * d.x[i];
    swy += w * d.y[i];
  }
  const double xm = swx / sw, ym = swy / sw;
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    const double w = 1 / (d.dy[i] * d.dy[i]);
    sxy += w * (d.x[i] - xm) * (d.y[i] - ym);
    sxx += w * (d.x[i] - xm) * (d.x[i] - xm);
  }
  const double slope = sxy / sxx;
  return {ym - slope * xm, slope};
}

double value_of(const WeightedLine& line, double t) { return line.at(t); }
template <class Spline>
double value_of(const Spline& spline, double t) { return spline.at(t).s; }

template <class Curve>
double chi_square(const Curve& curve, const Data& d) {
  double sum = 0;
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    const double r = (value_of(curve, d.x[i]) - d.y[i]) / d.dy[i];
    sum += r * r;
  }
  return sum;
}

// The knots and, between each pair, points near both ends and inside.
constexpr std::array<double, 4> kInteriorFractions{0.01, 0.25, 0.5, 0.99};
Vector sample_points(const Vector& x) {
  Vector t;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    t.push_back(x[i]);
    for (double f : kInteriorFractions) t.push_back(x[i] + f * (x[i + 1] - x[i]));
  }
  t.push_back(x.back());
  return t;
}

struct Samples {
  Vector s, ds, d2s;
};

template <class Spline>
Samples sample(const Spline& spline, const Vector& points) {
  Samples out;
  for (double t : points) {
    const SplineValue v = spline.at(t);
    out.s.push_back(v.s);
    out.ds.push_back(v.ds);
    out.d2s.push_back(v.d2s);
  }
  return out;
}

double max_abs(const Vector& v) {
  double m = 0;
  for (double e : v) m = std::max(m, std::abs(e));
  return m;
}

// max |a - ref| relative to the size of the reference quantity, max |ref|.
double relative_difference(const Vector& a, const Vector& ref) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - ref[i]));
  return m / max_abs(ref);
}

void check_same_curve(const Samples& got, const Samples& expected, double rtol) {
  CHECK(relative_difference(got.s, expected.s) <= rtol);
  CHECK(relative_difference(got.ds, expected.ds) <= rtol);
  CHECK(relative_difference(got.d2s, expected.d2s) <= rtol);
}


// ---- The implementation before the shared banded solver ----------------
// A verbatim copy of the three fits as reference/smoothing_spline.cc had them
// at commit c706fcd, each with its own LDL^T code (validation left out: the
// inputs below are valid). The fits that now share reference/banded_ldlt.h
// must return the same doubles, bit for bit, on every input: the floating-
// point operations, and their order, are meant to be unchanged.
namespace before_shared_solver {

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

struct Fit {
  Vector x, a, b, c, d;
  double p = 0.0, constraint_sum = 0.0;
  int iterations = 0;
};

Fit fit(std::span<const double> x, std::span<const double> y, std::span<const double> dy, double sm) {
  const Problem pr = make_problem(x, y, dy);
  const std::size_t n = pr.n;
  double p = 0.0;
  int iterations = 0;
  const Pass pass = iterate_on_p<Pass>(
      sm, [&](double q) { return solve(pr, q); }, [&](const Pass& ps) { return derivative_term(pr, ps); }, p,
      iterations);

  Fit s;
  s.x.assign(x.begin(), x.end());
  s.a.resize(n + 1);
  s.b.assign(n + 1, 0.0);
  s.c.assign(pass.c.begin(), pass.c.begin() + static_cast<std::ptrdiff_t>(n + 1));
  s.d.assign(n + 1, 0.0);
  for (std::size_t i = 0; i <= n; ++i) s.a[i] = y[i] - p * pass.v[i];
  for (std::size_t i = 0; i < n; ++i) {
    const double h = pr.h[i];
    s.d[i] = (s.c[i + 1] - s.c[i]) / (3.0 * h);
    s.b[i] = (s.a[i + 1] - s.a[i]) / h - (s.c[i] + s.d[i] * h) * h;
  }
  const double h_last = pr.h[n - 1];
  s.b[n] = s.b[n - 1] + (2.0 * s.c[n - 1] + 3.0 * s.d[n - 1] * h_last) * h_last;
  s.p = p;
  s.iterations = iterations;
  for (std::size_t i = 0; i <= n; ++i) {
    const double r = (s.a[i] - y[i]) / dy[i];
    s.constraint_sum += r * r;
  }
  return s;
}

Fit fit_periodic(std::span<const double> x, std::span<const double> y, std::span<const double> dy,
                 double sm, double period) {
  const CyclicProblem pr = make_cyclic_problem(x, y, dy, period);
  const std::size_t n = pr.n;
  double p = 0.0;
  int iterations = 0;
  const CyclicPass pass = iterate_on_p<CyclicPass>(
      sm, [&](double q) { return cyclic_solve(pr, q); },
      [&](const CyclicPass& ps) { return cyclic_derivative_term(pr, ps); }, p, iterations);
  Fit s;
  s.x.assign(x.begin(), x.end());
  s.x.push_back(x.front() + period);
  s.a.resize(n + 1);
  s.b.resize(n + 1);
  s.c.resize(n + 1);
  s.d.resize(n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    s.a[i] = y[i] - p * pass.v[i];
    s.c[i] = pass.c[i];
  }
  s.a[n] = s.a[0];
  s.c[n] = s.c[0];
  for (std::size_t i = 0; i < n; ++i) {
    const double h = pr.h[i];
    s.d[i] = (s.c[i + 1] - s.c[i]) / (3.0 * h);
    s.b[i] = (s.a[i + 1] - s.a[i]) / h - (s.c[i] + s.d[i] * h) * h;
  }
  s.b[n] = s.b[0];
  s.d[n] = s.d[0];
  s.p = p;
  s.iterations = iterations;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = (s.a[i] - y[i]) / dy[i];
    s.constraint_sum += r * r;
  }
  return s;
}

Fit fit_at_rest(std::span<const double> x, std::span<const double> y, std::span<const double> dy,
                double sm, double start_level, double end_level) {
  const RestProblem pr = make_rest_problem(x, y, dy, start_level, end_level);
  RestPass pass;
  int iterations = 0;
  const double lambda = rest_lambda(pr, sm, pass, iterations);
  const std::size_t n = pr.n;
  Fit s;
  s.x.assign(x.begin(), x.end());
  s.a.assign(n + 1, 0.0);
  s.b.assign(n + 1, 0.0);
  s.c.assign(n + 1, 0.0);
  s.d.assign(n + 1, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    const BasisAt b = cubic_basis_at(pr.t, i + 3, x[i]);
    for (std::size_t a = 0; a < 4; ++a) {
      const double alpha = pass.alpha[i + a];
      s.a[i] += b.v[0][a] * alpha;
      s.b[i] += b.v[1][a] * alpha;
      s.c[i] += 0.5 * b.v[2][a] * alpha;
    }
  }
  s.a[0] = start_level;
  s.a[n] = end_level;
  for (std::size_t i = 0; i < n; ++i) s.d[i] = (s.c[i + 1] - s.c[i]) / (3.0 * (x[i + 1] - x[i]));
  s.p = 2.0 * lambda;
  s.iterations = iterations;
  s.constraint_sum = pass.chi2;
  return s;
}

}  // namespace before_shared_solver

}  // namespace

TEST_CASE("SM = 0 reproduces the data and equals a dense natural cubic spline",
          "[smoothing_spline]") {
  constexpr double kInterpolationRtol = 1e-12;  // rounding is ~1e-15: a thousandfold margin
  for (const Data& d : {noisy_unequal_data(), thesis_like_data()}) {
    INFO(d.x.size() << " points");
    const SmoothingSpline spline = SmoothingSpline::fit(d.x, d.y, d.dy, 0.0);
    CHECK(spline.p() == 0.0);
    CHECK(spline.iterations() == 0);
    CHECK(spline.constraint_sum() == 0.0);  // p = 0 leaves a = y untouched
    for (std::size_t i = 0; i < d.x.size(); ++i) {
      CHECK(std::abs(spline.at(d.x[i]).s - d.y[i]) <= kInterpolationRtol * max_abs(d.y));
    }
    const Vector points = sample_points(d.x);
    check_same_curve(sample(spline, points), sample(dense_interpolant(d.x, d.y), points),
                     kInterpolationRtol);
  }
}

TEST_CASE("an active constraint is met: the chi-square equals SM", "[smoothing_spline]") {
  constexpr double kConstraintRtol = 1e-8;  // the iteration stops at rounding, 1e-10 or better in the header's trials
  SECTION("unequal spacing, several SM") {
    const Data d = noisy_unequal_data();
    const double line_chi_square = chi_square(weighted_line(d), d);
    for (double sm : {0.25 * kUnequalPoints, 1.0 * kUnequalPoints, 4.0 * kUnequalPoints}) {
      INFO("SM = " << sm);
      REQUIRE(sm < line_chi_square);  // otherwise the constraint is not active
      const SmoothingSpline spline = SmoothingSpline::fit(d.x, d.y, d.dy, sm);
      CHECK(spline.p() > 0.0);
      CHECK(std::abs(chi_square(spline, d) - sm) <= kConstraintRtol * sm);
      CHECK(std::abs(spline.constraint_sum() - sm) <= kConstraintRtol * sm);
    }
  }
  SECTION("a data set on which Reinsch's Newton step overshoots the root") {
    const Data d = trend_plus_zigzag();
    REQUIRE(kZigzagSm < chi_square(weighted_line(d), d));
    const SmoothingSpline spline = SmoothingSpline::fit(d.x, d.y, d.dy, kZigzagSm);
    CHECK(std::abs(chi_square(spline, d) - kZigzagSm) <= kConstraintRtol * kZigzagSm);
  }
}

TEST_CASE("SM at or above the line's chi-square gives the weighted least-squares line",
          "[smoothing_spline]") {
  // p grows until F(p) stops changing in double precision; the distance from
  // the line is O(1/p) there. Measured up to 2e-12; 1e-10 leaves margin.
  constexpr double kLineRtol = 1e-10;
  const Data d = noisy_unequal_data();
  const WeightedLine line = weighted_line(d);
  const double line_chi_square = chi_square(line, d);
  const Vector points = sample_points(d.x);
  Samples expected;
  for (double t : points) {
    expected.s.push_back(line.at(t));
    expected.ds.push_back(line.slope);
  }
  // S'' is compared with the curvature the data carry, that of the interpolant.
  const SmoothingSpline interpolant = SmoothingSpline::fit(d.x, d.y, d.dy, 0.0);
  const double curvature_scale = max_abs(sample(interpolant, points).d2s);
  for (double factor : {1.0 + 1e-3, 2.0, 1e6}) {
    const double sm = factor * line_chi_square;
    INFO("SM = " << factor << " x line chi-square");
    const SmoothingSpline spline = SmoothingSpline::fit(d.x, d.y, d.dy, sm);
    const Samples got = sample(spline, points);
    CHECK(relative_difference(got.s, expected.s) <= kLineRtol);
    CHECK(relative_difference(got.ds, expected.ds) <= kLineRtol);
    CHECK(max_abs(got.d2s) <= kLineRtol * curvature_scale);
    CHECK(std::abs(spline.constraint_sum() - line_chi_square) <= kLineRtol * line_chi_square);
  }
}

TEST_CASE("results equal a dense penalised least-squares solution at the same p",
          "[smoothing_spline]") {
  // The dense normal equations have condition number 3e3 or less here; the
  // two routes were measured to agree to 2e-12, so 1e-10 leaves a fiftyfold
  // margin.
  constexpr double kDenseRtol = 1e-10;
  constexpr double kConstraintRtol = 1e-8;  // the iteration stops at rounding, 1e-10 or better in the header's trials
  struct Case {
    const char* name;
    Data data;
    double sm;
  };
  for (const Case& c : {Case{"unequal spacing", noisy_unequal_data(), 1.0 * kUnequalPoints},
                        Case{"trend plus zigzag", trend_plus_zigzag(), kZigzagSm},
                        Case{"thesis-like", thesis_like_data(), kThesisSm}}) {
    INFO(c.name);
    const SmoothingSpline spline = SmoothingSpline::fit(c.data.x, c.data.y, c.data.dy, c.sm);
    const DenseSpline dense = dense_smoothing(c.data, spline.p());
    const Vector points = sample_points(c.data.x);
    check_same_curve(sample(spline, points), sample(dense, points), kDenseRtol);
    CHECK(std::abs(chi_square(dense, c.data) - c.sm) <= kConstraintRtol * c.sm);
  }
}

TEST_CASE("straight lines are reproduced for any SM and natural cubic splines at SM = 0",
          "[smoothing_spline]") {
  constexpr double kExactRtol = 1e-12;  // measured 1e-14 at worst: a hundredfold margin
  const Data shape = noisy_unequal_data();
  const Vector points = sample_points(shape.x);

  SECTION("a straight line, whatever SM") {
    constexpr double kIntercept = -3.0, kSlope = 0.7;
    Data d = shape;
    for (std::size_t i = 0; i < d.x.size(); ++i) d.y[i] = kIntercept + kSlope * d.x[i];
    Samples expected;
    for (double t : points) {
      expected.s.push_back(kIntercept + kSlope * t);
      expected.ds.push_back(kSlope);
    }
    // S'' is measured against a slope change of kSlope over the smallest
    // spacing, the size rounding of the data can fake.
    double min_spacing = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < d.x.size(); ++i) {
      min_spacing = std::min(min_spacing, d.x[i + 1] - d.x[i]);
    }
    for (double sm : {0.0, 1e-3, 1.0, 1e6}) {
      INFO("SM = " << sm);
      const Samples got = sample(SmoothingSpline::fit(d.x, d.y, d.dy, sm), points);
      CHECK(relative_difference(got.s, expected.s) <= kExactRtol);
      CHECK(relative_difference(got.ds, expected.ds) <= kExactRtol);
      CHECK(max_abs(got.d2s) <= kExactRtol * kSlope / min_spacing);
    }
  }

  SECTION("a natural cubic spline with knots among the data, SM = 0") {
    // s = alpha + beta x + Sum gamma_j (x - xi_j)_+^3: S'' = 0 left of the
    // first knot; the last gamma makes S''(x_n) = 6 Sum gamma_j (x_n - xi_j) = 0.
    // Rounding of the data reaches S'' amplified by (span / min spacing)^2:
    // 3e3 for the first 15 points (S'' error 1e-14), 4e4 for all 41 (1e-12).
    constexpr std::size_t kCubicPoints = 15;
    constexpr double kAlpha = 1.5, kBeta = -0.4;
    constexpr std::array<std::size_t, 3> kKnotIndex{3, 7, 11};
    Data d{Vector(shape.x.begin(), shape.x.begin() + kCubicPoints),
           Vector(kCubicPoints), Vector(shape.dy.begin(), shape.dy.begin() + kCubicPoints)};
    std::array<double, 3> xi{}, gamma{0.3, -0.8, 0.0};
    for (std::size_t j = 0; j < xi.size(); ++j) xi[j] = d.x[kKnotIndex[j]];
    const double xn = d.x.back();
    gamma[2] = -(gamma[0] * (xn - xi[0]) + gamma[1] * (xn - xi[1])) / (xn - xi[2]);
    const auto exact = [&](double t) {
      SplineValue v{kAlpha + kBeta * t, kBeta, 0.0};
      for (std::size_t j = 0; j < xi.size(); ++j) {
        const double u = std::max(t - xi[j], 0.0);
        v.s += gamma[j] * u * u * u;
        v.ds += 3 * gamma[j] * u * u;
        v.d2s += 6 * gamma[j] * u;
      }
      return v;
    };
    for (std::size_t i = 0; i < d.x.size(); ++i) d.y[i] = exact(d.x[i]).s;
    const Vector cubic_points = sample_points(d.x);
    Samples expected;
    for (double t : cubic_points) {
      const SplineValue v = exact(t);
      expected.s.push_back(v.s);
      expected.ds.push_back(v.ds);
      expected.d2s.push_back(v.d2s);
    }
    REQUIRE(max_abs(expected.d2s) > 0.0);  // genuinely cubic, not a line
    check_same_curve(sample(SmoothingSpline::fit(d.x, d.y, d.dy, 0.0), cubic_points), expected,
                     kExactRtol);
  }
}

TEST_CASE("S and S' and S'' are continuous across knots and natural at the ends and linear beyond",
          "[smoothing_spline]") {
  constexpr double kContinuityRtol = 1e-12;  // the pieces share knot values up to rounding
  const Data d = noisy_unequal_data();
  const SmoothingSpline spline = SmoothingSpline::fit(d.x, d.y, d.dy, 1.0 * kUnequalPoints);
  const auto x = spline.knots();
  const auto a = spline.a(), b = spline.b(), c = spline.c(), dd = spline.d();
  const std::size_t n = x.size() - 1;
  REQUIRE(a.size() == n + 1);
  const Samples all = sample(spline, sample_points(d.x));
  const double s_scale = max_abs(all.s), ds_scale = max_abs(all.ds), d2s_scale = max_abs(all.d2s);

  // Piece n is the right extension line, so i = n checks the join there too.
  for (std::size_t i = 1; i <= n; ++i) {
    INFO("knot " << i);
    const double h = x[i] - x[i - 1];
    const double s_left = a[i - 1] + h * (b[i - 1] + h * (c[i - 1] + h * dd[i - 1]));
    const double ds_left = b[i - 1] + h * (2 * c[i - 1] + 3 * h * dd[i - 1]);
    const double d2s_left = 2 * c[i - 1] + 6 * h * dd[i - 1];
    CHECK(std::abs(s_left - a[i]) <= kContinuityRtol * s_scale);
    CHECK(std::abs(ds_left - b[i]) <= kContinuityRtol * ds_scale);
    CHECK(std::abs(d2s_left - 2 * c[i]) <= kContinuityRtol * d2s_scale);

    const SplineValue left = spline.at(std::nextafter(x[i], x[i - 1]));
    const SplineValue right = spline.at(x[i]);
    CHECK(std::abs(left.s - right.s) <= kContinuityRtol * s_scale);
    CHECK(std::abs(left.ds - right.ds) <= kContinuityRtol * ds_scale);
    CHECK(std::abs(left.d2s - right.d2s) <= kContinuityRtol * d2s_scale);
  }

  CHECK(std::abs(spline.at(x[0]).d2s) <= kContinuityRtol * d2s_scale);
  CHECK(std::abs(spline.at(x[n]).d2s) <= kContinuityRtol * d2s_scale);

  constexpr double kBeyond = 5.0;  // distance outside [x_0, x_n], about ten spacings
  const SplineValue start = spline.at(x[0]), end = spline.at(x[n]);
  const SplineValue before = spline.at(x[0] - kBeyond), after = spline.at(x[n] + kBeyond);
  CHECK(std::abs(before.s - (start.s - kBeyond * start.ds)) <= kContinuityRtol * s_scale);
  CHECK(before.ds == start.ds);
  CHECK(before.d2s == 0.0);
  CHECK(std::abs(after.s - (end.s + kBeyond * end.ds)) <= kContinuityRtol * s_scale);
  CHECK(after.ds == end.ds);
  CHECK(after.d2s == 0.0);
}

TEST_CASE("bad input throws InputError naming the input and the value received",
          "[smoothing_spline]") {
  const Data good = noisy_unequal_data();
  constexpr double kSm = 1.0;
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const auto rejects = [](const Data& d, double sm, const std::string& input,
                          const std::string& received) {
    REQUIRE_THROWS_AS(SmoothingSpline::fit(d.x, d.y, d.dy, sm), InputError);
    REQUIRE_THROWS_WITH(SmoothingSpline::fit(d.x, d.y, d.dy, sm),
                        Catch::Contains(input + ": expected") &&
                            Catch::Contains("got " + received));
  };
  SECTION("fewer than 3 points") {
    rejects({{0.0, 1.0}, {0.0, 1.0}, {1.0, 1.0}}, kSm, "smoothing spline x", "2");
  }
  SECTION("sizes that differ") {
    Data d = good;
    d.y.pop_back();
    rejects(d, kSm, "smoothing spline y", std::to_string(kUnequalPoints - 1));
    d = good;
    d.dy.push_back(1.0);
    rejects(d, kSm, "smoothing spline dy", std::to_string(kUnequalPoints + 1));
  }
  SECTION("x not strictly increasing") {
    Data d = good;
    d.x[4] = d.x[3];
    rejects(d, kSm, "smoothing spline x[4]", format_number(d.x[3]));
    REQUIRE_THROWS_WITH(SmoothingSpline::fit(d.x, d.y, d.dy, kSm),
                        Catch::Contains("x[3] = " + format_number(d.x[3])));
    d = good;
    d.x[7] = d.x[6] - 0.5;
    rejects(d, kSm, "smoothing spline x[7]", format_number(d.x[7]));
  }
  SECTION("non-finite values") {
    Data d = good;
    d.x[2] = kNan;
    rejects(d, kSm, "smoothing spline x[2]", "nan");
    d = good;
    d.y[5] = kInf;
    rejects(d, kSm, "smoothing spline y[5]", "inf");
    d = good;
    d.dy[6] = kNan;
    rejects(d, kSm, "smoothing spline dy[6]", "nan");
  }
  SECTION("dy <= 0") {
    Data d = good;
    d.dy[1] = 0.0;
    rejects(d, kSm, "smoothing spline dy[1]", "0");
    d.dy[1] = -0.25;
    rejects(d, kSm, "smoothing spline dy[1]", "-0.25");
  }
  SECTION("SM negative or non-finite") {
    rejects(good, -1.5, "smoothing spline SM", "-1.5");
    rejects(good, kInf, "smoothing spline SM", "inf");
    rejects(good, kNan, "smoothing spline SM", "nan");
  }
  SECTION("evaluation at a non-finite abscissa") {
    const SmoothingSpline spline = SmoothingSpline::fit(good.x, good.y, good.dy, kSm);
    REQUIRE_THROWS_AS(spline.at(kNan), InputError);
    REQUIRE_THROWS_WITH(spline.at(kNan), Catch::Contains("smoothing spline abscissa: expected") &&
                                             Catch::Contains("got nan"));
  }
}

TEST_CASE("thesis-like lift error: 181 points with tight dwells at SM = 35", "[smoothing_spline]") {
  constexpr double kConstraintRtol = 1e-8;  // the iteration stops at rounding, 1e-10 or better in the header's trials
  const Data d = thesis_like_data();
  REQUIRE(kThesisSm < chi_square(weighted_line(d), d));  // the constraint is active
  const SmoothingSpline spline = SmoothingSpline::fit(d.x, d.y, d.dy, kThesisSm);
  CHECK(spline.iterations() > 0);
  CHECK(std::isfinite(spline.p()));
  CHECK(spline.p() > 0.0);
  CHECK(std::abs(chi_square(spline, d) - kThesisSm) <= kConstraintRtol * kThesisSm);

  // The dwells (dy 38 times below the noise) are all but interpolated, so
  // the overall maximum of |S'| falls only slightly; on the flanks, where the
  // chi-square budget is spent, it falls by about half.
  const SmoothingSpline interpolant = SmoothingSpline::fit(d.x, d.y, d.dy, 0.0);
  double smoothed_slope = 0, interpolant_slope = 0, smoothed_flank = 0, interpolant_flank = 0;
  for (double t : sample_points(d.x)) {
    const bool dwell = std::any_of(kDwellsDeg.begin(), kDwellsDeg.end(),
                                   [&](const auto& r) { return r[0] <= t && t <= r[1]; });
    const double s = std::abs(spline.at(t).ds), i = std::abs(interpolant.at(t).ds);
    smoothed_slope = std::max(smoothed_slope, s);
    interpolant_slope = std::max(interpolant_slope, i);
    if (!dwell) smoothed_flank = std::max(smoothed_flank, s);
    if (!dwell) interpolant_flank = std::max(interpolant_flank, i);
  }
  INFO("max |S'| [m/deg] smoothed " << smoothed_slope << ", interpolating " << interpolant_slope
                                    << "; on the flanks " << smoothed_flank << ", "
                                    << interpolant_flank);
  CHECK(smoothed_slope < interpolant_slope);
  CHECK(smoothed_flank < interpolant_flank);
}

namespace {
// Int S''^2 of a fitted spline: S'' is linear on each interval.
double curvature_integral(const SmoothingSpline& s) {
  double sum = 0.0;
  const auto x = s.knots();
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double h = x[i + 1] - x[i];
    const double f0 = 2.0 * s.c()[i], f1 = 2.0 * s.c()[i] + 6.0 * s.d()[i] * h;
    sum += h * (f0 * f0 + f0 * f1 + f1 * f1) / 3.0;
  }
  return sum;
}
}  // namespace

TEST_CASE("the rest-to-rest smoothing spline is at rest at its ends and solves its problem", "[spline]") {
  // A cycloidal rise over uneven knots with noise of about dy.
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> noise(-1.0, 1.0), jitter(-0.3, 0.3);
  std::vector<double> x, y, dy;
  constexpr int kIntervals = 60;
  for (int i = 0; i <= kIntervals; ++i) {
    const double u = (i + (i > 0 && i < kIntervals ? jitter(rng) : 0.0)) / kIntervals;
    x.push_back(u);
    y.push_back(u - std::sin(2.0 * std::numbers::pi * u) / (2.0 * std::numbers::pi) + 1e-3 * noise(rng));
    dy.push_back(1e-3);
  }
  y.front() = 0.0;
  y.back() = 1.0;
  for (double sm : {5.0, 61.0, 244.0}) {
    INFO("SM = " << sm);
    const SmoothingSpline s = SmoothingSpline::fit_at_rest(x, y, dy, sm, 0.0, 1.0);
    // The constraint is met (the secant stops at 1e-12 in log chi2).
    CHECK(s.constraint_sum() == Approx(sm).epsilon(1e-9));
    // At rest at both ends, to the bit, and beyond them.
    for (double at : {x.front(), x.front() - 0.1}) {
      const SplineValue v = s.at(at);
      CHECK(v.s == 0.0);
      CHECK(v.ds == 0.0);
      CHECK(v.d2s == 0.0);
    }
    const SplineValue e = s.at(x.back());
    CHECK(e.s == 1.0);
    CHECK(e.ds == 0.0);
    CHECK(e.d2s == 0.0);
    // S, S', S'' continuous at every knot: the pieces (4.24) agree from
    // both sides to rounding of O(1) values times O(1/h^2).
    constexpr double kJoinAtol = 1e-8;
    for (std::size_t i = 1; i < x.size(); ++i) {
      const double h = x[i] - x[i - 1];
      const double a = s.a()[i - 1], b = s.b()[i - 1], c = s.c()[i - 1], d = s.d()[i - 1];
      CHECK(std::abs(a + h * (b + h * (c + h * d)) - s.a()[i]) <= kJoinAtol);
      CHECK(std::abs(b + h * (2 * c + 3 * h * d) - s.b()[i]) <= kJoinAtol);
      CHECK(std::abs(c + 3 * h * d - s.c()[i]) <= kJoinAtol * 1e2);
    }
    // Optimality: S minimises chi2 + (p/2) Int S''^2 over the rest-to-rest
    // splines. The difference of two such fits (same levels) is a
    // direction within that space; moving along it either way costs.
    const SmoothingSpline other = SmoothingSpline::fit_at_rest(x, y, dy, sm * 1.7 + 3.0, 0.0, 1.0);
    auto objective = [&](double eps) {
      double chi2 = 0.0;
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double v = s.at(x[i]).s + eps * (other.at(x[i]).s - s.at(x[i]).s);
        chi2 += (v - y[i]) * (v - y[i]) / (dy[i] * dy[i]);
      }
      // Int S''^2 of the blend, from the two splines' linear S'' per interval.
      double curv = 0.0;
      for (std::size_t i = 0; i + 1 < x.size(); ++i) {
        const double h = x[i + 1] - x[i];
        auto f = [&](const SmoothingSpline& z, double t) { return 2.0 * z.c()[i] + 6.0 * z.d()[i] * t; };
        const double f0 = f(s, 0) + eps * (f(other, 0) - f(s, 0)), f1 = f(s, h) + eps * (f(other, h) - f(s, h));
        curv += h * (f0 * f0 + f0 * f1 + f1 * f1) / 3.0;
      }
      return chi2 + 0.5 * s.p() * curv;
    };
    const double j0 = objective(0.0);
    for (double eps : {-1e-2, 1e-2, -0.3, 0.3}) CHECK(objective(eps) >= j0 * (1.0 - 1e-12));
  }
  // More smoothing, less curvature.
  CHECK(curvature_integral(SmoothingSpline::fit_at_rest(x, y, dy, 244.0, 0.0, 1.0)) <
        curvature_integral(SmoothingSpline::fit_at_rest(x, y, dy, 61.0, 0.0, 1.0)));
  // A rest-to-rest spline is its own fit at SM = 0 (the least-squares fit
  // in the space is unique and has chi2 = 0).
  const SmoothingSpline s = SmoothingSpline::fit_at_rest(x, y, dy, 61.0, 0.0, 1.0);
  std::vector<double> ys;
  for (double xi : x) ys.push_back(s.at(xi).s);
  const SmoothingSpline r = SmoothingSpline::fit_at_rest(x, ys, dy, 0.0, 0.0, 1.0);
  constexpr double kReproduceAtol = 1e-10;  // the banded solve's rounding on O(1) values
  for (double xi : {0.013, 0.25, 0.5, 0.77, 0.999}) {
    CHECK(std::abs(r.at(xi).s - s.at(xi).s) <= kReproduceAtol);
    CHECK(std::abs(r.at(xi).d2s - s.at(xi).d2s) <= 1e4 * kReproduceAtol);
  }
  CHECK_THROWS_WITH(SmoothingSpline::fit_at_rest(std::vector<double>{0, 1, 2, 3, 4}, std::vector<double>(5, 0.0),
                                                 std::vector<double>(5, 1.0), 1.0, 0.0, 0.0),
                    "rest-to-rest smoothing spline x: expected at least 6 points, got 5");
}

// ---- Bit-identity with the implementation before the shared solver -------

namespace {

// Random valid input for each fit: spacing and dy ratios up to 1e3, data from
// a smooth trend plus noise or a zigzag, SM from 0 through the range where
// the constraint is active to far above the line's chi-square.
struct RandomCase {
  Vector x, y, dy;
  double sm = 0.0, period = 0.0, start_level = 0.0, end_level = 0.0;
};

RandomCase random_case(std::mt19937_64& rng, std::size_t points) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double spacing_ratio = std::pow(10.0, 3.0 * unit(rng));
  const double dy_ratio = std::pow(10.0, 3.0 * unit(rng));
  const double dy_scale = std::pow(10.0, -6.0 + 7.0 * unit(rng));
  const bool zigzag = unit(rng) < 0.2;
  RandomCase c;
  double x = 10.0 * normal(rng);
  for (std::size_t i = 0; i < points; ++i) {
    c.x.push_back(x);
    c.dy.push_back(dy_scale * std::pow(dy_ratio, unit(rng)));
    const double trend = std::sin(0.3 * x) + 0.1 * x;
    c.y.push_back(zigzag ? 100.0 * dy_scale * trend + (i % 2 == 0 ? -dy_scale : dy_scale)
                         : trend + c.dy.back() * normal(rng));
    x += 0.05 * std::pow(spacing_ratio, unit(rng));
  }
  c.period = x - c.x.front();  // the last spacing is the wrap's
  const double pick = unit(rng);
  const double count = static_cast<double>(points);
  c.sm = pick < 0.1 ? 0.0 : pick < 0.9 ? count * std::pow(10.0, -3.0 + 5.0 * unit(rng)) : 1e12 * count;
  c.start_level = c.y.front() + c.dy.front() * normal(rng);
  c.end_level = c.y.back() + c.dy.back() * normal(rng);
  return c;
}

// Same double, to the bit (so -0.0 differs from 0.0).
bool same_bits(double u, double v) { return std::bit_cast<std::uint64_t>(u) == std::bit_cast<std::uint64_t>(v); }

// The first difference between a fit and the reference, or "".
std::string first_difference(const SmoothingSpline& s, const before_shared_solver::Fit& r) {
  const auto vector_difference = [](const char* name, std::span<const double> u, const Vector& v) {
    if (u.size() != v.size()) return std::string(name) + ": sizes differ";
    for (std::size_t i = 0; i < u.size(); ++i) {
      if (!same_bits(u[i], v[i])) {
        char buffer[160];
        std::snprintf(buffer, sizeof buffer, "%s[%zu]: %a, before %a", name, i, u[i], v[i]);
        return std::string(buffer);
      }
    }
    return std::string();
  };
  const std::pair<const char*, std::pair<std::span<const double>, const Vector*>> vectors[] = {
      {"x", {s.knots(), &r.x}}, {"a", {s.a(), &r.a}}, {"b", {s.b(), &r.b}},
      {"c", {s.c(), &r.c}},     {"d", {s.d(), &r.d}}};
  for (const auto& [name, uv] : vectors) {
    const std::string d = vector_difference(name, uv.first, *uv.second);
    if (!d.empty()) return d;
  }
  char buffer[200];
  if (!same_bits(s.p(), r.p)) {
    std::snprintf(buffer, sizeof buffer, "p: %a, before %a", s.p(), r.p);
    return buffer;
  }
  if (!same_bits(s.constraint_sum(), r.constraint_sum)) {
    std::snprintf(buffer, sizeof buffer, "constraint sum: %a, before %a", s.constraint_sum(), r.constraint_sum);
    return buffer;
  }
  if (s.iterations() != r.iterations) {
    return "iterations: " + std::to_string(s.iterations()) + ", before " + std::to_string(r.iterations);
  }
  return std::string();
}

// Data on which exact zeros arise (c = 0 for a line; signed zeros for y of
// -0.0): n + 1 integer knots, unit dy.
std::vector<RandomCase> degenerate_cases(std::size_t points) {
  std::vector<RandomCase> cases;
  for (int kind = 0; kind < 3; ++kind) {
    for (double sm : {0.0, 1.0, 1e12}) {
      RandomCase c;
      for (std::size_t i = 0; i < points; ++i) {
        const double x = static_cast<double>(i);
        c.x.push_back(x);
        c.y.push_back(kind == 0 ? 0.0 : kind == 1 ? -0.0 : 2.0 * x + 1.0);
        c.dy.push_back(1.0);
      }
      c.sm = sm;
      c.period = static_cast<double>(points);
      c.start_level = c.y.front();
      c.end_level = c.y.back();
      cases.push_back(c);
    }
  }
  return cases;
}

// Point counts: every small size, then a few of the sizes lift tables use.
std::vector<std::size_t> case_sizes(std::size_t smallest) {
  std::vector<std::size_t> sizes;
  for (int round = 0; round < 12; ++round) {
    for (std::size_t n = smallest; n <= 40; ++n) sizes.push_back(n);
  }
  for (std::size_t n : {181, 361, 720, 721}) sizes.push_back(n);
  return sizes;
}

}  // namespace

TEST_CASE("the natural fit returns the same doubles as before the shared banded solver", "[smoothing_spline]") {
  std::mt19937_64 rng(20261218);
  int active = 0;
  for (std::size_t points : case_sizes(3)) {
    const RandomCase c = random_case(rng, points);
    const SmoothingSpline s = SmoothingSpline::fit(c.x, c.y, c.dy, c.sm);
    const std::string difference = first_difference(s, before_shared_solver::fit(c.x, c.y, c.dy, c.sm));
    INFO(points << " points, SM = " << c.sm << ": " << difference);
    REQUIRE(difference.empty());
    if (s.iterations() > 2) ++active;
  }
  // The cases exercise the iteration on p, not only its ends.
  CHECK(active > 100);
  for (std::size_t points : {3, 4, 5, 9}) {
    for (const RandomCase& c : degenerate_cases(points)) {
      INFO(points << " points, y[1] = " << c.y[1] << ", SM = " << c.sm);
      REQUIRE(first_difference(SmoothingSpline::fit(c.x, c.y, c.dy, c.sm),
                               before_shared_solver::fit(c.x, c.y, c.dy, c.sm)) == "");
    }
  }
  const Data z = trend_plus_zigzag();  // phase 2 of the iteration
  REQUIRE(first_difference(SmoothingSpline::fit(z.x, z.y, z.dy, kZigzagSm),
                           before_shared_solver::fit(z.x, z.y, z.dy, kZigzagSm)) == "");
}

TEST_CASE("the periodic fit returns the same doubles as before the shared banded solver", "[smoothing_spline]") {
  std::mt19937_64 rng(20261219);
  int active = 0;
  for (std::size_t points : case_sizes(6)) {
    const RandomCase c = random_case(rng, points);
    const SmoothingSpline s = SmoothingSpline::fit_periodic(c.x, c.y, c.dy, c.sm, c.period);
    const std::string difference =
        first_difference(s, before_shared_solver::fit_periodic(c.x, c.y, c.dy, c.sm, c.period));
    INFO(points << " points, SM = " << c.sm << ": " << difference);
    REQUIRE(difference.empty());
    if (s.iterations() > 2) ++active;
  }
  CHECK(active > 100);
  for (std::size_t points : {6, 7, 12}) {
    for (const RandomCase& c : degenerate_cases(points)) {
      INFO(points << " points, y[1] = " << c.y[1] << ", SM = " << c.sm);
      REQUIRE(first_difference(SmoothingSpline::fit_periodic(c.x, c.y, c.dy, c.sm, c.period),
                               before_shared_solver::fit_periodic(c.x, c.y, c.dy, c.sm, c.period)) == "");
    }
  }
}

TEST_CASE("the rest-to-rest fit returns the same doubles as before the shared banded solver", "[spline]") {
  std::mt19937_64 rng(20261220);
  int active = 0;
  for (std::size_t points : case_sizes(6)) {
    const RandomCase c = random_case(rng, points);
    const SmoothingSpline s = SmoothingSpline::fit_at_rest(c.x, c.y, c.dy, c.sm, c.start_level, c.end_level);
    const std::string difference = first_difference(
        s, before_shared_solver::fit_at_rest(c.x, c.y, c.dy, c.sm, c.start_level, c.end_level));
    INFO(points << " points, SM = " << c.sm << ": " << difference);
    REQUIRE(difference.empty());
    if (s.iterations() > 2) ++active;
  }
  CHECK(active > 100);
  for (std::size_t points : {6, 7, 12}) {
    for (const RandomCase& c : degenerate_cases(points)) {
      INFO(points << " points, y[1] = " << c.y[1] << ", SM = " << c.sm);
      REQUIRE(first_difference(
                  SmoothingSpline::fit_at_rest(c.x, c.y, c.dy, c.sm, c.start_level, c.end_level),
                  before_shared_solver::fit_at_rest(c.x, c.y, c.dy, c.sm, c.start_level, c.end_level)) == "");
    }
  }
}

// ---- The shared solver on its own ------------------------------------------

TEST_CASE("the envelope LDL^T solver solves M z = r and gives w^T M^-1 w on bands and cyclic envelopes",
          "[smoothing_spline]") {
  std::mt19937_64 rng(67);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  struct Shape {
    const char* name;
    EnvelopeProfile profile;
  };
  const auto cyclic = [](std::size_t n, std::size_t w) {
    std::vector<std::size_t> first(n);
    for (std::size_t i = 0; i < n; ++i) first[i] = i + w >= n ? 0 : (i > w ? i - w : 0);
    return EnvelopeProfile(first);
  };
  std::vector<Shape> shapes;
  for (std::size_t n : {1, 2, 3, 5, 9, 40}) {
    for (std::size_t w : {1, 2, 3, 4}) shapes.push_back({"band", EnvelopeProfile::band(n, w)});
  }
  for (std::size_t n : {6, 7, 30}) {
    shapes.push_back({"cyclic w = 2", cyclic(n, 2)});
    shapes.push_back({"cyclic w = 3", cyclic(n, 3)});
  }
  for (const Shape& shape : shapes) {
    const EnvelopeProfile& pf = shape.profile;
    const std::size_t n = pf.size();
    // A random matrix on the envelope, made diagonally dominant: SPD.
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = pf.first(i); j < i; ++j) {
        const double v = unit(rng);
        dense(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = v;
        dense(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) = v;
      }
    }
    for (Eigen::Index i = 0; i < dense.rows(); ++i) dense(i, i) = dense.row(i).cwiseAbs().sum() + 1.0 + unit(rng) * 0.5;
    Eigen::VectorXd r(static_cast<Eigen::Index>(n));
    for (Eigen::Index i = 0; i < r.size(); ++i) r(i) = unit(rng);
    const Eigen::VectorXd expected = dense.ldlt().solve(r);
    const double expected_form = r.dot(expected);
    for (SumOrder order : {SumOrder::inward, SumOrder::outward, SumOrder::outward_grouped}) {
      INFO(shape.name << ", n = " << n << ", order " << static_cast<int>(order));
      EnvelopeLdlt m(pf, order);
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = pf.first(i); j <= i; ++j) {
          m(i, j) = dense(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        }
      }
      m.factor();
      CHECK(m.positive_definite());
      std::vector<double> z(r.data(), r.data() + n);
      m.solve(z);
      // The steps one by one give the same doubles as solve().
      std::vector<double> steps(r.data(), r.data() + n);
      m.forward(steps);
      m.divide(steps);
      m.back(steps);
      CHECK(steps == z);
      for (std::size_t i = 0; i < n; ++i) CHECK(z[i] == Approx(expected(static_cast<Eigen::Index>(i))).epsilon(1e-12));
      std::vector<double> w(r.data(), r.data() + n);
      CHECK(m.inverse_form(w) == Approx(expected_form).epsilon(1e-12));
    }
  }
  // An indefinite matrix shows in the pivots.
  const EnvelopeProfile band = EnvelopeProfile::band(3, 1);
  EnvelopeLdlt m(band, SumOrder::outward);
  m(0, 0) = 1.0;
  m(1, 0) = 2.0;
  m(1, 1) = 1.0;
  m(2, 1) = 0.0;
  m(2, 2) = 1.0;
  m.factor();
  CHECK_FALSE(m.positive_definite());
  CHECK(m.pivots()[1] == -3.0);
  CHECK_THROWS_AS(EnvelopeProfile(std::vector<std::size_t>{0, 2}), std::invalid_argument);
}

// The quintic rest-to-rest fit (SmoothingSpline::fit_quintic_at_rest).
TEST_CASE("quintic rest fit: at rest at both ends, C4 inside, the bound met, and 3-4-5 as its smooth limit",
          "[spline][quintic]") {
  // Rows of a 3-4-5 rise from 0 to 1 over [0, 2] with a ripple of +-1e-3 (sd 5.8e-4), dy 4e-4.
  const std::size_t n = 60;
  std::vector<double> x(n + 1), y(n + 1), dy(n + 1, 4e-4);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  const auto law = [](double t) { const double v = t / 2.0; return v * v * v * (10.0 - 15.0 * v + 6.0 * v * v); };
  for (std::size_t i = 0; i <= n; ++i) {
    x[i] = 2.0 * static_cast<double>(i) / static_cast<double>(n);
    y[i] = law(x[i]) + (i > 0 && i < n ? u(rng) : 0.0);
  }
  const double sm = static_cast<double>(n + 1);
  const SmoothingSpline s = SmoothingSpline::fit_quintic_at_rest(x, y, dy, sm, 0.0, 1.0);
  REQUIRE(s.degree() == 5);
  CHECK(s.constraint_sum() == Approx(sm).epsilon(1e-9));
  // At rest at both ends to the bit, and held beyond them.
  CHECK(s.at(0.0).s == 0.0);
  CHECK(s.at(0.0).ds == 0.0);
  CHECK(s.at(0.0).d2s == 0.0);
  CHECK(std::abs(s.at(2.0).s - 1.0) <= 1e-12);
  CHECK(std::abs(s.at(2.0).ds) <= 1e-9);
  CHECK(std::abs(s.at(2.0).d2s) <= 1e-7);
  CHECK(s.at(-1.0).s == 0.0);
  CHECK(s.at(3.0).s == 1.0);
  // C4 at every interior knot: the quintic pieces on either side agree in
  // S..S'''' (the Taylor coefficients a..e of the right piece against the
  // left piece's derivatives at its right end).
  const auto a = s.a(), b = s.b(), c = s.c(), d = s.d(), e = s.e(), f = s.f();
  double worst = 0.0;
  for (std::size_t i = 1; i < n; ++i) {
    const double h = x[i] - x[i - 1];
    const std::size_t k = i - 1;
    const double s0 = a[k] + h * (b[k] + h * (c[k] + h * (d[k] + h * (e[k] + h * f[k]))));
    const double s1 = b[k] + h * (2 * c[k] + h * (3 * d[k] + h * (4 * e[k] + h * 5 * f[k])));
    const double s2 = 2 * c[k] + h * (6 * d[k] + h * (12 * e[k] + h * 20 * f[k]));
    const double s3 = 6 * d[k] + h * (24 * e[k] + h * 60 * f[k]);
    const double s4 = 24 * e[k] + h * 120 * f[k];
    worst = std::max({worst, std::abs(s0 - a[i]), std::abs(s1 - b[i]), std::abs(s2 - 2 * c[i]) * 1e-1,
                      std::abs(s3 - 6 * d[i]) * 1e-2, std::abs(s4 - 24 * e[i]) * 1e-3});
  }
  CHECK(worst <= 1e-8);
  // A bound above the smooth limit's chi-square: the least Int S'''^2 curve
  // from rest to rest, which is the 3-4-5 polynomial.
  std::vector<double> exact(n + 1);
  for (std::size_t i = 0; i <= n; ++i) exact[i] = law(x[i]);
  const SmoothingSpline limit = SmoothingSpline::fit_quintic_at_rest(x, exact, dy, 1e6, 0.0, 1.0);
  for (double t = 0.0; t <= 2.0; t += 0.01) {
    CHECK(std::abs(limit.at(t).s - law(t)) <= 1e-9);
    CHECK(std::abs(limit.third_derivative(t) - (60.0 - 360.0 * (t / 2) + 360.0 * (t / 2) * (t / 2)) / 8.0) <= 1e-5);
  }
  // The cubic's rest fit of the same rows is another curve (the penalty differs).
  const SmoothingSpline cubic = SmoothingSpline::fit_at_rest(x, y, dy, sm, 0.0, 1.0);
  CHECK(cubic.degree() == 3);
  CHECK(std::abs(cubic.at(0.5).d2s - s.at(0.5).d2s) > 1e-4);
}
