// High-precision reference for the model's RK4: the same
// Rk4Integrator::integrate code, instantiated for double and for
// boost::multiprecision::cpp_bin_float_50, on the return-spring chain of
// thesis A.3 with the follower held fixed.
//
// Why this sub-problem: it is a piece of the model (the surge masses), it is
// linear, so it has a closed form q(t) = sum_k phi_k (phi_k^T M q0) cos(w_k t)
// that can be evaluated to ~45 digits, and it goes through exactly the code
// path the model's simulation uses (solvers/rk4_integrator.h). Its modal
// frequencies are known exactly, 2, 4, 6 sqrt(K0/M0) (A.12).
//
// What is verified:
//  a. double and 50-digit RK4 agree to 1e-12 of the displacement amplitude
//     at every output point, for every step size used below;
//  b. against the closed form, the 50-digit error falls by 16 per step
//     halving (order 4 within 0.1, three halvings), and the double error
//     equals the 50-digit error to 1e-12 of the amplitude, i.e. what the
//     double run deviates by is RK4 truncation error, not rounding;
//  c. the closed form itself: the 50-digit generalised eigenproblem (Jacobi)
//     gives 2, 4, 6 sqrt(K0/M0) to 1e-40, with M-orthonormal mode shapes
//     that are exact null vectors of K - w^2 M and reproduce q0 at t = 0.
#include <catch2/catch.hpp>

#include <boost/multiprecision/cpp_bin_float.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "solvers/rk4_integrator.h"

using namespace coscad;

namespace {

using Mp = boost::multiprecision::cpp_bin_float_50;
using Vec3 = std::array<Mp, 3>;
using Mat3 = std::array<Vec3, 3>;

// The chain with the follower fixed, q = (y4, y5, y6): M q'' = -K q (A.3).
struct ChainMatrices {
  Mp m0, k0;
  Vec3 mass;  // diag(M3, M2, M1)
  Mat3 stiffness;
};

ChainMatrices make_chain() {
  ChainMatrices c;
  c.m0 = Mp("0.068") / 2;  // M0 = M_rs / 2, M_rs = 0.068 kg
  c.k0 = Mp("2.1e4");      // K0 = K_rs = 2.1e4 N/m
  const Mp m3 = Mp(8) / 15 * c.m0, m2 = Mp(4) / 9 * c.m0, m1 = Mp(8) / 15 * c.m0;
  const Mp k4 = Mp(16) / 5 * c.k0, k3 = Mp(16) / 3 * c.k0, k2 = Mp(16) / 3 * c.k0,
           k1 = Mp(16) / 5 * c.k0;
  c.mass = {m3, m2, m1};
  c.stiffness = {Vec3{k4 + k3, -k3, Mp(0)}, Vec3{-k3, k3 + k2, -k2}, Vec3{Mp(0), -k2, k2 + k1}};
  return c;
}

// First-order form x = (q, q'), x' = (q', -M^-1 K q); coefficients are the
// 50-digit ones rounded once to Scalar.
template <class Scalar>
struct ChainSystem {
  std::array<std::array<Scalar, 3>, 3> accel;  // M^-1 K
  explicit ChainSystem(const ChainMatrices& c) {
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j) accel[i][j] = static_cast<Scalar>(c.stiffness[i][j] / c.mass[i]);
  }
  std::size_t size() const { return 6; }
  void rhs(const Scalar&, std::span<const Scalar> x, std::span<Scalar> dx) const {
    for (std::size_t i = 0; i < 3; ++i) {
      dx[i] = x[3 + i];
      dx[3 + i] = -(accel[i][0] * x[0] + accel[i][1] * x[1] + accel[i][2] * x[2]);
    }
  }
};

// Modes of K phi = w^2 M phi: cyclic Jacobi on S = M^-1/2 K M^-1/2, then
// phi = M^-1/2 u, so that phi_k^T M phi_l = delta_kl. Sorted by frequency.
struct Modes {
  Vec3 omega;
  Mat3 shape;  // shape[k] = phi_k
};

