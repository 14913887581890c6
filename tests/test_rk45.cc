// Dormand-Prince 5(4): tolerance proportionality, order and error constant by
// step halving, dense output, event location (contact lift-off, velocity
// zeros, impacts, touches), bad settings, hard failures and work statistics.
#include <catch2/catch.hpp>

#include "tests/tolerance_limit_checks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "solvers/rk45_integrator.h"
#include "tests/ode_test_systems.h"
#include "tests/plain_view.h"

using namespace coscad;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kGravity = 9.81;  // m/s^2

using testing::Oscillator;
using testing::oscillator_error;

auto ignore_output = [](double, std::span<const double>) {};

// Least-squares slope of y against x.
double fit_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Counts every rhs call, to check the statistics against the truth.
template <class System>
struct Counting {
  System inner;
  std::size_t* calls;
  std::size_t size() const { return inner.size(); }
  void rhs(double t, std::span<const double> x, std::span<double> dx) const {
    ++*calls;
    inner.rhs(t, x, dx);
  }
};

struct EventRecord {
  double t;
  std::size_t k;
  int direction;
};

// Rk45Stats identity: 6 rhs calls per attempt (FSAL), plus probes and restarts.
std::size_t expected_rhs_calls(const Rk45Stats& s) {
  return 6 * (s.steps + s.rejected_steps) + s.initial_step_probes + s.restarts;
}

}  // namespace

TEST_CASE("DOPRI5 tableau is consistent", "[rk45]") {
  using T = Dopri5Tableau;
  constexpr double kCoefficientTol = 1e-15;  // rounding of the rational coefficients
  for (int i = 0; i < T::kStages; ++i) {
    double row_sum = 0.0;
    for (int j = 0; j < i; ++j) row_sum += T::a[i][j];
    INFO("stage " << i + 1);
    CHECK(std::abs(row_sum - T::c[i]) <= kCoefficientTol);
  }
  // Quadrature conditions sum b c^q = 1/(q+1): order 5 for b, 4 for b_hat.
  for (int q = 0; q <= 4; ++q) {
    double sum_b = 0.0, sum_bhat = 0.0;
    for (int i = 0; i < T::kStages; ++i) {
      sum_b += T::b[i] * std::pow(T::c[i], q);
      sum_bhat += T::b_hat[i] * std::pow(T::c[i], q);
    }
    INFO("q = " << q);
    CHECK(std::abs(sum_b - 1.0 / (q + 1)) <= kCoefficientTol);
    if (q <= 3) CHECK(std::abs(sum_bhat - 1.0 / (q + 1)) <= kCoefficientTol);
  }
  for (int i = 0; i < T::kStages; ++i) {
    CHECK(std::abs(T::e[i] - (T::b[i] - T::b_hat[i])) <= kCoefficientTol);
  }
  // Stability function: the z^6 coefficient b^T A^5 1 is 1/600 (Hairer II.4).
  std::vector<double> v(T::kStages, 1.0);
  for (int power = 0; power < 5; ++power) {
    std::vector<double> next(T::kStages, 0.0);
    for (int i = 0; i < T::kStages; ++i) {
      for (int j = 0; j < i; ++j) next[i] += T::a[i][j] * v[j];
    }
    v = next;
  }
  double z6 = 0.0;
  for (int i = 0; i < T::kStages; ++i) z6 += T::b[i] * v[i];
  CHECK(std::abs(z6 - 1.0 / 600.0) <= kCoefficientTol);
}

