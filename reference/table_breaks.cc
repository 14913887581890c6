#include "reference/table_breaks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace coscad {

StepFunction StepFunction::periodic(double at_rad, double period_rad) {
  StepFunction f;
  f.at_ = at_rad;
  f.period_ = period_rad;
  return f;
}

StepFunction StepFunction::at_rest(double at_rad, double start_rad, double end_rad) {
  StepFunction f;
  f.at_ = at_rad;
  f.start_ = start_rad;
  f.end_ = end_rad;
  f.length_ = end_rad - start_rad;
  const double uk = (at_rad - start_rad) / f.length_;
  // r(1) = 1; Int_0^1 r = 1 - u_k (phi'(x_n) = 0); Int_0^1 (1 - u) r = (1 - u_k)^2 / 2
  // (phi(x_n) = 0). Solved by Cramer's rule on the 3 x 3 system in a, b, c.
  const double m[3][3] = {{1.0, 1.0, 1.0}, {1.0 / 2.0, 1.0 / 3.0, 1.0 / 4.0}, {1.0 / 6.0, 1.0 / 12.0, 1.0 / 20.0}};
  const double rhs[3] = {1.0, 1.0 - uk, 0.5 * (1.0 - uk) * (1.0 - uk)};
  const auto det = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double d = det(m);
  double sol[3];
  for (int k = 0; k < 3; ++k) {
    double a[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) a[i][j] = j == k ? rhs[i] : m[i][j];
    sol[k] = det(a) / d;
  }
  f.a_ = sol[0];
  f.b_ = sol[1];
  f.c_ = sol[2];
  return f;
}

LiftValues StepFunction::at(double x) const {
  if (period_ > 0.0) {
    double w = std::fmod(x - at_, period_);
    if (w < 0.0) w += period_;
    const double p = period_;
    return {w * w / 4.0 - w * w * w / (6.0 * p) - p * w / 12.0, w / 2.0 - w * w / (2.0 * p) - p / 12.0,
            0.5 - w / p, -1.0 / p};
  }
  if (x <= start_ || x >= end_) return {0.0, 0.0, 0.0, 0.0};  // at rest beyond (and at) the ends
  const double l = length_;
  const double u = (x - start_) / l;
  const double uk = (at_ - start_) / l;
  const double e = u >= uk && x >= at_ ? u - uk : 0.0;  // (u - u_k)_+
  const double h = x >= at_ ? 1.0 : 0.0;
  const double r = u * (a_ + u * (b_ + u * c_));
  const double r1 = u * u * (a_ / 2.0 + u * (b_ / 3.0 + u * c_ / 4.0));
  const double r2 = u * u * u * (a_ / 6.0 + u * (b_ / 12.0 + u * c_ / 20.0));
  const double dr = a_ + u * (2.0 * b_ + 3.0 * u * c_);
  return {l * l * (0.5 * e * e - r2), l * (e - r1), h - r, -dr / l};
}

