// Event functions for the integrators of solvers/ (their semantics for RK45
// and DOP853: solvers/rk45_integrator.h's header comment; RK4's:
// solvers/rk4_integrator.h): the concepts a set of event functions and a
// system that evaluates them with its right-hand side satisfy, the wrappers
// EventFunctionList and NoEvents, and the adaptive methods' helpers to
// bracket an event on a step's dense output (locate_event) and to call the
// user's callback (call_on_event).
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <type_traits>
#include <utility>

#include "solvers/ode_system.h"

namespace coscad {

enum class EventAction { kContinue, kStop };

// m event functions g_k(t, x): count() = m, values(t, x, g) fills g[0..m-1].
template <class E>
concept EventFunctions = requires(const E& e, double t, std::span<const double> x,
                                  std::span<double> g) {
  { e.count() } -> std::convertible_to<std::size_t>;
  e.values(t, x, g);
};

// A system that is its own event functions may also provide
// rhs_and_values(t, x, dxdt, g): rhs(t, x, dxdt) and values(t, x, g) in one
// call, with exactly their results. When the events passed to integrate() are
// the system object itself, the integrator evaluates the last stage of each
// trial step (t_next, x_new, the FSAL point) that way instead of calling
// values() again on the accepted step's end.
template <class S>
concept RhsWithEventValues = requires(const S& s, double t, std::span<const double> x,
                                      std::span<double> dxdt, std::span<double> g) {
  s.rhs_and_values(t, x, dxdt, g);
};

// The same for a SecondOrderSplitSystem: values_with(t, x, terms, g) is
// values(t, x, g) from the position terms at x, to the bit.
template <class S>
concept SplitWithEventValues =
    SecondOrderSplitSystem<S> &&
    requires(const S& s, double t, std::span<const double> x,
             const typename S::PositionTerms& terms, std::span<double> g) {
      s.values_with(t, x, terms, g);
    };

// Wraps a callable f(t, x, g) filling `count` values as EventFunctions.
template <class F>
struct EventFunctionList {
  std::size_t n;
  F f;
  std::size_t count() const { return n; }
  void values(double t, std::span<const double> x, std::span<double> g) const { f(t, x, g); }
};

template <class F>
EventFunctionList<std::decay_t<F>> make_event_functions(std::size_t count, F&& f) {
  return {count, std::forward<F>(f)};
}

struct NoEvents {
  std::size_t count() const { return 0; }
  void values(double, std::span<const double>, std::span<double>) const {}
};

namespace integrator_detail {

inline int sign_of(double v) { return (v > 0.0) - (v < 0.0); }

struct IgnoreEvent {
  void operator()(double, std::span<double>, std::size_t, int) const {}
};

constexpr int kMaxRootIterations = 200;  // far above bisection's ~45 to 1e-12
constexpr double kRootUlps = 4.0;        // event bracket never below 4 ulp of t

// g = the event functions at (t, x); counted in stats.event_function_evaluations.
template <EventFunctions Events, class Stats>
void eval_events(const Events& events, double t, std::span<const double> x, std::span<double> g,
                 Stats& stats) {
  events.values(t, x, g);
  ++stats.event_function_evaluations;
}

// on_event(t, x, k, direction); whether it asked to stop (it returns void:
// never, or an EventAction).
template <class OnEvent>
bool call_on_event(OnEvent& on_event, double t, std::span<double> x, std::size_t k,
                   int direction) {
  using Result = std::invoke_result_t<OnEvent&, double, std::span<double>, std::size_t, int>;
  if constexpr (std::is_void_v<Result>) {
    on_event(t, x, k, direction);
    return false;
  } else {
    static_assert(std::is_same_v<Result, EventAction>,
                  "on_event must return void or coscad::EventAction");
    return on_event(t, x, k, direction) == EventAction::kStop;
  }
}

// Width to which an event in the step [t0, t1] is bracketed.
inline double event_time_tolerance(double event_time_rtol, double t0, double t1) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  return std::max({event_time_rtol * (t1 - t0), kRootUlps * kEps * std::max(std::abs(t0), std::abs(t1)),
                   std::numeric_limits<double>::min()});
}

// Brackets the sign reversal of g_k on the step of `dense` (t_begin, t_end,
// evaluate(t, out)), g_k = ga at its start and gb at its end, against the
// reference sign sign_ref (see rk45_integrator.h): Illinois regula falsi with
// bisection whenever two iterations fail to halve the bracket, until it is
// at most tol wide; returns its end b. xs and g (sizes n and m) are scratch.
template <EventFunctions Events, class Dense, class Stats>
double locate_event(const Events& events, std::size_t k, int sign_ref, const Dense& dense,
                    double ga, double gb, double tol, std::span<double> xs, std::span<double> g,
                    Stats& stats) {
  double a = dense.t_begin();
  double b = dense.t_end();
  enum class Moved { kNone, kA, kB } last = Moved::kNone;
  double width_ref = b - a;
  int without_halving = 0;
  for (int iter = 0; iter < kMaxRootIterations && b - a > tol; ++iter) {
    double c = a + 0.5 * (b - a);
    const bool secant_ok = ga * sign_ref > 0.0 && gb * sign_ref < 0.0;
    if (secant_ok && without_halving < 2) {
      const double cs = b - gb * (b - a) / (gb - ga);
      if (cs > a && cs < b) c = cs;
    }
    dense.evaluate(c, xs);
    eval_events(events, c, xs, g, stats);
    const double gc = g[k];
    if (gc * sign_ref > 0.0) {  // still on the old side
      a = c;
      ga = gc;
      if (last == Moved::kA) gb *= 0.5;  // Illinois: b kept twice, halve its weight
      last = Moved::kA;
    } else {
      b = c;
      gb = gc;
      if (last == Moved::kB) ga *= 0.5;
      last = Moved::kB;
    }
    if (b - a <= 0.5 * width_ref) {
      width_ref = b - a;
      without_halving = 0;
    } else {
      ++without_halving;
    }
  }
  return b;
}

}  // namespace integrator_detail

}  // namespace coscad
