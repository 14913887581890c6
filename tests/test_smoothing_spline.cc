// Reinsch smoothing spline (thesis 4.24-4.28): interpolation against a dense
// natural-spline solver, the constraint, the least-squares-line limit,
// agreement with a dense penalised least-squares formulation at the same p,
// exact reproduction of lines and natural splines, continuity and end
// conditions, bad input, and a case shaped like the thesis's machined lift.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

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
