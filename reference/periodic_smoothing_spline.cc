// The periodic smoothing spline (SmoothingSpline::fit_periodic): the cyclic
// system; the iteration on p is the natural fit's (smoothing_spline_internal.h).
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "reference/banded_ldlt.h"
#include "reference/input_error.h"
#include "reference/smoothing_spline.h"
#include "reference/smoothing_spline_internal.h"

namespace coscad {

using smoothing_spline_detail::iterate_on_p;
using smoothing_spline_detail::validate;

namespace {

// ---- Periodic variant -------------------------------------------------
// The same problem on a circle: knots x_0 < ... < x_{n-1} < x_0 + P, every
// index taken modulo n, h_{n-1} = x_0 + P - x_{n-1}. Q and T become cyclic
// (Q is then symmetric), c has no end conditions, and M = p Q D^2 Q + T is
// cyclic pentadiagonal. Its LDL^T factor keeps the band except in the last
// two rows, which fill in (the corner entries): the envelope factorisation of
// banded_ldlt.h stores each row from its first non-zero column, O(n) work
// and storage.

struct CyclicProblem {
  std::size_t n;            // knots in one period = intervals
  std::vector<double> h;    // h_i, i < n, the last one across the wrap
  std::vector<double> dy2;
  std::vector<double> qy;   // Q y
  std::vector<std::array<double, 5>> t, b;  // row i: offsets -2..2 of T and Q D^2 Q
  // M's envelope: row i from column i - 2, the last two rows from column 0
  // (their wrapped entries at columns 0 and 1 and the fill between).
  EnvelopeProfile envelope;
};

struct CyclicPass {
  std::vector<double> c, v;
  double e = 0.0, f = 0.0;
  bool finite = true;
  EnvelopeLdlt factor;  // of M = p Q D^2 Q + T

  explicit CyclicPass(EnvelopeLdlt m) : factor(std::move(m)) {}
};

EnvelopeProfile cyclic_envelope(std::size_t n) {
  std::vector<std::size_t> first(n);
  for (std::size_t i = 0; i < n; ++i) first[i] = i + 2 >= n ? 0 : (i >= 2 ? i - 2 : 0);
  return EnvelopeProfile(std::move(first));
}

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
  pr.envelope = cyclic_envelope(n);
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

CyclicPass cyclic_solve(const CyclicProblem& pr, double p) {
  const std::size_t n = pr.n;
  CyclicPass pass(EnvelopeLdlt(pr.envelope, SumOrder::inward));
  EnvelopeLdlt& m = pass.factor;
  // Row i's entries of the lower triangle: offsets -1, -2 and, for the last
  // two rows, the wrapped +2, +1 entries at columns 0, 1.
  for (std::size_t i = 0; i < n; ++i) {
    for (int off = -2; off <= 2; ++off) {
      const std::size_t col = (i + n + static_cast<std::size_t>(off + 2) - 2) % n;
      if (col > i) continue;
      const std::size_t o = static_cast<std::size_t>(off + 2);
      m(i, col) += p * pr.b[i][o] + pr.t[i][o];
    }
  }
  // Factored and solved in the order of the envelope solver this fit was
  // written with (SumOrder::inward).
  m.factor();
  pass.c = pr.qy;
  m.solve(pass.c);
  const std::vector<double> qc = cyclic_q_times(pr, pass.c);
  pass.v.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    pass.v[k] = pr.dy2[k] * qc[k];
    pass.e += pass.v[k] * qc[k];
  }
  pass.f = p * (p * pass.e);
  pass.finite = std::isfinite(pass.f) && m.positive_definite();
  return pass;
}

double cyclic_derivative_term(const CyclicProblem& pr, const CyclicPass& pass) {
  std::vector<double> w = cyclic_q_times(pr, pass.v);
  return pass.factor.inverse_form(w);
}

}  // namespace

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

}  // namespace coscad
