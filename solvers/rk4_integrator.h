// Classical fourth-order Runge-Kutta with a fixed step (the thesis's method,
// section 5.2; Kutta 1901). Butcher tableau:
//     0  |
//    1/2 | 1/2
//    1/2 |  0   1/2
//     1  |  0    0    1
//   -----+--------------------
//        | 1/6  1/3  1/3  1/6
// Global error O(h^4) on smooth problems (tests/test_rk4.cc checks the order
// and the error constant on a harmonic oscillator).
//
// Two ways to call it; both take the same steps with the same arithmetic
// (bit-identical states at the same step ends, tests/test_rk4.cc):
//
// * integrate(system, x, t0, dt, steps, observer): `steps` steps of dt, the
//   observer called as observer(t, x) at the start and after every step,
//   nothing checked. It is written once over the state's scalar type: double
//   for the model, or e.g. boost::multiprecision::cpp_bin_float_50 for the
//   50-digit reference (tests/test_rk4_multiprecision.cc).
//
// * Rk4Integrator(Rk4Options{.step = h}).integrate(system, x, t0, t_end,
//   output_times, observer, events, on_event [, step_observer]): the shape of
//   the adaptive methods' integrate() (solvers/rk45_integrator.h), double
//   only. The steps are t0 + j h, j = 1..N, with t_end = t0 + N h; every
//   output time and t_end must be such a step time (a whole multiple of h
//   from t0, to within kGridUlps ulps of the time: std::invalid_argument
//   naming the value otherwise), and observer(t, x) is called at each output
//   time with the state of that step (t as given). step_observer(t, x), if
//   given, sees the start and every step end, before anything else does.
//   Events (RK4 does not locate them in time; grid resolution, after the
//   thesis): after each step the event functions are evaluated at its end,
//   and event k (k < located_events) occurs in the step (t_a, t_b] when
//     (g_k(t_a) < 0) != (g_k(t_b) < 0) and g_k(t_a) != 0,
//   i.e. g_k leaves the sign class it had at t_a (a zero counts with the
//   positives; a step that starts at an exact zero sees no event). It is
//   placed by linear interpolation of g_k: f = g_k(t_a) / (g_k(t_a) -
//   g_k(t_b)) in (0, 1], event time t_a + f (t_b - t_a), direction +1 if g_k
//   rose, -1 if it fell, and the event state is, by default, the state
//   interpolated linearly between the step's ends,
//     x_i(t_b) - (1 - f) (x_i(t_b) - x_i(t_a)),
//   or what Rk4Options::event_state makes of the step (a hook for a model's
//   own placement). on_event(t, x_event, k, direction) is called for the
//   events of a step in ascending k, before the step end's output; the
//   integration never restarts at an event: a change the callback makes to
//   x_event is discarded, unless it returns EventAction::kStop, which ends
//   integrate() at that event with x = x_event as the callback left it.
//   With check_finite, every stage state and derivative and every new state
//   is checked, and a NaN or inf throws std::runtime_error with the message
//   of the adaptive methods (solvers/rk_messages.h) before the model sees it.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "solvers/ode_system.h"
#include "solvers/rk_events.h"
#include "solvers/rk_messages.h"

namespace coscad {

// A real floating scalar: double, long double, or a multiprecision float
// that specialises std::numeric_limits (Boost.Multiprecision does).
template <class Scalar>
concept Rk4Scalar = std::numeric_limits<Scalar>::is_specialized &&
                    !std::numeric_limits<Scalar>::is_integer &&
                    std::constructible_from<Scalar, double> &&
                    std::constructible_from<Scalar, std::size_t> &&
                    requires(Scalar a, const Scalar& b) {
                      { a + b } -> std::convertible_to<Scalar>;
                      { a * b } -> std::convertible_to<Scalar>;
                      { a / b } -> std::convertible_to<Scalar>;
                      a += b;
                    };

// OdeSystem (solvers/ode_system.h) over an arbitrary scalar; for Scalar =
// double it is the same requirement as OdeSystem.
template <class System, class Scalar>
concept Rk4SystemOver = requires(const System& s, Scalar t, std::span<const Scalar> x,
                                 std::span<Scalar> dxdt) {
  { s.size() } -> std::convertible_to<std::size_t>;
  s.rhs(t, x, dxdt);
};

// An event found in the step [t_begin, t_end], for Rk4Options::event_state.
struct Rk4EventPoint {
  std::size_t index;  // k
  double t_begin;
  double t_end;
  double fraction;  // f = g_k(t_begin) / (g_k(t_begin) - g_k(t_end)), in (0, 1]
  double time;      // t_begin + f (t_end - t_begin)
  std::span<const double> state_begin;
  std::span<const double> state_end;
};

// The settings of the grid-and-events integrate() (the header comment).
struct Rk4Options {
  static constexpr std::size_t kAllEvents = std::numeric_limits<std::size_t>::max();
  double step = 0.0;                     // h, finite and > 0 (0: only the 6-argument integrate())
  std::size_t located_events = kAllEvents;  // events k < located_events are reported
  bool check_finite = true;              // NaN or inf in a stage: std::runtime_error
  // Fills x_event (size n) for an event; empty: the linear interpolation.
  std::function<void(const Rk4EventPoint&, std::span<double> x_event)> event_state = nullptr;
};

struct Rk4Stats : SolverStats {
  std::size_t events_located = 0;              // on_event calls
  std::size_t event_function_evaluations = 0;  // t0 and every step end, when events are located
  bool stopped_by_event = false;
  double t_final = 0.0;  // time of the returned state (t0 + N h, or the stopping event's time)
};

class Rk4Integrator {
  struct IgnoreState {
    void operator()(double, std::span<const double>) const {}
  };

