// Dormand-Prince 8(5,3): the order conditions through the observed order 8
// (fixed steps, against closed forms), the dense output's order 7, error
// control and tolerance proportionality, events as RK45 has them, bad
// settings, hard failures and the work statistics.
#include <catch2/catch.hpp>

#include "tests/tolerance_limit_checks.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "solvers/dop853_integrator.h"
#include "solvers/rk45_integrator.h"
#include "tests/ode_test_systems.h"

using namespace coscad;

namespace {

constexpr double kPi = std::numbers::pi;

using testing::Oscillator;
using testing::oscillator_error;

// A nonlinear, non-autonomous pair with a closed form:
// x0' = x0 cos t, x1' = -x1^2 x0 cos t; x0 = exp(sin t), x1 = exp(-sin t).
struct NonlinearPair {
  std::size_t size() const { return 2; }
  void rhs(double t, std::span<const double> x, std::span<double> dx) const {
    dx[0] = x[0] * std::cos(t);
    dx[1] = -x[1] * x[1] * x[0] * std::cos(t);
  }
};

auto ignore_output = [](double, std::span<const double>) {};

// log2 of successive error ratios under step halving.
std::vector<double> observed_orders(const std::vector<double>& errors) {
  std::vector<double> p;
  for (std::size_t i = 1; i < errors.size(); ++i) p.push_back(std::log2(errors[i - 1] / errors[i]));
  return p;
}

}  // namespace

TEST_CASE("Fixed steps show order 8: the order conditions hold", "[dop853]") {
  // Error well above rounding (>= 1e-13) and in the asymptotic range: a
  // wrong digit in a, b or c breaks some order condition and the slope
  // drops to that condition's order (7 or less).
  constexpr double kOrderTol = 0.3;  // 8 +- 0.3: the next error term still shows at these steps
  SECTION("harmonic oscillator, 10 periods") {
    const Oscillator osc;
    std::vector<double> errors;
    for (double h : {0.1, 0.05, 0.025}) {
      Dop853Options o;
      o.fixed_step = h;
      std::vector<double> x{1.0, 0.0};
      Dop853Integrator(o).integrate(osc, x, 0.0, 10.0, {}, ignore_output);
      errors.push_back(oscillator_error(osc, 10.0, x));
    }
    INFO("errors " << errors[0] << " " << errors[1] << " " << errors[2]);
    REQUIRE(errors.back() > 1e-13);
    for (double p : observed_orders(errors)) CHECK(std::abs(p - Dop853Integrator::order()) <= kOrderTol);
  }
  SECTION("nonlinear non-autonomous pair: one step from the exact state, local order 9") {
    // The local error of one step is O(h^9); a broken order condition of
    // order q <= 8 leaves an h^q term, a slope of 8 or less. Observed here:
    // 8.65 and 8.94 (the h^10 term still shows at h = 0.4).
    constexpr double kT0 = 0.3;
    constexpr double kLowest = 8.5;
    std::vector<double> errors;
    for (double h : {0.4, 0.2, 0.1}) {
      Dop853Options o;
      o.fixed_step = h;
      std::vector<double> x{std::exp(std::sin(kT0)), std::exp(-std::sin(kT0))};
      Dop853Integrator(o).integrate(NonlinearPair{}, x, kT0, kT0 + h, {}, ignore_output);
      const double t = kT0 + h;
      errors.push_back(std::max(std::abs(x[0] - std::exp(std::sin(t))), std::abs(x[1] - std::exp(-std::sin(t)))));
    }
    INFO("errors " << errors[0] << " " << errors[1] << " " << errors[2]);
    REQUIRE(errors.back() > 1e-15);
    for (double p : observed_orders(errors)) {
      CHECK(p >= kLowest);
      CHECK(p <= Dop853Integrator::order() + 1 + kOrderTol);
    }
  }
}

TEST_CASE("The dense output has order 7 and hits the step ends exactly", "[dop853]") {
  // One step of size h from the exact state: the interpolant's error at
  // interior points is O(h^8) (order 7), the step's own error O(h^9).
  const Oscillator osc;
  constexpr double kOrderTol = 0.3;
  std::vector<double> errors;
  std::vector<double> end_errors;
  for (double h : {0.2, 0.1, 0.05}) {
    Dop853Options o;
    o.fixed_step = h;
    std::vector<double> x{1.0, 0.0};
    const std::vector<double> grid{0.3 * h, 0.5 * h, 0.8 * h, h};
    double worst = 0.0;
    std::vector<double> last;
    Dop853Integrator(o).integrate(osc, x, 0.0, h, grid, [&](double t, std::span<const double> s) {
      if (t < h) worst = std::max(worst, oscillator_error(osc, t, s));
      last.assign(s.begin(), s.end());
    });
    errors.push_back(worst);
    end_errors.push_back(oscillator_error(osc, h, x));
    CHECK(last == x);  // the grid time at the step end reports the state itself
  }
  INFO("interior errors " << errors[0] << " " << errors[1] << " " << errors[2]);
  REQUIRE(errors.back() > 1e-14);
  for (double p : observed_orders(errors)) CHECK(std::abs(p - Dop853Integrator::dense_output_order() - 1) <= kOrderTol);
  // The step is more accurate than the interpolant inside it.
  CHECK(end_errors[0] < errors[0]);
}