namespace {

// Row k of the fit (any integer; periodic rows wrap with the angle unwrapped).
struct Rows {
  std::span<const double> x, y;
  double period;
  bool valid(long k) const { return period > 0.0 || (k >= 0 && k < static_cast<long>(x.size())); }
  double angle(long k) const {
    const long n = static_cast<long>(x.size());
    if (period <= 0.0) return x[static_cast<std::size_t>(k)];
    const long q = (k >= 0 ? k / n : -((-k + n - 1) / n));
    return x[static_cast<std::size_t>(k - q * n)] + static_cast<double>(q) * period;
  }
  double lift(long k) const {
    const long n = static_cast<long>(x.size());
    long r = k % n;
    if (r < 0) r += n;
    return y[static_cast<std::size_t>(period > 0.0 ? r : k)];
  }
};

// Solves the normal equations N c = r (N symmetric positive definite, m <= 6)
// by Cholesky and returns N^{-1} as well.
bool solve_small(std::vector<std::vector<double>> n, std::vector<double>& r, std::vector<std::vector<double>>& inv) {
  const std::size_t m = r.size();
  std::vector<std::vector<double>> l(m, std::vector<double>(m, 0.0));
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j <= i; ++j) {
      double s = n[i][j];
      for (std::size_t k = 0; k < j; ++k) s -= l[i][k] * l[j][k];
      if (i == j) {
        if (!(s > 0.0)) return false;
        l[i][i] = std::sqrt(s);
      } else {
        l[i][j] = s / l[j][j];
      }
    }
  }
  const auto solve = [&](std::vector<double>& b) {
    for (std::size_t i = 0; i < m; ++i) {
      for (std::size_t k = 0; k < i; ++k) b[i] -= l[i][k] * b[k];
      b[i] /= l[i][i];
    }
    for (std::size_t i = m; i-- > 0;) {
      for (std::size_t k = i + 1; k < m; ++k) b[i] -= l[k][i] * b[k];
      b[i] /= l[i][i];
    }
  };
  solve(r);
  inv.assign(m, std::vector<double>(m, 0.0));
  for (std::size_t j = 0; j < m; ++j) {
    std::vector<double> e(m, 0.0);
    e[j] = 1.0;
    solve(e);
    for (std::size_t i = 0; i < m; ++i) inv[i][j] = e[i];
  }
  return true;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

StepEstimate estimate_step(std::span<const double> x, std::span<const double> y, double dy, double period,
                           double at_rad, int side, double lo, double hi) {
  const Rows rows{x, y, period};
  const long n = static_cast<long>(x.size());
  // The first row at or after at_rad (unwrapped about at_rad).
  double at = at_rad;
  if (period > 0.0) {
    at = x.front() + std::fmod(at_rad - x.front(), period);
    if (at < x.front()) at += period;
    lo += at - at_rad;
    hi += at - at_rad;
  }
  long first = static_cast<long>(std::lower_bound(x.begin(), x.end(), at - 1e-12) - x.begin());
  if (period <= 0.0 && first >= n) first = n - 1;
  const double tiny = 1e-9 * (x.back() - x.front()) / static_cast<double>(n);
  std::vector<double> u, v;
  double h = 0.0;
  int left = 0, right = 0;
  bool centre = false;
  if (rows.valid(first) && std::abs(rows.angle(first) - at) <= tiny) centre = true;
  if (side <= 0) {
    for (long k = first - 1; left < kStepRows && rows.valid(k) && k > first - n; --k) {
      const double a = rows.angle(k);
      if (!(a > lo)) break;
      u.push_back(a - at), v.push_back(rows.lift(k));
      ++left;
    }
  }
  if (side >= 0) {
    for (long k = centre ? first + 1 : first; right < kStepRows && rows.valid(k) && k < first + n; ++k) {
      const double a = rows.angle(k);
      if (!(a < hi)) break;
      u.push_back(a - at), v.push_back(rows.lift(k));
      ++right;
    }
  }
  if (centre) u.push_back(0.0), v.push_back(rows.lift(first));
  StepEstimate out;
  const int need = 4;
  if ((side <= 0 && left + (side < 0 && centre ? 1 : 0) < need) || (side >= 0 && right + (side > 0 && centre ? 1 : 0) < need)) {
    return out;
  }
  for (double w : u) h = std::max(h, std::abs(w));
  h /= kStepRows;  // about the spacing: keeps the columns of order one
  const std::size_t m = side == 0 ? 6 : 4;
  std::vector<std::vector<double>> nm(m, std::vector<double>(m, 0.0));
  std::vector<double> r(m, 0.0);
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double t = u[i] / h;
    std::array<double, 6> col{};
    col[0] = 1.0, col[1] = t;
    if (side != 0) {
      col[2] = t * t, col[3] = t * t * t;
    } else if (t < 0.0) {
      col[2] = t * t, col[3] = t * t * t;
    } else {
      col[4] = t * t, col[5] = t * t * t;
    }
    for (std::size_t a = 0; a < m; ++a) {
      r[a] += col[a] * v[i];
      for (std::size_t b = 0; b < m; ++b) nm[a][b] += col[a] * col[b];
    }
  }
  std::vector<std::vector<double>> inv;
  const std::vector<double> rhs = r;
  if (!solve_small(nm, r, inv)) return out;
  // Residual: y^T y - c^T (A^T y) cancels badly; sum the residuals directly.
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double t = u[i] / h;
    double f = r[0] + r[1] * t;
    if (side != 0 || t < 0.0) f += r[2] * t * t + r[3] * t * t * t;
    else f += r[4] * t * t + r[5] * t * t * t;
    out.residual += (v[i] - f) * (v[i] - f);
  }
  (void)rhs;
  const double scale = 2.0 / (h * h);
  if (side == 0) {
    out.step = scale * (r[4] - r[2]);
    out.sd = scale * dy * std::sqrt(std::max(0.0, inv[4][4] + inv[2][2] - 2.0 * inv[2][4]));
  } else {
    out.step = (side > 0 ? scale : -scale) * r[2];
    out.sd = scale * dy * std::sqrt(std::max(0.0, inv[2][2]));
  }
  out.ok = std::isfinite(out.step);
  return out;
}

