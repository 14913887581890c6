// Fixed-step RK4: observed order and error constant by step halving on the
// harmonic oscillator x'' = -x (house style: at least three halvings,
// order within 0.1 of 4; Boost.Odeint's accuracy tests do the same); the
// grid-and-events integrate() against the engine's own RK4 loop, its
// refusals, its finite check and kStop.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <stdexcept>
#include <vector>

#include "solvers/output_grid.h"
#include "solvers/rk4_integrator.h"
#include "tests/ode_test_systems.h"

using namespace coscad;

namespace {

struct Oscillator {
  std::size_t size() const { return 2; }
  void rhs(double, std::span<const double> x, std::span<double> dx) const {
    dx[0] = x[1];
    dx[1] = -x[0];
  }
};

double error_at_end(double h, double t_end) {
  std::vector<double> x{1.0, 0.0};
  const auto steps = static_cast<std::size_t>(std::lround(t_end / h));
  Rk4Integrator{}.integrate(Oscillator{}, x, 0.0, h, steps, [](double, std::span<const double>) {});
  return std::hypot(x[0] - std::cos(t_end), x[1] + std::sin(t_end));
}

}  // namespace

TEST_CASE("RK4 converges with order 4 and the known error constant", "[rk4]") {
  constexpr double kOrderAtol = 0.1;  // house style: theoretical order within 0.1
  const double t_end = 6.4;  // a whole number of every step below
  std::vector<double> errors;
  for (double h : {0.2, 0.1, 0.05, 0.025}) errors.push_back(error_at_end(h, t_end));
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double order = std::log2(errors[i - 1] / errors[i]);
    INFO("halving " << i << ": observed order " << order);
    CHECK(std::abs(order - Rk4Integrator::order()) <= kOrderAtol);
  }
  // Error constant: RK4 on x'' = -x multiplies the phase per step by
  // 1 - h^4/120 + ..., i.e. a phase error of h^4 t/120 after time t; the
  // amplitude error is O(h^5). At h = 0.025 the asymptotic form holds to 1 %.
  constexpr double kConstantRtol = 0.01;
  const double h = 0.025;
  CHECK(errors.back() == Approx(std::pow(h, 4) * t_end / 120.0).epsilon(kConstantRtol));
}

TEST_CASE("RK4 calls the observer at the start and after every step on an exact grid", "[rk4]") {
  std::vector<double> x{1.0, 0.0};
  std::vector<double> times;
  const SolverStats stats =
      Rk4Integrator{}.integrate(Oscillator{}, x, 1.0, 0.1, 30, [&](double t, std::span<const double>) {
        times.push_back(t);
      });
  REQUIRE(times.size() == 31);
  CHECK(times.front() == 1.0);
  CHECK(times.back() == 1.0 + 30 * 0.1);
  CHECK(stats.steps == 30);
  CHECK(stats.rhs_evaluations == 120);
}