 public:
  static constexpr int order() { return 4; }
  static constexpr const char* kName = "Rk4Integrator";
  // Output times and t_end within this many ulps of a step time are that step's.
  static constexpr double kGridUlps = 64.0;

  explicit Rk4Integrator(Rk4Options options = {}) : options_(std::move(options)) {
    if (!(options_.step >= 0.0) || !std::isfinite(options_.step)) {
      integrator_detail::bad_setting(kName, "step", "finite and > 0 (0: unset)", options_.step);
    }
  }

  const Rk4Options& options() const { return options_; }

  // Advances x from t0 by `steps` steps of size dt. Scalar is deduced from x
  // alone; t0 and dt convert to it (so double call sites pass plain literals).
  template <class Scalar, class System, class Observer>
    requires Rk4Scalar<Scalar> && Rk4SystemOver<System, Scalar>
  SolverStats integrate(const System& system, std::vector<Scalar>& x, std::type_identity_t<Scalar> t0,
                        std::type_identity_t<Scalar> dt, std::size_t steps, Observer&& observer) const {
    Work<Scalar> w(system.size());
    const Steps<Scalar> s(dt);
    SolverStats stats;
    Scalar t = t0;
    observer(t, std::span<const Scalar>(x));
    for (std::size_t step = 0; step < steps; ++step) {
      advance(system, x, t, s, w, NoChecks{});
      // t from the step count, not by accumulation, so the grid stays exact.
      t = t0 + static_cast<Scalar>(step + 1) * dt;
      stats.steps += 1;
      stats.rhs_evaluations += 4;
      observer(t, std::span<const Scalar>(x));
    }
    return stats;
  }