TEST_CASE("Global error is proportional to the tolerance", "[rk45]") {
  constexpr double kSlopeTol = 0.3;  // brief: slope 1 +- 0.3 (theory: err ~ tol, Hairer II.4)
  constexpr double kScale = 1.0;     // oscillator amplitude: atol = rtol * scale
  constexpr double kTEnd = 10.0;     // ten periods, so the error is a global one
  const Oscillator osc;
  std::vector<double> log_tol, log_err;
  for (double rtol : {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
    Rk45Options options;
    options.rtol = rtol;
    options.atol = rtol * kScale;
    std::vector<double> x{1.0, 0.0};
    Rk45Integrator(options).integrate(osc, x, 0.0, kTEnd, {}, ignore_output);
    const double err = oscillator_error(osc, kTEnd, x);
    INFO("rtol " << rtol << ": error " << err);
    REQUIRE(err > 0.0);
    log_tol.push_back(std::log(rtol));
    log_err.push_back(std::log(err));
  }
  const double slope = fit_slope(log_tol, log_err);
  INFO("slope of log(error) against log(rtol): " << slope);
  CHECK(std::abs(slope - 1.0) <= kSlopeTol);
}

TEST_CASE("Fixed steps: order 5 and the error constant by step halving", "[rk45]") {
  constexpr double kOrderTol = 0.2;    // brief: observed order 5 +- 0.2
  constexpr double kRatioRtol = 0.05;  // 2^5 = 32 up to O((w h)^2) terms, <= 2 % at w h = 0.13
  // Error constant: R(z) = e^z (1 + z^6/3600 + O(z^7)) and the z^7 term is in
  // quadrature, so after time T the error is w^6 T h^5 / 3600 (1 + O((w h)^2)).
  constexpr double kConstantRtol = 0.01;  // O((w h)^2) <= 0.6 % from w h = 0.063 down
  constexpr double kTEnd = 1.0;
  const Oscillator osc;
  const std::vector<int> step_counts{50, 100, 200, 400};
  std::vector<double> errors;
  for (int steps : step_counts) {
    Rk45Options options;
    options.fixed_step = kTEnd / steps;
    std::vector<double> x{1.0, 0.0};
    const Rk45Stats stats =
        Rk45Integrator(options).integrate(osc, x, 0.0, kTEnd, {}, ignore_output);
    REQUIRE(stats.steps == static_cast<std::size_t>(steps));
    REQUIRE(stats.rejected_steps == 0);
    errors.push_back(oscillator_error(osc, kTEnd, x));
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double ratio = errors[i - 1] / errors[i];
    const double order = std::log2(ratio);
    INFO("halving " << i << ": error ratio " << ratio << ", observed order " << order);
    CHECK(std::abs(order - Rk45Integrator::order()) <= kOrderTol);
    CHECK(std::abs(ratio / 32.0 - 1.0) <= kRatioRtol);
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double h = kTEnd / step_counts[i];
    const double predicted = std::pow(osc.w, 6) * kTEnd * std::pow(h, 5) / 3600.0;
    INFO("h = " << h << ": error " << errors[i] << ", predicted " << predicted);
    CHECK(std::abs(errors[i] / predicted - 1.0) <= kConstantRtol);
  }
}

TEST_CASE("Dense output on a uniform grid matches the closed form", "[rk45]") {
  constexpr double kRtol = 1e-8;
  constexpr double kScale = 1.0;  // amplitude: atol = rtol * scale
  // The global error grows by ~1.3 tol per period (the slope test measures
  // 1.3e-7 after ten periods at rtol 1e-8), so ~2.6 tol after two; the
  // interpolant adds a local error of order tol. Measured max: 2.6e-8.
  constexpr double kErrorFactor = 5.0;
  constexpr double kTEnd = 2.0;  // two periods
  constexpr double kDt = 1e-3;   // far finer than the steps (~1/70 s at this tolerance)
  constexpr std::size_t kPoints = 2000;
  const Oscillator osc;
  Rk45Options options;
  options.rtol = kRtol;
  options.atol = kRtol * kScale;
  const Rk45Integrator integrator(options);
  const std::vector<double> grid = uniform_grid(0.0, kDt, kPoints);
  REQUIRE(grid.back() == kTEnd);

  std::vector<double> step_ends;
  std::vector<double> times;
  std::vector<double> last_reported;
  double max_error = 0.0;
  std::vector<double> x{1.0, 0.0};
  const Rk45Stats stats = integrator.integrate(
      osc, x, 0.0, kTEnd, grid,
      [&](double t, std::span<const double> xt) {
        times.push_back(t);
        max_error = std::max(max_error, oscillator_error(osc, t, xt));
        last_reported.assign(xt.begin(), xt.end());
      },
      NoEvents{}, [](double, std::span<double>, std::size_t, int) {},
      [&](const Dopri5DenseOutput& step) { step_ends.push_back(step.t_end()); });

  SECTION("the observer sees every grid time once, exactly, accurately") {
    REQUIRE(times == grid);
    INFO("max error on the grid " << max_error << " for rtol " << kRtol);
    CHECK(max_error <= kErrorFactor * kRtol * kScale);
    // Most grid times fall strictly inside steps: the dense output did the work.
    std::size_t inside = 0;
    for (double t : grid) {
      if (std::find(step_ends.begin(), step_ends.end(), t) == step_ends.end() && t > 0.0) ++inside;
    }
    constexpr std::size_t kMinPointsPerStep = 10;  // ~28 measured: steps are ~0.028 s here
    CHECK(stats.steps * kMinPointsPerStep < grid.size());
    CHECK(inside == grid.size() - 2);  // all but t0 and t_end, which are step ends
  }

  SECTION("output does not shorten steps: the step sequence is independent of the grid") {
    std::vector<double> x_plain{1.0, 0.0};
    const Rk45Stats plain = integrator.integrate(osc, x_plain, 0.0, kTEnd, {}, ignore_output);
    CHECK(plain.steps == stats.steps);
    CHECK(plain.rejected_steps == stats.rejected_steps);
    CHECK(x_plain == x);
    CHECK(last_reported == x);  // grid time t_end reports the final state exactly
  }
}

TEST_CASE("Dense output reproduces each step's end state exactly and is continuous", "[rk45]") {
  const Oscillator osc;
  constexpr double kRtol = 1e-7;  // loose enough for long steps with large state changes
  constexpr double kTEnd = 1.0;
  Rk45Options options;
  options.rtol = kRtol;
  options.atol = kRtol;
  // Continuity at the step end: the polynomial evaluated one ulp before t_end
  // differs from x_{n+1} by rounding only (a few ulps of the state, scale 2 pi).
  constexpr double kContinuityTol = 1e-13;
  std::vector<double> previous_end;
  std::size_t steps_seen = 0;
  std::vector<double> u(2), x{1.0, 0.0};
  Rk45Integrator(options).integrate(
      osc, x, 0.0, kTEnd, {}, ignore_output, NoEvents{},
      [](double, std::span<double>, std::size_t, int) {},
      [&](const Dopri5DenseOutput& step) {
        ++steps_seen;
        const std::vector<double> begin(step.state_begin().begin(), step.state_begin().end());
        const std::vector<double> end(step.state_end().begin(), step.state_end().end());
        if (!previous_end.empty()) CHECK(begin == previous_end);  // next step starts there
        step.evaluate(step.t_end(), u);
        CHECK(u == end);
        step.evaluate(step.t_begin(), u);
        CHECK(u == begin);
        step.evaluate(std::nextafter(step.t_end(), step.t_begin()), u);
        CHECK(std::abs(u[0] - end[0]) <= kContinuityTol);
        CHECK(std::abs(u[1] - end[1]) <= kContinuityTol);
        previous_end = end;
      });
  CHECK(steps_seen > 1);
  CHECK(previous_end == x);
}

TEST_CASE("Dense output ends are exact even where the polynomial form would round", "[rk45]") {
  // x0 + (x1 - x0) loses x1 when |x1| << |x0|: 1 + (1e-20 - 1) == 0.
  constexpr double kBig = 1.0;
  constexpr double kTiny = 1e-20;
  Dopri5DenseOutput step(1);
  std::array<std::vector<double>, Dopri5Tableau::kStages> k;
  for (auto& kj : k) kj.assign(1, -1.0);  // any finite stage derivatives
  const std::vector<double> x0{kBig}, x1{kTiny};
  step.assign(2.0, 3.0, x0, x1, k);
  REQUIRE(kBig + (kTiny - kBig) != kTiny);  // the premise of this test
  std::vector<double> u(1);
  step.evaluate(3.0, u);
  CHECK(u[0] == kTiny);
  step.evaluate(2.0, u);
  CHECK(u[0] == kBig);
  CHECK_THROWS_AS(step.evaluate(3.5, u), std::out_of_range);
}

TEST_CASE("Dense output is a 4th-order continuous extension", "[rk45]") {
  // One step from the exact state: the midpoint error is a local error O(h^5),
  // so halving h divides it by 32 (a wrong d_j would drop the order).
  constexpr double kRatioRtol = 0.1;  // measured 33.9 and 32.5 at w h = 0.16, 0.08
  const Oscillator osc;
  std::vector<double> errors;
  for (double h : {0.05, 0.025, 0.0125}) {
    Rk45Options options;
    options.fixed_step = h;
    std::vector<double> x{1.0, 0.0}, mid;
    const std::vector<double> grid{0.5 * h};
    Rk45Integrator(options).integrate(osc, x, 0.0, h, grid, [&](double, std::span<const double> s) {
      mid.assign(s.begin(), s.end());
    });
    REQUIRE(mid.size() == 2);
    errors.push_back(oscillator_error(osc, 0.5 * h, mid));
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double ratio = errors[i - 1] / errors[i];
    INFO("halving " << i << ": midpoint error ratio " << ratio);
    CHECK(std::abs(ratio / 32.0 - 1.0) <= kRatioRtol);
  }
}

TEST_CASE("Lift-off of a mass on a vibrating platform is located", "[rk45][events]") {
  // Platform z(t) = A sin(W t); a mass resting on it feels N = m (g + z'') =
  // m (g - W^2 z) while in contact; it separates when sin(W t) = g / (A W^2).
  constexpr double kEventTimeTol = 1e-9;       // brief: separation within 1e-9 s
  constexpr double kStateTol = 1e-9;           // m: rtol 1e-10 on a 1 cm, 0.6 m/s motion
  constexpr double kVelocityTol = 1e-7;        // m/s: the same relative accuracy on v ~ W z
  constexpr double kMass = 0.5;                // kg
  constexpr double kAmplitude = 0.01;          // m
  constexpr double kOmega = 2.0 * kPi * 10.0;  // rad/s: A W^2 = 3.9 g, so it lifts off
  constexpr double kTEnd = 0.02;               // well before the mass comes down again
  const double t_sep = std::asin(kGravity / (kAmplitude * kOmega * kOmega)) / kOmega;
  enum class Mode { kContact, kFlight };
  Mode mode = Mode::kContact;

  struct MassOnPlatform {
    const Mode* mode;
    std::size_t size() const { return 2; }
    void rhs(double, std::span<const double> x, std::span<double> dx) const {
      dx[0] = x[1];
      dx[1] = (*mode == Mode::kContact) ? -kOmega * kOmega * x[0] : -kGravity;
    }
  };
  // Contact force from the state; identically zero in flight (no reversal there).
  const auto contact_force =
      make_event_functions(1, [&](double, std::span<const double> x, std::span<double> g) {
        g[0] = (mode == Mode::kContact) ? kMass * (kGravity - kOmega * kOmega * x[0]) : 0.0;
      });
  std::vector<EventRecord> events;
  constexpr double kRtol = 1e-10;  // tight, so the event error is the root finder's
  constexpr double kAtol = 1e-12;  // 1e-10 of the 1 cm amplitude
  constexpr double kGridDt = 1e-3;
  constexpr std::size_t kGridPoints = 20;  // t = 0 .. 20 ms
  std::vector<double> x{0.0, kAmplitude * kOmega};
  Rk45Options options;
  options.rtol = kRtol;
  options.atol = kAtol;
  const std::vector<double> grid = uniform_grid(0.0, kGridDt, kGridPoints);
  double max_contact_error = 0.0;
  const Rk45Stats stats = Rk45Integrator(options).integrate(
      MassOnPlatform{&mode}, x, 0.0, kTEnd, grid,
      [&](double t, std::span<const double> xt) {
        if (t < t_sep) {
          max_contact_error =
              std::max(max_contact_error, std::abs(xt[0] - kAmplitude * std::sin(kOmega * t)));
        }
      },
      contact_force,
      [&](double t, std::span<double>, std::size_t k, int direction) {
        events.push_back({t, k, direction});
        mode = Mode::kFlight;
      });

  REQUIRE(events.size() == 1);
  CHECK(stats.events_located == 1);
  CHECK(events[0].k == 0);
  CHECK(events[0].direction == -1);  // the contact force fell through zero
  INFO("located " << events[0].t << " s, analytic " << t_sep << " s, error " << events[0].t - t_sep
                  << " s");
  CHECK(std::abs(events[0].t - t_sep) <= kEventTimeTol);
  CHECK(max_contact_error <= kStateTol);
  // After lift-off the mass flies ballistically from the separation state.
  const double z0 = kAmplitude * std::sin(kOmega * t_sep);
  const double v0 = kAmplitude * kOmega * std::cos(kOmega * t_sep);
  const double tau = kTEnd - t_sep;
  const double z_flight = z0 + v0 * tau - 0.5 * kGravity * tau * tau;
  REQUIRE(z_flight > kAmplitude * std::sin(kOmega * kTEnd));  // still airborne at t_end
  CHECK(std::abs(x[0] - z_flight) <= kStateTol);
  CHECK(std::abs(x[1] - (v0 - kGravity * tau)) <= kVelocityTol);
}

TEST_CASE("Velocity zeros of a damped oscillator are located", "[rk45][events]") {
  // y'' + 2 zeta w y' + w^2 y = 0, y(0) = 1, y'(0) = 0:
  // y' = -(w^2 / wd) e^{-zeta w t} sin(wd t), zero at t = k pi / wd.
  constexpr double kEventTimeTol = 1e-9;  // brief: within 1e-9 s
  constexpr double kOmega = 2.0 * kPi;
  constexpr double kZeta = 0.05;
  constexpr double kTEnd = 3.2;  // six half periods of the damped motion
  const double wd = kOmega * std::sqrt(1.0 - kZeta * kZeta);
  struct Damped {
    std::size_t size() const { return 2; }
    void rhs(double, std::span<const double> x, std::span<double> dx) const {
      dx[0] = x[1];
      dx[1] = -2.0 * kZeta * kOmega * x[1] - kOmega * kOmega * x[0];
    }
  };
  const auto velocity = make_event_functions(
      1, [](double, std::span<const double> x, std::span<double> g) { g[0] = x[1]; });
  std::vector<EventRecord> events;
  constexpr double kRtol = 1e-10;  // tight, so the event error is the root finder's
  constexpr double kAtol = 1e-12;
  std::vector<double> x{1.0, 0.0};  // g = 0 at t0: not an event
  Rk45Options options;
  options.rtol = kRtol;
  options.atol = kAtol;
  const Rk45Stats stats = Rk45Integrator(options).integrate(
      Damped{}, x, 0.0, kTEnd, {}, ignore_output, velocity,
      [&](double t, std::span<double>, std::size_t k, int direction) {
        events.push_back({t, k, direction});
      });
  const auto expected = static_cast<std::size_t>(std::floor(kTEnd * wd / kPi));
  REQUIRE(expected == 6);
  REQUIRE(events.size() == expected);
  CHECK(stats.events_located == expected);
  double worst = 0.0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const double t_exact = static_cast<double>(i + 1) * kPi / wd;
    worst = std::max(worst, std::abs(events[i].t - t_exact));
    INFO("event " << i << " at " << events[i].t << ", error " << events[i].t - t_exact);
    CHECK(std::abs(events[i].t - t_exact) <= kEventTimeTol);
    // Starts moving down (y' < 0), so the first zero is a rise, then they alternate.
    CHECK(events[i].direction == (i % 2 == 0 ? +1 : -1));
  }
  INFO("worst velocity-zero error " << worst);
  CHECK(worst <= kEventTimeTol);
}