TEST_CASE("Adaptive error follows the tolerance, with fewer rhs calls than RK45", "[dop853]") {
  const Oscillator osc;
  constexpr double kTEnd = 10.0;
  std::vector<double> errors;
  std::vector<std::size_t> rhs;
  for (double rtol : {1e-6, 1e-8, 1e-10}) {
    Dop853Options o;
    o.rtol = rtol;
    o.atol = 1e-3 * rtol;
    std::vector<double> x{1.0, 0.0};
    const Dop853Stats s = Dop853Integrator(o).integrate(osc, x, 0.0, kTEnd, {}, ignore_output);
    errors.push_back(oscillator_error(osc, kTEnd, x));
    rhs.push_back(s.rhs_evaluations);
    // Work accounting: 12 per attempt, 3 per dense output (none here), probe, t0.
    CHECK(s.rhs_evaluations ==
          12 * (s.steps + s.rejected_steps) + s.dense_output_stages + s.initial_step_probes + s.restarts);
    CHECK(s.dense_output_stages == 0);
    Rk45Options o45;
    o45.rtol = rtol;
    o45.atol = 1e-3 * rtol;
    std::vector<double> x45{1.0, 0.0};
    const Rk45Stats s45 = Rk45Integrator(o45).integrate(osc, x45, 0.0, kTEnd, {}, ignore_output);
    INFO("rtol " << rtol << ": dop853 " << s.rhs_evaluations << " rhs, rk45 " << s45.rhs_evaluations);
    if (rtol <= 1e-8) CHECK(s.rhs_evaluations < s45.rhs_evaluations);
  }
  INFO("errors " << errors[0] << " " << errors[1] << " " << errors[2]);
  // Global error over 10 periods, relative to a unit amplitude: within a
  // factor 100 of rtol each way (the per-step control bounds the local error;
  // it accumulates over the ~100-1000 steps), and falling with it.
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const double rtol = std::pow(10.0, -6.0 - 2.0 * static_cast<double>(i));
    CHECK(errors[i] < 100.0 * rtol);
  }
  CHECK(errors[1] < 0.1 * errors[0]);
  CHECK(errors[2] < 0.1 * errors[1]);
}

TEST_CASE("An output time in the last 30 % of a step ends it, and reads the step's end state", "[dop853]") {
  const Oscillator osc;
  constexpr double kTEnd = 2.0;
  constexpr std::size_t kIntervals = 30;  // a grid time every 0.067 s, about one a step (27 steps)
  const std::vector<double> grid = uniform_grid(0.0, kTEnd / kIntervals, kIntervals);
  Dop853Options o;
  o.rtol = 1e-8;
  o.atol = 1e-11;
  struct Step {
    double t0, t1;
    std::vector<double> x1;
  };
  // Run 1 sees every step (on_step builds each dense output, which moves no step).
  std::vector<Step> steps;
  std::vector<std::vector<double>> out1;
  auto keep = [&](std::vector<std::vector<double>>& out) {
    return [&out](double, std::span<const double> x) { out.emplace_back(x.begin(), x.end()); };
  };
  auto on_step = [&](const Dop853DenseOutput& d) {
    steps.push_back({d.t_begin(), d.t_end(), {d.state_end().begin(), d.state_end().end()}});
  };
  std::vector<double> x{1.0, 0.0};
  Dop853Integrator(o).integrate(osc, x, 0.0, kTEnd, grid, keep(out1), NoEvents{},
                                integrator_detail::IgnoreEvent{}, on_step);
  // Run 2, as the engine runs it: a dense output only where a grid time lies inside a step.
  std::vector<std::vector<double>> out2;
  std::vector<double> x2{1.0, 0.0};
  const Dop853Stats s = Dop853Integrator(o).integrate(osc, x2, 0.0, kTEnd, grid, keep(out2));
  REQUIRE(out1.size() == grid.size());
  REQUIRE(out2 == out1);  // the same steps, the same outputs, to the bit
  std::size_t at_end = 0, inside = 0, steps_with_inside = 0;
  std::size_t k = 0;
  for (std::size_t g = 1; g < grid.size(); ++g) {
    while (k < steps.size() && steps[k].t1 < grid[g]) ++k;
    REQUIRE(k < steps.size());
    const Step& st = steps[k];
    const bool first_in_step = grid[g - 1] <= st.t0;
    INFO("grid time " << grid[g] << " in the step [" << st.t0 << ", " << st.t1 << "]");
    if (grid[g] == st.t1) {
      ++at_end;
      CHECK(out1[g] == st.x1);  // the end state itself
    } else {
      ++inside;
      // The step's first grid time is not in its last 30 % (up to the
      // rounding of t0 + 0.7 h); later ones may be.
      if (first_in_step) CHECK(grid[g] - st.t0 <= 0.7 * (st.t1 - st.t0) * (1.0 + 1e-12));
    }
  }
  for (const Step& st : steps) {
    bool any = false;
    for (double t : grid) any = any || (t > st.t0 && t < st.t1);
    steps_with_inside += any ? 1 : 0;
  }
  INFO(at_end << " grid times at a step's end, " << inside << " inside a step, " << steps.size() << " steps");
  CHECK(at_end > 1);  // more than t_end itself
  CHECK(inside > 0);
  CHECK(s.steps == steps.size());
  // 3 dense-output stages for each step with a grid time inside it, none for the others.
  CHECK(s.dense_output_stages == 3 * steps_with_inside);
  CHECK(s.rhs_evaluations ==
        12 * (s.steps + s.rejected_steps) + s.dense_output_stages + s.initial_step_probes + s.restarts);
}