  // The adaptive methods' shape (the header comment), with options().step.
  template <OdeSystem System, class Observer, EventFunctions Events, class OnEvent,
            class StepObserver = IgnoreState>
  Rk4Stats integrate(const System& system, std::vector<double>& x, double t0, double t_end,
                     std::span<const double> output_times, Observer&& observer,
                     const Events& events, OnEvent&& on_event,
                     StepObserver&& step_observer = StepObserver{}) const {
    const std::size_t n = system.size();
    const double h = options_.step;
    const std::size_t total = validate_call(n, x, t0, t_end);
    const std::vector<std::size_t> output_steps = steps_of(output_times, t0, t_end);
    const std::size_t m = events.count();
    const std::size_t located = std::min(options_.located_events, m);
    const bool keep_start = options_.check_finite || located > 0;

    Work<double> w(n);
    const Steps<double> s(h);
    std::vector<double> g_old(m), g_new(m), x_start(keep_start ? n : 0), x_event(located > 0 ? n : 0);
    Rk4Stats stats;
    double t = t0;
    step_observer(t, std::span<const double>(x));
    // Events that are the system itself, evaluated with its right-hand side
    // in one call (RhsWithEventValues): the values at a step's end come with
    // the next step's first stage, one evaluation of the model fewer per
    // step, the same numbers to the bit (the concept's promise).
    constexpr bool kCanFuse = std::is_same_v<System, Events> && RhsWithEventValues<System>;
    bool fused = false;
    if constexpr (kCanFuse) {
      fused = located > 0 && static_cast<const void*>(&system) == static_cast<const void*>(&events);
    }
    bool k1_ready = false;
    auto event_values = [&](double at, std::vector<double>& g) {
      if constexpr (kCanFuse) {
        if (fused) {
          system.rhs_and_values(at, std::span<const double>(x), std::span<double>(w.k1), std::span<double>(g));
          ++stats.event_function_evaluations;
          k1_ready = true;
          return;
        }
      }
      integrator_detail::eval_events(events, at, x, g, stats);
    };
    if (located > 0) event_values(t, g_old);
    std::size_t next_out = 0;
    auto report = [&](std::size_t step) {
      for (; next_out < output_steps.size() && output_steps[next_out] == step; ++next_out) {
        observer(output_times[next_out], std::span<const double>(x));
      }
    };
    report(0);
    for (std::size_t step = 0; step < total; ++step) {
      if (keep_start) std::copy(x.begin(), x.end(), x_start.begin());
      if (options_.check_finite) {
        advance(system, x, t, s, w, FiniteChecks{t, h, x_start}, k1_ready);
      } else {
        advance(system, x, t, s, w, NoChecks{}, k1_ready);
      }
      k1_ready = false;
      const double t_next = t0 + static_cast<double>(step + 1) * h;
      ++stats.steps;
      stats.rhs_evaluations += 4;
      if (options_.check_finite) integrator_detail::check_state(kName, x.data(), t, h, x_start);
      step_observer(t_next, std::span<const double>(x));
      if (located > 0) {
        event_values(t_next, g_new);
        for (std::size_t k = 0; k < located; ++k) {
          const double ga = g_old[k];
          const double gb = g_new[k];
          if ((ga < 0.0) == (gb < 0.0) || ga == 0.0) continue;
          const double f = ga / (ga - gb);
          const Rk4EventPoint point{k, t, t_next, f, t + f * (t_next - t), x_start, x};
          place_event(point, x_event);
          ++stats.events_located;
          if (integrator_detail::call_on_event(on_event, point.time, std::span<double>(x_event), k,
                                               gb > ga ? 1 : -1)) {
            std::copy(x_event.begin(), x_event.end(), x.begin());
            stats.stopped_by_event = true;
            stats.t_final = point.time;
            return stats;
          }
        }
        std::swap(g_old, g_new);
      }
      t = t_next;
      report(step + 1);
    }
    stats.t_final = t;
    return stats;
  }

 private:
  template <class Scalar>
  struct Work {
    explicit Work(std::size_t n) : k1(n), k2(n), k3(n), k4(n), xt(n) {}
    std::vector<Scalar> k1, k2, k3, k4, xt;
  };

  // The step's constants: tableau coefficients, exact in every binary
  // floating type, and their products with dt.
  template <class Scalar>
  struct Steps {
    explicit Steps(const Scalar& step) : dt(step), half_dt(Scalar(0.5) * dt), dt_sixth(dt / Scalar(6.0)) {}
    Scalar dt, half_dt, dt_sixth;
  };

  struct NoChecks {
    template <class Scalar>
    void state(int, const std::vector<Scalar>&) const {}
    template <class Scalar>
    void derivative(int, const Scalar&, const std::vector<Scalar>&) const {}
  };

  // Checks a stage's state before the model sees it and its derivative
  // after; x_start is the step's start, the last good state.
  struct FiniteChecks {
    double t;
    double h;
    std::span<const double> x_start;
    void state(int, const std::vector<double>& xs) const {
      integrator_detail::check_state(kName, xs.data(), t, h, x_start);
    }
    void derivative(int stage, double t_stage, const std::vector<double>& k) const {
      if (integrator_detail::all_finite(k)) return;
      const std::string where = "at stage " + std::to_string(stage) + " of the step from t = " +
                                integrator_detail::format_value(t);
      integrator_detail::check_derivative(kName, k, where.c_str(), t_stage, h, x_start);
    }
  };