TEST_CASE("Impacts with a state jump fire once each at the analytic times", "[rk45][events]") {
  // Ball dropped from 1 m, restitution e: impacts at t1 = sqrt(2 h / g) and
  // t_{k+1} = t_k + 2 e^k g t1 / g. The callback reverses the velocity; the
  // height restarts at ~0, which must not fire again on take-off.
  constexpr double kEventTimeTol = 1e-9;  // as for the other contact events
  constexpr double kHeight = 1.0;
  constexpr double kRestitution = 0.8;
  constexpr double kTEnd = 3.0;  // six impacts (the seventh is at 3.12 s)
  // Free flight is a quadratic, integrated exactly, so unbounded steps would
  // grow past whole flights (two reversals in one step are invisible, see the
  // header): bound the step well below the shortest flight here (0.30 s).
  constexpr double kMaxStep = 0.05;
  struct Ball {
    std::size_t size() const { return 2; }
    void rhs(double, std::span<const double> x, std::span<double> dx) const {
      dx[0] = x[1];
      dx[1] = -kGravity;
    }
  };
  const auto height = make_event_functions(
      1, [](double, std::span<const double> x, std::span<double> g) { g[0] = x[0]; });
  std::vector<EventRecord> events;
  std::vector<double> x{kHeight, 0.0};
  std::size_t calls = 0;
  Rk45Options options;
  options.max_step = kMaxStep;
  const Rk45Stats stats = Rk45Integrator(options).integrate(
      Counting<Ball>{Ball{}, &calls}, x, 0.0, kTEnd, {}, ignore_output, height,
      [&](double t, std::span<double> xe, std::size_t k, int direction) {
        events.push_back({t, k, direction});
        xe[1] = -kRestitution * xe[1];
      });
  std::vector<double> expected{std::sqrt(2.0 * kHeight / kGravity)};
  const double v1 = kGravity * expected[0];
  for (int k = 1; expected.back() < kTEnd; ++k) {
    expected.push_back(expected.back() + 2.0 * std::pow(kRestitution, k) * v1 / kGravity);
  }
  expected.pop_back();
  REQUIRE(expected.size() == 6);
  REQUIRE(events.size() == expected.size());
  for (std::size_t i = 0; i < events.size(); ++i) {
    INFO("impact " << i << " at " << events[i].t << ", error " << events[i].t - expected[i]);
    CHECK(std::abs(events[i].t - expected[i]) <= kEventTimeTol);
    CHECK(events[i].direction == -1);
  }
  CHECK(stats.restarts == 1 + expected.size());  // FSAL discarded at every impact
  CHECK(stats.rhs_evaluations == calls);
  CHECK(stats.rhs_evaluations == expected_rhs_calls(stats));
}