// The grid-and-events integrate(): the adaptive methods' shape.
namespace {

using coscad::testing::OscillatorWithEvents;

struct Rk4Record {
  std::vector<double> output_times, outputs;
  std::vector<double> event_times, event_states;
  std::vector<std::size_t> event_indices;
  std::vector<int> event_directions;
  std::vector<double> final_state;
  SolverStats stats;
};

constexpr double kDt = 0.013;            // steps not aligned with the zeros of g
constexpr std::size_t kPerOutput = 5;    // an output every 5 steps
constexpr std::size_t kFirstOutput = 20;
constexpr std::size_t kTotalOutputs = 60;  // 300 steps, 3.9 s

// engine/run.cc's run_rk4 as it stands: the 6-argument integrate() and its
// own event placement in the observer (k < 2, the step-end state with x[0]
// moved back by (1 - f) h x[n]), sampling every per_output steps from
// first_output.
Rk4Record run_rk4_loop(const OscillatorWithEvents& system) {
  Rk4Record r;
  const std::size_t n = 1;  // degrees of freedom
  const std::size_t steps = kTotalOutputs * kPerOutput;
  std::vector<double> x{1.0, 0.0};
  std::size_t index = 0;
  double g_prev[3] = {0.0, 0.0, 0.0}, t_prev = 0.0;
  double g[3];
  auto observer = [&](double t, std::span<const double> state) {
    system.values(t, state, std::span<double>(g, system.count()));
    if (index > 0) {
      for (std::size_t k = 0; k < 2; ++k) {
        if ((g_prev[k] < 0.0) != (g[k] < 0.0) && g_prev[k] != 0.0) {
          const double f = g_prev[k] / (g_prev[k] - g[k]);
          std::vector<double> xe(state.begin(), state.end());
          xe[0] = xe[0] - (1.0 - f) * (t - t_prev) * state[n];
          r.event_times.push_back(t_prev + f * (t - t_prev));
          r.event_states.insert(r.event_states.end(), xe.begin(), xe.end());
          r.event_indices.push_back(k);
          r.event_directions.push_back(g[k] > g_prev[k] ? 1 : -1);
        }
      }
    }
    g_prev[0] = g[0], g_prev[1] = g[1], t_prev = t;
    if (index % kPerOutput == 0) {
      const std::size_t out = index / kPerOutput;
      if (out >= kFirstOutput && out < kTotalOutputs) {
        r.output_times.push_back(t);
        r.outputs.insert(r.outputs.end(), state.begin(), state.end());
      }
    }
    ++index;
  };
  r.stats = Rk4Integrator{}.integrate(system, x, 0.0, kDt, steps, observer);
  r.final_state = x;
  return r;
}

// The same through the new overload, called as run_rk4 would call it.
Rk4Record run_rk4_overload(const OscillatorWithEvents& system) {
  Rk4Record r;
  const std::size_t n = 1;
  Rk4Options o;
  o.step = kDt;
  o.located_events = 2;
  o.check_finite = false;
  o.event_state = [n](const Rk4EventPoint& p, std::span<double> xe) {
    std::copy(p.state_end.begin(), p.state_end.end(), xe.begin());
    xe[0] = xe[0] - (1.0 - p.fraction) * (p.t_end - p.t_begin) * p.state_end[n];
  };
  std::vector<double> grid;
  for (std::size_t out = kFirstOutput; out < kTotalOutputs; ++out) {
    grid.push_back(0.0 + static_cast<double>(out * kPerOutput) * kDt);  // the step times, exactly
  }
  const double t_end = 0.0 + static_cast<double>(kTotalOutputs * kPerOutput) * kDt;
  std::vector<double> x{1.0, 0.0};
  auto observer = [&](double t, std::span<const double> state) {
    r.output_times.push_back(t);
    r.outputs.insert(r.outputs.end(), state.begin(), state.end());
  };
  auto on_event = [&](double t, std::span<double> state, std::size_t k, int direction) {
    r.event_times.push_back(t);
    r.event_states.insert(r.event_states.end(), state.begin(), state.end());
    r.event_indices.push_back(k);
    r.event_directions.push_back(direction);
  };
  const Rk4Stats stats = Rk4Integrator(o).integrate(system, x, 0.0, t_end, grid, observer, system, on_event);
  r.stats = stats;
  r.final_state = x;
  CHECK(stats.events_located == r.event_times.size());
  CHECK(stats.event_function_evaluations == stats.steps + 1);
  CHECK(!stats.stopped_by_event);
  CHECK(stats.t_final == t_end);
  return r;
}

auto ignore_state = [](double, std::span<const double>) {};
auto ignore_event = [](double, std::span<double>, std::size_t, int) {};

}  // namespace

TEST_CASE("RK4's grid-and-events integrate reproduces the engine's RK4 loop to the bit", "[rk4]") {
  const OscillatorWithEvents system;
  const Rk4Record a = run_rk4_loop(system);
  const Rk4Record b = run_rk4_overload(system);
  REQUIRE(a.output_times.size() == kTotalOutputs - kFirstOutput);
  REQUIRE(a.event_times.size() == 15);  // 8 zeros of q and 7 of v: the comparison sees events
  CHECK(a.output_times == b.output_times);
  CHECK(a.outputs == b.outputs);
  CHECK(a.event_times == b.event_times);
  CHECK(a.event_states == b.event_states);
  CHECK(a.event_indices == b.event_indices);
  CHECK(a.event_directions == b.event_directions);
  CHECK(a.final_state == b.final_state);
  CHECK(a.stats.steps == b.stats.steps);
  CHECK(a.stats.rhs_evaluations == b.stats.rhs_evaluations);
}

TEST_CASE("RK4 by default locates every event and interpolates the whole state linearly", "[rk4]") {
  const OscillatorWithEvents system;
  Rk4Options o;
  o.step = kDt;
  std::vector<double> x{1.0, 0.0};
  std::vector<double> ends;  // every step's end state, from the step observer
  std::size_t events[3] = {0, 0, 0};
  std::size_t outputs = 0;
  const std::vector<double> grid = uniform_grid(0.0, 10 * kDt, 30);
  Rk4Integrator(o).integrate(
      system, x, 0.0, grid.back(), grid, [&](double, std::span<const double>) { ++outputs; }, system,
      [&](double t, std::span<double> xe, std::size_t k, int direction) {
        ++events[k];
        // g_k of the linearly interpolated state at the interpolated time: zero up to rounding.
        double g[3];
        system.values(t, xe, g);
        CHECK(std::abs(g[k]) < 1e-12 * system.w);
        CHECK(direction == (k == 0 || k == 2 ? (xe[1] > 0.0 ? 1 : -1) : (xe[0] < 0.0 ? 1 : -1)));
      },
      [&](double, std::span<const double> s) { ends.insert(ends.end(), s.begin(), s.end()); });
  CHECK(outputs == grid.size());  // the grid only
  CHECK(ends.size() == 2 * 301);  // t0 and every step
  CHECK(events[0] >= 7);
  CHECK(events[1] >= 7);
  CHECK(events[2] >= 3);  // q = 0.5, beyond the engine's two
}