Modes solve_modes(const ChainMatrices& c) {
  Vec3 inv_sqrt_m;
  for (std::size_t i = 0; i < 3; ++i) inv_sqrt_m[i] = 1 / sqrt(c.mass[i]);
  Mat3 a, v{};
  for (std::size_t i = 0; i < 3; ++i) {
    v[i][i] = 1;
    for (std::size_t j = 0; j < 3; ++j) a[i][j] = inv_sqrt_m[i] * c.stiffness[i][j] * inv_sqrt_m[j];
  }
  const Mp scale = abs(a[0][0]) + abs(a[1][1]) + abs(a[2][2]);
  const Mp off_tol = scale * std::numeric_limits<Mp>::epsilon() / 100;
  constexpr int kMaxSweeps = 50;  // quadratic convergence needs a handful
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    if (abs(a[0][1]) + abs(a[0][2]) + abs(a[1][2]) <= off_tol) break;
    for (std::size_t p = 0; p < 2; ++p) {
      for (std::size_t q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0) continue;
        // Rotation zeroing a[p][q] (Rutishauser's stable form).
        const Mp theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const Mp t = (theta >= 0 ? 1 : -1) / (abs(theta) + sqrt(theta * theta + 1));
        const Mp cs = 1 / sqrt(t * t + 1), sn = t * cs;
        for (std::size_t k = 0; k < 3; ++k) {  // A <- A P
          const Mp akp = a[k][p], akq = a[k][q];
          a[k][p] = cs * akp - sn * akq;
          a[k][q] = sn * akp + cs * akq;
        }
        for (std::size_t k = 0; k < 3; ++k) {  // A <- P^T A
          const Mp apk = a[p][k], aqk = a[q][k];
          a[p][k] = cs * apk - sn * aqk;
          a[q][k] = sn * apk + cs * aqk;
        }
        for (std::size_t k = 0; k < 3; ++k) {  // V <- V P
          const Mp vkp = v[k][p], vkq = v[k][q];
          v[k][p] = cs * vkp - sn * vkq;
          v[k][q] = sn * vkp + cs * vkq;
        }
      }
    }
  }
  std::array<std::size_t, 3> order{0, 1, 2};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = i + 1; j < 3; ++j)
      if (a[order[j]][order[j]] < a[order[i]][order[i]]) std::swap(order[i], order[j]);
  Modes m;
  for (std::size_t k = 0; k < 3; ++k) {
    m.omega[k] = sqrt(a[order[k]][order[k]]);
    for (std::size_t i = 0; i < 3; ++i) m.shape[k][i] = inv_sqrt_m[i] * v[i][order[k]];
  }
  return m;
}

// q(t) for q(0) = q0, q'(0) = 0.
struct ClosedForm {
  Modes modes;
  Vec3 participation;  // phi_k^T M q0
  ClosedForm(const ChainMatrices& c, const Vec3& q0) : modes(solve_modes(c)) {
    for (std::size_t k = 0; k < 3; ++k) {
      participation[k] = 0;
      for (std::size_t i = 0; i < 3; ++i) participation[k] += modes.shape[k][i] * c.mass[i] * q0[i];
    }
  }
  Vec3 operator()(const Mp& t) const {
    Vec3 q{Mp(0), Mp(0), Mp(0)};
    for (std::size_t k = 0; k < 3; ++k) {
      const Mp amp = participation[k] * cos(modes.omega[k] * t);
      for (std::size_t i = 0; i < 3; ++i) q[i] += modes.shape[k][i] * amp;
    }
    return q;
  }
};

// Initial displacement with all three modes present; zero velocity. Values
// are doubles so both runs and the closed form start from the same point.
constexpr std::array<double, 3> kQ0 = {1e-3, -0.5e-3, 0.25e-3};  // m

Vec3 q0_mp() { return {Mp(kQ0[0]), Mp(kQ0[1]), Mp(kQ0[2])}; }

// One RK4 run in Scalar; every output point's displacements, in 50 digits.
// Also returns the largest |t_reported - n dt| (computed in 50 digits).
struct Run {
  std::vector<Vec3> q;
  Mp max_time_label_error = 0;
};

template <class Scalar>
Run run_rk4(const ChainMatrices& c, double dt, std::size_t steps) {
  const ChainSystem<Scalar> system(c);
  std::vector<Scalar> x{Scalar(kQ0[0]), Scalar(kQ0[1]), Scalar(kQ0[2]), Scalar(0), Scalar(0), Scalar(0)};
  Run r;
  r.q.reserve(steps + 1);
  Rk4Integrator{}.integrate(system, x, Scalar(0), Scalar(dt), steps,
                            [&](const Scalar& t, std::span<const Scalar> s) {
                              const Mp exact_t = Mp(r.q.size()) * Mp(dt);
                              r.max_time_label_error = std::max(r.max_time_label_error, Mp(abs(Mp(t) - exact_t)));
                              r.q.push_back({Mp(s[0]), Mp(s[1]), Mp(s[2])});
                            });
  return r;
}