TEST_CASE("Tangent touches are not events and crossings through an exact zero fire once",
          "[rk45][events]") {
  constexpr double kEventTimeTol = 1e-9;  // as for the other events
  constexpr double kTouch = 1.0;          // s: the zero of both functions
  constexpr double kTEnd = 2.0 * kTouch;
  constexpr double kFixedStep = kTouch / 4.0;  // a step ends exactly on the touch, where g = 0
  const Oscillator osc;
  const auto touch =
      make_event_functions(1, [](double t, std::span<const double>, std::span<double> g) {
        g[0] = (t - kTouch) * (t - kTouch);
      });
  const auto cubic =
      make_event_functions(1, [](double t, std::span<const double>, std::span<double> g) {
        g[0] = (t - kTouch) * (t - kTouch) * (t - kTouch);
      });
  Rk45Options adaptive;
  Rk45Options fixed;
  fixed.fixed_step = kFixedStep;
  for (const Rk45Options& options : {adaptive, fixed}) {
    const bool is_fixed = options.fixed_step > 0.0;
    INFO((is_fixed ? "fixed steps ending at t = 1" : "adaptive steps"));
    std::vector<EventRecord> events;
    auto record = [&](double t, std::span<double>, std::size_t k, int direction) {
      events.push_back({t, k, direction});
    };
    std::vector<double> x{1.0, 0.0};
    bool touched_exactly = false;
    const Rk45Stats touch_stats = Rk45Integrator(options).integrate(
        osc, x, 0.0, kTEnd, {}, ignore_output, touch, record,
        [&](const Dopri5DenseOutput& step) { touched_exactly |= step.t_end() == kTouch; });
    CHECK(events.empty());
    CHECK(touch_stats.events_located == 0);
    CHECK(touched_exactly == is_fixed);

    x = {1.0, 0.0};
    const Rk45Stats cubic_stats =
        Rk45Integrator(options).integrate(osc, x, 0.0, kTEnd, {}, ignore_output, cubic, record);
    REQUIRE(events.size() == 1);
    CHECK(cubic_stats.events_located == 1);
    CHECK(events[0].direction == +1);
    CHECK(events[0].t >= kTouch);  // the located time is where the reversal has happened
    CHECK(events[0].t - kTouch <= kEventTimeTol);
  }
}