TEST_CASE("Events are located as RK45 locates them", "[dop853]") {
  // g = q = cos(2 pi t): zeros at t = 1/4 + k/2; 2 s hold four of them.
  const Oscillator osc;
  auto events = make_event_functions(1, [](double, std::span<const double> x, std::span<double> g) { g[0] = x[0]; });
  Dop853Options o;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  std::vector<double> x{1.0, 0.0};
  std::vector<double> times;
  std::vector<int> directions;
  const Dop853Stats s = Dop853Integrator(o).integrate(
      osc, x, 0.0, 2.0, {}, ignore_output, events,
      [&](double t, std::span<double>, std::size_t k, int direction) {
        CHECK(k == 0);
        times.push_back(t);
        directions.push_back(direction);
      });
  REQUIRE(times.size() == 4);
  for (std::size_t i = 0; i < times.size(); ++i) {
    CHECK(std::abs(times[i] - (0.25 + 0.5 * static_cast<double>(i))) < 1e-9);
    CHECK(directions[i] == (i % 2 == 0 ? -1 : +1));
  }
  CHECK(s.events_located == 4);
  CHECK(s.restarts == 5);
  CHECK(s.rhs_evaluations ==
        12 * (s.steps + s.rejected_steps) + s.dense_output_stages + s.initial_step_probes + s.restarts);
  CHECK(s.dense_output_stages == 3 * 4);  // one dense output per event step

  SECTION("kStop ends the run at the event with the state there") {
    std::vector<double> y{1.0, 0.0};
    const Dop853Stats st = Dop853Integrator(o).integrate(
        osc, y, 0.0, 2.0, {}, ignore_output, events,
        [](double, std::span<double>, std::size_t, int) { return EventAction::kStop; });
    CHECK(st.stopped_by_event);
    CHECK(std::abs(st.t_final - 0.25) < 1e-9);
    CHECK(std::abs(y[0]) < 1e-9);
  }
}

TEST_CASE("Bad settings and hard failures name the integrator", "[dop853]") {
  Dop853Options o;
  o.rtol = 0.0;
  REQUIRE_THROWS_WITH(Dop853Integrator(o), Catch::Contains("Dop853Integrator: rtol must be") &&
                                                  Catch::Contains("got 0"));
  using testing::NanAfterHalf;
  std::vector<double> x{1.0, 0.0};
  REQUIRE_THROWS_WITH(Dop853Integrator().integrate(NanAfterHalf{}, x, 0.0, 1.0, {}, ignore_output),
                      Catch::Contains("Dop853Integrator: non-finite derivative dx/dt[1] = nan") &&
                          Catch::Contains("last good values x = ["));
  CHECK(Dop853Options{}.beta == 0.0);  // DOP853's I controller
  CHECK(Dop853Options{}.max_factor == 6.0);
}

TEST_CASE("Dop853Options::kLimits are the tolerances Dop853Integrator accepts: at each limit accepted, past it refused",
          "[dop853]") {
  constexpr ToleranceLimits limits = Dop853Options::kLimits;
  CHECK(limits.min_rtol == 100.0 * std::numeric_limits<double>::epsilon());  // 2.2e-14
  CHECK(limits.min_atol == 0.0);
  testing::check_tolerance_limits<Dop853Integrator, Dop853Options>("Dop853Integrator");
}