double refine_step_angle(std::span<const double> x, std::span<const double> y, double period, double at_rad,
                         double half_width, double lo, double hi) {
  const auto rss = [&](double b) {
    const StepEstimate e = estimate_step(x, y, 1.0, period, b, 0, lo, hi);
    return e.ok ? e.residual : std::numeric_limits<double>::infinity();
  };
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = at_rad - half_width, b = at_rad + half_width;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = rss(c), fd = rss(d);
  constexpr int kIterations = 40;  // 0.618^40 ~ 4e-9 of the bracket
  for (int i = 0; i < kIterations; ++i) {
    if (fc <= fd) {
      b = d, d = c, fd = fc;
      c = b - g * (b - a), fc = rss(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + g * (b - a), fd = rss(d);
    }
  }
  const double best = 0.5 * (a + b);
  return std::isfinite(rss(best)) ? best : at_rad;
}

std::vector<StepCandidate> find_steps(std::span<const double> x, std::span<const double> y, double q,
                                      double period) {
  const Rows rows{x, y, period};
  const long n = static_cast<long>(x.size());
  const long stencils = period > 0.0 ? n : n - 3;
  constexpr long kSide = 6, kGap = 2;  // background: 6 stencils each side, 2 apart from the cluster
  std::vector<StepCandidate> out;
  if (stencils < 2 * (kSide + kGap) + 3) return out;
  // E_k = 6 hbar^3 y[x_k..x_{k+3}] and its weights per row.
  std::vector<double> e(static_cast<std::size_t>(stencils));
  std::vector<std::array<double, 4>> w(static_cast<std::size_t>(stencils));
  std::vector<double> bound(static_cast<std::size_t>(stencils));
  for (long k = 0; k < stencils; ++k) {
    double xs[4];
    for (int j = 0; j < 4; ++j) xs[j] = rows.angle(k + j);
    const double hb = (xs[3] - xs[0]) / 3.0;
    double sum = 0.0, abs_sum = 0.0;
    for (int j = 0; j < 4; ++j) {
      double p = 1.0;
      for (int l = 0; l < 4; ++l)
        if (l != j) p *= (xs[j] - xs[l]);
      const double wj = 6.0 * hb * hb * hb / p;
      w[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)] = wj;
      sum += wj * rows.lift(k + j);
      abs_sum += std::abs(wj);
    }
    e[static_cast<std::size_t>(k)] = sum;
    bound[static_cast<std::size_t>(k)] = 0.5 * q * abs_sum;
  }
  const auto idx = [&](long k) {
    long r = k % stencils;
    if (r < 0) r += stencils;
    return static_cast<std::size_t>(r);
  };
  const bool wrap = period > 0.0;
  const long first = wrap ? 0 : kSide + kGap + 1, last = wrap ? stencils - 1 : stencils - kSide - kGap - 2;
  std::vector<double> sum(static_cast<std::size_t>(stencils), 0.0), bg(static_cast<std::size_t>(stencils), 0.0);
  std::vector<double> rb(static_cast<std::size_t>(stencils), 0.0), smooth(static_cast<std::size_t>(stencils), 0.0);
  for (long i = first; i <= last; ++i) {
    std::vector<double> l, r;
    double worst = 0.0;
    for (long k = 1; k <= kSide; ++k) {
      l.push_back(e[idx(i - kGap - k)]);
      r.push_back(e[idx(i + kGap + k)]);
      worst = std::max({worst, bound[idx(i - kGap - k)], bound[idx(i + kGap + k)]});
    }
    const double ml = median(l), mr = median(r);
    const double b = 0.5 * (ml + mr);
    double c = 0.0;
    // The rounding's bound on the cluster: its combined row weights, plus the
    // background's (a median of differences each within `worst`), 3 times.
    double comb[6] = {};
    for (long m = -1; m <= 1; ++m) {
      c += e[idx(i + m)] - b;
      for (int j = 0; j < 4; ++j) comb[m + 1 + j] += w[idx(i + m)][static_cast<std::size_t>(j)];
    }
    double cb = 0.0;
    for (double v : comb) cb += std::abs(v);
    const std::size_t s = static_cast<std::size_t>(i);
    sum[s] = c;
    bg[s] = b;
    rb[s] = 0.5 * q * cb + 3.0 * worst;
    smooth[s] = std::max(std::abs(ml), std::abs(mr));
  }
  for (long i = first; i <= last; ++i) {
    const std::size_t s = static_cast<std::size_t>(i);
    if (!(std::abs(sum[s]) > rb[s])) continue;
    bool is_max = true;
    for (long m = -2; m <= 2 && is_max; ++m) {
      if (m == 0) continue;
      const long j = i + m;
      if (!wrap && (j < first || j > last)) continue;
      const double other = std::abs(sum[idx(j)]);
      if (other > std::abs(sum[s]) || (other == std::abs(sum[s]) && m < 0)) is_max = false;
    }
    if (!is_max) continue;
    // Centroid over five stencils: a step at x_j + t h puts (1-t)^2/2,
    // (1 + 2t - 2t^2)/2, t^2/2 of J h^2 on the stencils starting at rows
    // j-2, j-1, j, whose mean index is j - 1.5 + t: the step is at row
    // position (mean stencil + 1.5).
    double mass = 0.0, moment = 0.0;
    for (long m = -2; m <= 2; ++m) {
      const double v = e[idx(i + m)] - bg[s];
      mass += v;
      moment += static_cast<double>(m) * v;
    }
    double pos = static_cast<double>(i) + moment / mass + 1.5;
    pos = std::clamp(pos, static_cast<double>(i) - 1.0, static_cast<double>(i) + 4.0);
    const long k0 = static_cast<long>(std::floor(pos));
    const double frac = pos - static_cast<double>(k0);
    if (!wrap && (k0 < 0 || k0 + 1 >= n)) continue;
    double at = rows.angle(k0) + frac * (rows.angle(k0 + 1) - rows.angle(k0));
    if (wrap) {
      at = x.front() + std::fmod(at - x.front(), period);
      if (at < x.front()) at += period;
    }
    out.push_back({at, sum[s], rb[s], smooth[s]});
  }
  std::sort(out.begin(), out.end(), [](const StepCandidate& a, const StepCandidate& b) { return a.at_rad < b.at_rad; });
  return out;
}

}  // namespace coscad