TEST_CASE("Simultaneous events fire together and kStop ends the run at the event", "[rk45][events]") {
  constexpr double kEventTimeTol = 1e-9;  // as for the other events
  constexpr double kStateTol = 1e-6;      // default rtol 1e-6 on a unit oscillator
  constexpr double kRoot = 0.5;           // s: common zero of both functions
  constexpr double kTEnd = 1.0;
  constexpr double kGridDt = 0.1;
  constexpr std::size_t kGridPoints = 10;
  const Oscillator osc;
  const auto two =
      make_event_functions(2, [](double t, std::span<const double>, std::span<double> g) {
        g[0] = t - kRoot;
        g[1] = 2.0 * (kRoot - t);
      });
  SECTION("both functions with the same root fire at one time, in index order") {
    std::vector<EventRecord> events;
    std::vector<double> x{1.0, 0.0};
    const Rk45Stats stats =
        Rk45Integrator().integrate(osc, x, 0.0, kTEnd, {}, ignore_output, two,
                                   [&](double t, std::span<double>, std::size_t k, int direction) {
                                     events.push_back({t, k, direction});
                                   });
    REQUIRE(events.size() == 2);
    CHECK(events[0].k == 0);
    CHECK(events[1].k == 1);
    CHECK(events[0].t == events[1].t);
    CHECK(std::abs(events[0].t - kRoot) <= kEventTimeTol);
    CHECK(events[0].direction == +1);
    CHECK(events[1].direction == -1);
    CHECK(stats.restarts == 2);  // t0 and the one event time
  }
  SECTION("kStop: the state at the event time is returned, later grid times are not reported") {
    std::vector<double> x{1.0, 0.0};
    std::vector<double> reported;
    const Rk45Stats stats = Rk45Integrator().integrate(
        osc, x, 0.0, kTEnd, uniform_grid(0.0, kGridDt, kGridPoints),
        [&](double t, std::span<const double>) { reported.push_back(t); }, two,
        [](double, std::span<double>, std::size_t k, int) {
          return k == 0 ? EventAction::kStop : EventAction::kContinue;
        });
    CHECK(stats.stopped_by_event);
    CHECK(stats.events_located == 2);  // both fire at that time before the run stops
    CHECK(std::abs(stats.t_final - kRoot) <= kEventTimeTol);
    CHECK(oscillator_error(osc, stats.t_final, x) <= kStateTol);
    REQUIRE(!reported.empty());
    CHECK(reported.back() <= stats.t_final);
    // 0, 0.1, ..., 0.5: 5 * 0.1 rounds to 0.5 and the located time is >= the root.
    CHECK(reported.size() == 6);
  }
}