Mp max_abs(const Vec3& v) { return std::max({abs(v[0]), abs(v[1]), abs(v[2])}); }

Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

double as_double(const Mp& x) { return static_cast<double>(x); }

}  // namespace

TEST_CASE("Closed form of the held spring chain: 50-digit modes are 2 4 6 sqrt(K0/M0)", "[rk4][multiprecision]") {
  constexpr double kFrequencyRtol = 1e-40;  // exact to 1e-40 (50-digit arithmetic, ~1e-49 expected)
  constexpr double kModeRtol = 1e-40;       // same precision budget for the shapes
  const ChainMatrices c = make_chain();
  const ClosedForm exact(c, q0_mp());
  const Mp w0 = sqrt(c.k0 / c.m0);
  for (std::size_t k = 0; k < 3; ++k) {
    const Mp expected = 2 * Mp(k + 1) * w0;
    const Mp rel = abs(exact.modes.omega[k] / expected - 1);
    INFO("mode " << k + 1 << ": w = " << exact.modes.omega[k].str(20) << " rad/s, rel. error " << as_double(rel));
    CHECK(rel <= kFrequencyRtol);
  }
  // Shapes: (K - w^2 M) phi_k = 0 relative to |K| |phi_k|, phi_k^T M phi_l = delta_kl.
  const Mp k_norm = c.stiffness[1][1];  // largest entry of K
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec3& phi = exact.modes.shape[k];
    const Mp w2 = exact.modes.omega[k] * exact.modes.omega[k];
    Vec3 residual;
    for (std::size_t i = 0; i < 3; ++i) {
      residual[i] = -w2 * c.mass[i] * phi[i];
      for (std::size_t j = 0; j < 3; ++j) residual[i] += c.stiffness[i][j] * phi[j];
    }
    const Mp rel_residual = max_abs(residual) / (k_norm * max_abs(phi));
    INFO("mode " << k + 1 << ": eigen-residual " << as_double(rel_residual));
    CHECK(rel_residual <= kModeRtol);
    for (std::size_t l = 0; l < 3; ++l) {
      Mp dot = 0;
      for (std::size_t i = 0; i < 3; ++i) dot += phi[i] * c.mass[i] * exact.modes.shape[l][i];
      INFO("phi_" << k + 1 << "^T M phi_" << l + 1 << " = " << as_double(dot));
      CHECK(abs(dot - (k == l ? 1 : 0)) <= kModeRtol);
    }
  }
  // By hand, the null vectors of K - w^2 M at w = 2, 4, 6 sqrt(K0/M0) are
  // (1, 6/5, 1), (1, 0, -1), (1, -2, 1): check the shapes' ratios.
  const Mat3 by_hand = {Vec3{Mp(1), Mp(6) / 5, Mp(1)}, Vec3{Mp(1), Mp(0), Mp(-1)}, Vec3{Mp(1), Mp(-2), Mp(1)}};
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec3& phi = exact.modes.shape[k];
    Vec3 scaled;
    for (std::size_t i = 0; i < 3; ++i) scaled[i] = phi[i] / phi[0] - by_hand[k][i];
    INFO("mode " << k + 1 << ": shape vs. hand null vector " << as_double(max_abs(scaled)));
    CHECK(max_abs(scaled) <= kModeRtol);
  }
  // Completeness: the modal sum reproduces q0 at t = 0.
  const Vec3 q0 = q0_mp();
  CHECK(max_abs(minus(exact(Mp(0)), q0)) / max_abs(q0) <= kModeRtol);
}