  // One step from (t, x), x updated in place; k1_ready: w.k1 already holds
  // f(t, x) (evaluated with the event values).
  template <class Scalar, class System, class Checks>
  static void advance(const System& system, std::vector<Scalar>& x, const Scalar& t,
                      const Steps<Scalar>& s, Work<Scalar>& w, const Checks& checks, bool k1_ready = false) {
    const std::size_t n = x.size();
    const Scalar two(2.0);
    const Scalar t_half = t + s.half_dt;
    const Scalar t_full = t + s.dt;
    if (!k1_ready) system.rhs(t, x, w.k1);
    checks.derivative(1, t, w.k1);
    for (std::size_t i = 0; i < n; ++i) w.xt[i] = x[i] + s.half_dt * w.k1[i];
    checks.state(2, w.xt);
    system.rhs(t_half, w.xt, w.k2);
    checks.derivative(2, t_half, w.k2);
    for (std::size_t i = 0; i < n; ++i) w.xt[i] = x[i] + s.half_dt * w.k2[i];
    checks.state(3, w.xt);
    system.rhs(t_half, w.xt, w.k3);
    checks.derivative(3, t_half, w.k3);
    for (std::size_t i = 0; i < n; ++i) w.xt[i] = x[i] + s.dt * w.k3[i];
    checks.state(4, w.xt);
    system.rhs(t_full, w.xt, w.k4);
    checks.derivative(4, t_full, w.k4);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] += s.dt_sixth * (w.k1[i] + two * w.k2[i] + two * w.k3[i] + w.k4[i]);
    }
  }

  void place_event(const Rk4EventPoint& p, std::span<double> x_event) const {
    if (options_.event_state) {
      options_.event_state(p, x_event);
      return;
    }
    for (std::size_t i = 0; i < x_event.size(); ++i) {
      x_event[i] = p.state_end[i] - (1.0 - p.fraction) * (p.state_end[i] - p.state_begin[i]);
    }
  }

  // The number of steps N from t0 to t_end, after checking the arguments.
  std::size_t validate_call(std::size_t n, const std::vector<double>& x, double t0,
                            double t_end) const {
    using integrator_detail::bad_setting;
    using integrator_detail::format_value;
    if (!(options_.step > 0.0)) bad_setting(kName, "step", "set (finite and > 0)", options_.step);
    if (x.size() != n) {
      throw std::invalid_argument(std::string(kName) + ": x.size() must equal system.size() = " +
                                  std::to_string(n) + ", got " + std::to_string(x.size()));
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(x[i])) bad_setting(kName, "x0[" + std::to_string(i) + "]", "finite", x[i]);
    }
    if (!std::isfinite(t0)) bad_setting(kName, "t0", "finite", t0);
    if (!std::isfinite(t_end)) bad_setting(kName, "t_end", "finite", t_end);
    if (!(t_end > t0)) bad_setting(kName, "t_end", "> t0 = " + format_value(t0), t_end);
    return step_of("t_end", t_end, t0);
  }

  // j with t0 + j h = t (to within kGridUlps ulps of t), or a refusal.
  template <class Name>
  std::size_t step_of(const Name& name, double t, double t0) const {
    const double h = options_.step;
    const double j = std::round((t - t0) / h);
    const double on_grid = t0 + j * h;
    constexpr double kEps = std::numeric_limits<double>::epsilon();
    const double tol = kGridUlps * kEps * std::max(std::abs(t0), std::abs(t));
    if (!(j >= 0.0) || !(std::abs(on_grid - t) <= tol)) {
      integrator_detail::bad_setting(kName, std::string(name_text(name)),
                                     "t0 + j step for a whole j (t0 = " +
                                         integrator_detail::format_value(t0) + ", step = " +
                                         integrator_detail::format_value(h) + ")",
                                     t);
    }
    return static_cast<std::size_t>(j);
  }

  static std::string name_text(const std::string& name) { return name; }
  static std::string name_text(const char* name) { return name; }
  template <class F>
    requires std::invocable<const F&>
  static std::string name_text(const F& name) { return name(); }

  // The step of each output time, after checking them (strictly increasing,
  // in [t0, t_end], each a step time).
  std::vector<std::size_t> steps_of(std::span<const double> times, double t0, double t_end) const {
    using integrator_detail::format_value;
    std::vector<std::size_t> steps(times.size());
    for (std::size_t i = 0; i < times.size(); ++i) {
      // The name only where it is needed: this runs for every output time.
      auto name = [i] { return "output_times[" + std::to_string(i) + "]"; };
      if (!(times[i] >= t0 && times[i] <= t_end)) {
        integrator_detail::bad_setting(
            kName, name(), "in [t0, t_end] = [" + format_value(t0) + ", " + format_value(t_end) + "]",
            times[i]);
      }
      if (i > 0 && !(times[i] > times[i - 1])) {
        integrator_detail::bad_setting(kName, name(),
                                       "> output_times[" + std::to_string(i - 1) + "] = " +
                                           format_value(times[i - 1]) + " (strictly increasing)",
                                       times[i]);
      }
      steps[i] = step_of(name, times[i], t0);
    }
    return steps;
  }

  Rk4Options options_;
};

}  // namespace coscad