TEST_CASE("Bad settings throw std::invalid_argument naming the setting and the value", "[rk45]") {
  const auto expect_bad_option = [](auto change, const std::string& name,
                                    const std::string& value) {
    Rk45Options options;
    change(options);
    INFO("setting " << name);
    REQUIRE_THROWS_AS(Rk45Integrator(options), std::invalid_argument);
    REQUIRE_THROWS_WITH(Rk45Integrator(options),
                        Catch::Contains(name) && Catch::Contains("got " + value));
  };
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  expect_bad_option([](Rk45Options& o) { o.rtol = 0.0; }, "rtol", "0");
  expect_bad_option([](Rk45Options& o) { o.rtol = -1e-6; }, "rtol", "-1e-06");
  expect_bad_option([&](Rk45Options& o) { o.rtol = kNan; }, "rtol", "nan");
  expect_bad_option([&](Rk45Options& o) { o.rtol = kInf; }, "rtol", "inf");
  expect_bad_option([](Rk45Options& o) { o.atol = -1.0; }, "atol", "-1");
  expect_bad_option([&](Rk45Options& o) { o.atol = kInf; }, "atol", "inf");
  expect_bad_option([&](Rk45Options& o) { o.atol = kNan; }, "atol", "nan");
  expect_bad_option([](Rk45Options& o) { o.max_step = 0.0; }, "max_step", "0");
  expect_bad_option([](Rk45Options& o) { o.min_step = -1.0; }, "min_step", "-1");
  expect_bad_option([](Rk45Options& o) { o.initial_step = -1.0; }, "initial_step", "-1");
  expect_bad_option([](Rk45Options& o) { o.fixed_step = -0.5; }, "fixed_step", "-0.5");
  expect_bad_option([](Rk45Options& o) { o.safety = 1.5; }, "safety", "1.5");
  expect_bad_option([](Rk45Options& o) { o.min_factor = 0.0; }, "min_factor", "0");
  expect_bad_option([](Rk45Options& o) { o.max_factor = 0.5; }, "max_factor", "0.5");
  expect_bad_option([](Rk45Options& o) { o.beta = 0.5; }, "beta", "0.5");
  expect_bad_option([](Rk45Options& o) { o.event_time_rtol = 0.0; }, "event_time_rtol", "0");
  expect_bad_option([](Rk45Options& o) { o.max_steps = 0; }, "max_steps", "0");

  const Rk45Integrator integrator;
  const Oscillator osc;
  const auto expect_bad_call = [&](std::vector<double> x, double t0, double t_end,
                                   std::vector<double> times, const std::string& name,
                                   const std::string& value) {
    INFO("argument " << name);
    REQUIRE_THROWS_AS(integrator.integrate(osc, x, t0, t_end, times, ignore_output),
                      std::invalid_argument);
    REQUIRE_THROWS_WITH(integrator.integrate(osc, x, t0, t_end, times, ignore_output),
                        Catch::Contains(name) && Catch::Contains("got " + value));
  };
  expect_bad_call({1.0, 0.0}, 1.0, 1.0, {}, "t_end", "1");
  expect_bad_call({1.0, 0.0}, 1.0, 0.5, {}, "t_end", "0.5");
  expect_bad_call({1.0, 0.0}, 0.0, kInf, {}, "t_end", "inf");
  expect_bad_call({1.0, 0.0}, kNan, 1.0, {}, "t0", "nan");
  expect_bad_call({1.0, kNan}, 0.0, 1.0, {}, "x0[1]", "nan");
  expect_bad_call({1.0, 0.0, 0.0}, 0.0, 1.0, {}, "x.size()", "3");
  expect_bad_call({1.0, 0.0}, 0.0, 1.0, {0.5, 1.5}, "output_times[1]", "1.5");
  expect_bad_call({1.0, 0.0}, 0.0, 1.0, {0.5, 0.5}, "output_times[1]", "0.5");
  REQUIRE_THROWS_WITH(uniform_grid(0.0, 0.0, 10),
                      Catch::Contains("dt") && Catch::Contains("got 0"));
}

TEST_CASE("Hard failures throw std::runtime_error with t and index and last good values", "[rk45]") {
  SECTION("a NaN from the right-hand side") {
    using testing::NanAfterHalf;
    std::vector<double> x{1.0, 0.0};
    REQUIRE_THROWS_AS(Rk45Integrator().integrate(NanAfterHalf{}, x, 0.0, 1.0, {}, ignore_output),
                      std::runtime_error);
    x = {1.0, 0.0};
    REQUIRE_THROWS_WITH(Rk45Integrator().integrate(NanAfterHalf{}, x, 0.0, 1.0, {}, ignore_output),
                        Catch::Contains("dx/dt[1] = nan") && Catch::Contains("t = 0.") &&
                            Catch::Contains("last good values x = ["));
  }
  SECTION("a state that overflows") {
    struct Huge {
      std::size_t size() const { return 1; }
      void rhs(double, std::span<const double>, std::span<double> dx) const { dx[0] = 1e308; }
    };
    Rk45Options options;
    options.fixed_step = 1.0;  // x + h f = 2e308 overflows
    std::vector<double> x{1e308};
    REQUIRE_THROWS_WITH(Rk45Integrator(options).integrate(Huge{}, x, 0.0, 2.0, {}, ignore_output),
                        Catch::Contains("x[0] = inf") && Catch::Contains("from t = 0") &&
                            Catch::Contains("x = [1e+308]"));
  }
  SECTION("a step size that underflows at a singularity") {
    struct BlowUp {  // x' = x^2, x(0) = 1: x = 1 / (1 - t)
      std::size_t size() const { return 1; }
      void rhs(double, std::span<const double> x, std::span<double> dx) const {
        dx[0] = x[0] * x[0];
      }
    };
    std::vector<double> x{1.0};
    REQUIRE_THROWS_WITH(Rk45Integrator().integrate(BlowUp{}, x, 0.0, 2.0, {}, ignore_output),
                        Catch::Contains("step size underflow at t = ") &&
                            Catch::Contains("step h = ") &&
                            Catch::Contains("last good values x = ["));
  }
  SECTION("too many steps") {
    Rk45Options options;
    options.max_steps = 10;
    std::vector<double> x{1.0, 0.0};
    REQUIRE_THROWS_WITH(
        Rk45Integrator(options).integrate(Oscillator{}, x, 0.0, 100.0, {}, ignore_output),
        Catch::Contains("max_steps = 10"));
  }
}