TEST_CASE("RK4 refuses output times and t_end off its steps, naming the value", "[rk4]") {
  const OscillatorWithEvents system;
  Rk4Options o;
  o.step = 0.1;
  const Rk4Integrator rk4(o);
  auto run = [&](double t_end, std::vector<double> grid) {
    std::vector<double> x{1.0, 0.0};
    return rk4.integrate(system, x, 0.0, t_end, grid, ignore_state, system, ignore_event);
  };
  CHECK_THROWS_MATCHES(run(1.0, {0.0, 0.15}), std::invalid_argument,
                       Catch::Message("Rk4Integrator: output_times[1] must be t0 + j step for a whole j "
                                      "(t0 = 0, step = 0.1), got 0.15"));
  CHECK_THROWS_WITH(run(1.05, {}), Catch::Contains("t_end") && Catch::Contains("1.05"));
  CHECK_THROWS_WITH(run(1.0, {0.0, 0.0}), Catch::Contains("strictly increasing"));
  CHECK_THROWS_WITH(run(1.0, {1.1}), Catch::Contains("in [t0, t_end]"));
  // Rounding is not "off the step": 0.3 is 3 steps of 0.1 (0.30000000000000004),
  // reported at 0.3 as given, with the third step's state.
  std::vector<double> x{1.0, 0.0};
  std::vector<double> times, states;
  rk4.integrate(system, x, 0.0, 1.0, std::vector<double>{0.3}, [&](double t, std::span<const double> s) {
    times.push_back(t);
    states.assign(s.begin(), s.end());
  }, system, ignore_event);
  std::vector<double> y{1.0, 0.0};
  Rk4Integrator{}.integrate(system, y, 0.0, 0.1, 3, ignore_state);
  REQUIRE(times.size() == 1);
  CHECK(times[0] == 0.3);
  CHECK(states == y);
  // No step, or a bad one.
  std::vector<double> z{1.0, 0.0};
  CHECK_THROWS_WITH(Rk4Integrator{}.integrate(system, z, 0.0, 1.0, std::vector<double>{}, ignore_state,
                                              system, ignore_event),
                    Catch::Contains("step must be set"));
  CHECK_THROWS_AS(Rk4Integrator(Rk4Options{.step = -0.1}), std::invalid_argument);
}

TEST_CASE("RK4 with check_finite fails on a NaN stage with the adaptive methods' message", "[rk4]") {
  const coscad::testing::NanAfterHalf system;
  Rk4Options o;
  o.step = 0.1;
  auto run = [&](const Rk4Options& options) {
    std::vector<double> x{1.0, 0.0};
    Rk4Integrator(options).integrate(system, x, 0.0, 1.0, std::vector<double>{}, ignore_state, NoEvents{},
                                     ignore_event);
    return x;
  };
  CHECK_THROWS_AS(run(o), std::runtime_error);
  CHECK_THROWS_WITH(run(o), Catch::StartsWith("Rk4Integrator: non-finite derivative dx/dt[1] = nan at "
                                              "stage 2 of the step from t = 0.5 at t = 0.55 (h = 0.1); "
                                              "last good values x = ["));
  o.check_finite = false;  // as the 6-argument integrate(): the NaN propagates
  const std::vector<double> x = run(o);
  CHECK(std::isnan(x[1]));
}

TEST_CASE("RK4 ends the run at an event whose callback returns kStop", "[rk4]") {
  const OscillatorWithEvents system;
  Rk4Options o;
  o.step = kDt;
  std::vector<double> x{1.0, 0.0};
  double t_event = 0.0;
  std::vector<double> x_event;
  std::size_t outputs = 0;
  const std::vector<double> grid = uniform_grid(0.0, kDt, 100);
  const Rk4Stats stats = Rk4Integrator(o).integrate(
      system, x, 0.0, grid.back(), grid, [&](double, std::span<const double>) { ++outputs; }, system,
      [&](double t, std::span<double> xe, std::size_t k, int) {
        if (k != 0) return EventAction::kContinue;
        xe[1] = 42.0;  // kept: the run ends here
        t_event = t;
        x_event.assign(xe.begin(), xe.end());
        return EventAction::kStop;
      });
  CHECK(stats.stopped_by_event);
  CHECK(stats.events_located == 2);  // q = 0.5 at t = 1/6 (continue), then q = 0 at t = 1/4
  CHECK(t_event == Approx(0.25).margin(1e-3));
  CHECK(stats.t_final == t_event);
  CHECK(x == x_event);
  CHECK(x[1] == 42.0);
  CHECK(outputs == stats.steps);  // t0 and every step end but the last, whose end comes after the event
}