TEST_CASE("RK4 in double and in 50 digits: same code and rounding below 1e-12 and order 4 against the closed form",
          "[rk4][multiprecision]") {
  // a, b: double against 50 digits, relative to the amplitude: 1e-12 leaves
  // a hundredfold margin over the expected rounding.
  // Expected rounding is ~1e-14 (n steps x eps), truncation 1e-9 .. 1e-5.
  constexpr double kAgreementRtol = 1e-12;
  constexpr double kOrderAtol = 0.1;  // house style: theoretical order within 0.1
  // The truncation error must dwarf the agreement bound at every step size,
  // or "the double error equals the 50-digit error" would hold trivially.
  constexpr double kMinTruncationOverAgreement = 1e3;
  constexpr std::size_t kPeriods = 3;  // t_end = 3 fundamental periods
  constexpr std::size_t kCoarseStepsPerPeriod = 250;  // truncation ~1e-5 of the amplitude, still asymptotic
  constexpr std::size_t kHalvings = 3;                 // house style: at least three; finest 2000 steps/period

  const ChainMatrices c = make_chain();
  const ClosedForm exact(c, q0_mp());
  const Mp pi = 4 * atan(Mp(1));
  const Mp period = 2 * pi / (2 * sqrt(c.k0 / c.m0));  // 2 pi / w_1 (A.12)

  // Each dt is a double that both runs use exactly; halving a double is
  // exact, so every finer grid contains the coarsest one point for point and
  // the closed form is needed only there. The state after n steps
  // approximates q(n dt) (the system is autonomous), so n dt in 50 digits is
  // the reference time for both runs.
  std::vector<double> dts{as_double(period / Mp(kCoarseStepsPerPeriod))};
  for (std::size_t h = 1; h <= kHalvings; ++h) dts.push_back(dts.back() / 2);
  std::vector<Vec3> q_exact;
  for (std::size_t i = 0; i <= kPeriods * kCoarseStepsPerPeriod; ++i) q_exact.push_back(exact(Mp(i) * Mp(dts.front())));
  Mp amplitude = 0;
  for (const Vec3& q : q_exact) amplitude = std::max(amplitude, max_abs(q));

  std::vector<double> err_mp, err_double;
  for (std::size_t h = 0; h <= kHalvings; ++h) {
    const std::size_t stride = std::size_t{1} << h;  // fine steps per coarse step
    const std::size_t steps = kPeriods * kCoarseStepsPerPeriod * stride;
    const double dt = dts[h];
    const Run d = run_rk4<double>(c, dt, steps);
    const Run m = run_rk4<Mp>(c, dt, steps);
    REQUIRE(d.q.size() == steps + 1);
    REQUIRE(m.q.size() == steps + 1);
    // The 50-digit run computes t in 50 digits: exactly n * dt.
    CHECK(m.max_time_label_error == 0);

    // a. Every output point.
    Mp max_diff = 0;
    for (std::size_t i = 0; i <= steps; ++i) max_diff = std::max(max_diff, max_abs(minus(d.q[i], m.q[i])));
    const double agreement = as_double(max_diff / amplitude);

    // b. Error against the closed form on the common coarse grid.
    Mp e_mp = 0, e_double = 0;
    for (std::size_t i = 0; i < q_exact.size(); ++i) {
      e_mp = std::max(e_mp, max_abs(minus(m.q[i * stride], q_exact[i])));
      e_double = std::max(e_double, max_abs(minus(d.q[i * stride], q_exact[i])));
    }
    err_mp.push_back(as_double(e_mp / amplitude));
    err_double.push_back(as_double(e_double / amplitude));

    INFO("steps/period " << kCoarseStepsPerPeriod * stride << ": |double - mp| / A = " << agreement << ", error mp "
                         << err_mp.back() << ", error double " << err_double.back());
    CHECK(agreement <= kAgreementRtol);
    CHECK(std::abs(err_double.back() - err_mp.back()) <= kAgreementRtol);
    CHECK(err_mp.back() >= kMinTruncationOverAgreement * kAgreementRtol);
  }
  for (std::size_t h = 1; h < err_mp.size(); ++h) {
    const double ratio_mp = err_mp[h - 1] / err_mp[h];
    const double ratio_double = err_double[h - 1] / err_double[h];
    INFO("halving " << h << ": error ratio mp " << ratio_mp << " (order " << std::log2(ratio_mp) << "), double "
                    << ratio_double << " (order " << std::log2(ratio_double) << ")");
    CHECK(std::abs(std::log2(ratio_mp) - Rk4Integrator::order()) <= kOrderAtol);
    CHECK(std::abs(std::log2(ratio_double) - Rk4Integrator::order()) <= kOrderAtol);
  }
}