TEST_CASE("max_step bounds every step and initial_step sets the first", "[rk45]") {
  constexpr double kMaxStep = 0.01;  // far below the free step (~0.05 s at rtol 1e-6)
  constexpr double kInitialStep = 1e-4;
  constexpr double kTEnd = 1.0;
  constexpr double kLastStepStretch = 0.01;  // the last step may stretch 1 % to land on t_end
  const Oscillator osc;
  Rk45Options options;
  options.max_step = kMaxStep;
  options.initial_step = kInitialStep;
  std::vector<double> widths;
  std::vector<double> x{1.0, 0.0};
  Rk45Integrator(options).integrate(
      osc, x, 0.0, kTEnd, {}, ignore_output, NoEvents{},
      [](double, std::span<double>, std::size_t, int) {},
      [&](const Dopri5DenseOutput& step) { widths.push_back(step.t_end() - step.t_begin()); });
  REQUIRE(static_cast<double>(widths.size()) >= kTEnd / kMaxStep);
  CHECK(widths.front() == kInitialStep);
  CHECK(*std::max_element(widths.begin(), widths.end()) <= kMaxStep * (1.0 + kLastStepStretch));
}

TEST_CASE("Work statistics are counted", "[rk45]") {
  const Oscillator osc;
  SECTION("adaptive: 6 per attempt + 1 probe + 1 start (FSAL)") {
    std::size_t calls = 0;
    std::vector<double> x{1.0, 0.0};
    const Rk45Stats s = Rk45Integrator().integrate(Counting<Oscillator>{osc, &calls}, x, 0.0, 1.0,
                                                   {}, ignore_output);
    CHECK(s.rhs_evaluations == calls);
    CHECK(s.initial_step_probes == 1);
    CHECK(s.restarts == 1);
    CHECK(s.rhs_evaluations == expected_rhs_calls(s));
    CHECK(s.t_final == 1.0);
    CHECK_FALSE(s.stopped_by_event);
  }
  SECTION("rejections cost 6 each and are counted") {
    Rk45Options options;
    options.rtol = 1e-10;
    options.atol = 1e-10;
    options.initial_step = 0.5;  // far too large: rejected until the controller recovers
    std::size_t calls = 0;
    std::vector<double> x{1.0, 0.0};
    const Rk45Stats s = Rk45Integrator(options).integrate(Counting<Oscillator>{osc, &calls}, x, 0.0,
                                                          1.0, {}, ignore_output);
    CHECK(s.rejected_steps > 0);
    CHECK(s.initial_step_probes == 0);
    CHECK(s.rhs_evaluations == calls);
    CHECK(s.rhs_evaluations == expected_rhs_calls(s));
  }
  SECTION("fixed steps: 6 N + 1") {
    constexpr std::size_t kSteps = 40;
    Rk45Options options;
    options.fixed_step = 1.0 / kSteps;
    std::size_t calls = 0;
    std::vector<double> x{1.0, 0.0};
    const Rk45Stats s = Rk45Integrator(options).integrate(Counting<Oscillator>{osc, &calls}, x, 0.0,
                                                          1.0, {}, ignore_output);
    CHECK(s.steps == kSteps);
    CHECK(calls == 6 * kSteps + 1);
    CHECK(s.rhs_evaluations == calls);
  }
  SECTION("events: located count and event-function calls") {
    const auto crossing = make_event_functions(
        1, [](double, std::span<const double> x, std::span<double> g) { g[0] = x[0]; });
    std::size_t calls = 0, fired = 0;
    std::vector<double> x{1.0, 0.0};
    const Rk45Stats s = Rk45Integrator().integrate(
        Counting<Oscillator>{osc, &calls}, x, 0.0, 1.0, {}, ignore_output, crossing,
        [&](double, std::span<double>, std::size_t, int) { ++fired; });
    CHECK(fired == 2);  // q = cos(2 pi t) crosses zero at t = 1/4 and 3/4
    CHECK(s.events_located == fired);
    CHECK(s.restarts == 1 + fired);
    CHECK(s.rhs_evaluations == calls);
    CHECK(s.rhs_evaluations == expected_rhs_calls(s));
    CHECK(s.event_function_evaluations > s.steps);  // every step end plus the root search
  }
}

namespace {

// A chain of N masses with a pendulum-like restoring force sin(q) (the
// "position terms") and linear damping, as a SecondOrderSplitSystem.
template <std::size_t N>
struct SplitChain {
  struct PositionTerms {
    std::array<double, N> restoring;
  };
  std::size_t size() const { return 2 * N; }
  std::size_t degrees_of_freedom() const { return N; }
  PositionTerms position_terms(double t, const double* q) const {
    PositionTerms p;
    for (std::size_t i = 0; i < N; ++i) {
      const double coupling = i + 1 < N ? q[i + 1] - q[i] : -q[i];
      p.restoring[i] = -40.0 * std::sin(q[i]) + 25.0 * coupling + std::cos(3.0 * t);
    }
    return p;
  }
  void accelerations(double t, const double*, const double* v, const PositionTerms& p,
                     double* a) const {
    for (std::size_t i = 0; i < N; ++i) a[i] = p.restoring[i] - 0.3 * v[i] + 0.5 * std::sin(t);
  }
  void rhs(double t, std::span<const double> x, std::span<double> dx) const {
    for (std::size_t i = 0; i < N; ++i) dx[i] = x[N + i];
    accelerations(t, x.data(), x.data() + N, position_terms(t, x.data()), dx.data() + N);
  }
  // Events: q_0 through zero and v_{N-1} through zero.
  std::size_t count() const { return 2; }
  void values(double, std::span<const double> x, std::span<double> g) const {
    g[0] = x[0];
    g[1] = x[2 * N - 1];
  }
  void values_with(double t, std::span<const double> x, const PositionTerms&,
                   std::span<double> g) const {
    values(t, x, g);
  }
};

// SplitChain listing state sizes (solvers/ode_system.h, ListsStateSizes):
// the integrator unrolls its stages for N = size / 2 when 2 N is listed, and
// takes N at run time otherwise. The second entry is the chain's own size,
// so the lookup must go past the first.
template <std::size_t N>
struct ListedSplitChain : SplitChain<N> {
  static constexpr std::size_t kStateSizes[] = {2 * N + 2, 2 * N};
};

// A chain that lists sizes, none of them its own.
template <std::size_t N>
struct MislistedSplitChain : SplitChain<N> {
  static constexpr std::size_t kStateSizes[] = {2 * N + 2};
};

using testing::PlainView;

struct Run {
  Rk45Stats stats;
  std::vector<double> final_state, outputs, event_times;
};

template <class System, class Events>
Run run_chain(const System& system, const Events& events, std::size_t n) {
  Run r;
  Rk45Options options;
  options.rtol = 1e-9;
  options.atol = 1e-12;
  std::vector<double> x(2 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) x[i] = 0.5 + 0.1 * static_cast<double>(i);
  const std::vector<double> grid = uniform_grid(0.0, 0.05, 100);
  r.stats = Rk45Integrator(options).integrate(
      system, x, 0.0, 5.0, grid,
      [&](double, std::span<const double> u) { r.outputs.insert(r.outputs.end(), u.begin(), u.end()); },
      events, [&](double t, std::span<double>, std::size_t, int) { r.event_times.push_back(t); });
  r.final_state = x;
  return r;
}

template <std::size_t N>
void check_same_run(const Run& a, const Run& b) {
  CHECK(a.stats.steps == b.stats.steps);
  CHECK(a.stats.rejected_steps == b.stats.rejected_steps);
  CHECK(a.stats.rhs_evaluations == b.stats.rhs_evaluations);
  CHECK(a.stats.events_located == b.stats.events_located);
  CHECK(a.final_state == b.final_state);
  CHECK(a.outputs == b.outputs);
  CHECK(a.event_times == b.event_times);
}

template <std::size_t N>
void check_split_matches_plain() {
  static_assert(SecondOrderSplitSystem<SplitChain<N>>);
  static_assert(!SecondOrderSplitSystem<PlainView<SplitChain<N>>>);
  static_assert(ListsStateSizes<ListedSplitChain<N>> && !ListsStateSizes<SplitChain<N>>);
  const SplitChain<N> split;
  const PlainView<SplitChain<N>> plain{split};
  const Run a = run_chain(split, split, N);  // the system is its own events: fused at FSAL
  const Run b = run_chain(plain, plain, N);
  // Its size listed (stages unrolled), or listed wrongly (run time): the same bits.
  const ListedSplitChain<N> listed;
  const MislistedSplitChain<N> mislisted;
  check_same_run<N>(run_chain(listed, listed, N), a);
  check_same_run<N>(run_chain(mislisted, mislisted, N), a);
  CHECK(a.stats.steps == b.stats.steps);
  CHECK(a.stats.rejected_steps == b.stats.rejected_steps);
  CHECK(a.stats.rhs_evaluations == b.stats.rhs_evaluations);
  CHECK(a.stats.events_located == b.stats.events_located);
  CHECK(a.stats.events_located > 0);
  // Bit for bit: the same operations in the same order.
  CHECK(a.final_state == b.final_state);
  CHECK(a.outputs == b.outputs);
  CHECK(a.event_times == b.event_times);
}

}  // namespace

TEST_CASE("A second-order split system takes the same steps to the bit as its plain right-hand side",
          "[rk45]") {
  SECTION("7 degrees of freedom (14 values)") { check_split_matches_plain<7>(); }
  SECTION("4 degrees of freedom (8 values)") { check_split_matches_plain<4>(); }
  SECTION("3 degrees of freedom (6 values)") { check_split_matches_plain<3>(); }
}

TEST_CASE("A NaN in a split system fails with the message of the plain stages", "[rk45]") {
  struct NanSplit {
    struct PositionTerms {
      double restoring;
    };
    std::size_t size() const { return 2; }
    std::size_t degrees_of_freedom() const { return 1; }
    PositionTerms position_terms(double, const double* q) const { return {-q[0]}; }
    void accelerations(double t, const double*, const double*, const PositionTerms& p,
                       double* a) const {
      a[0] = t > 0.5 ? std::numeric_limits<double>::quiet_NaN() : p.restoring;
    }
    void rhs(double t, std::span<const double> x, std::span<double> dx) const {
      dx[0] = x[1];
      accelerations(t, x.data(), x.data() + 1, position_terms(t, x.data()), dx.data() + 1);
    }
  };
  const NanSplit split;
  const PlainView<NanSplit> plain{split};
  auto message = [](const auto& system) {
    std::vector<double> x{1.0, 0.0};
    try {
      Rk45Integrator().integrate(system, x, 0.0, 1.0, {}, ignore_output);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no failure");
  };
  const std::string from_split = message(split);
  CHECK_THAT(from_split, Catch::Contains("dx/dt[1] = nan") && Catch::Contains("at stage "));
  CHECK(from_split == message(plain));
}

TEST_CASE("Rk45Options::kLimits are the tolerances Rk45Integrator accepts: at each limit accepted, past it refused",
          "[rk45]") {
  constexpr ToleranceLimits limits = Rk45Options::kLimits;
  CHECK(limits.min_rtol == 100.0 * std::numeric_limits<double>::epsilon());  // 2.2e-14
  CHECK(limits.min_atol == 0.0);
  testing::check_tolerance_limits<Rk45Integrator, Rk45Options>("Rk45Integrator");
}
