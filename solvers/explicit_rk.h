// What the adaptive explicit Runge-Kutta integrators share (RK45,
// solvers/rk45_integrator.h; DOP853, solvers/dop853_integrator.h): the event
// functions and their concepts, the output grid, the options and statistics,
// the error messages, the stage sums, and the driver ExplicitRkDriver: the
// step loop with error control, the step-size controller, Hairer's starting
// step, output from the dense output, and event location and firing. A
// method supplies its tableau, its trial step and its dense output; the
// semantics of everything here are stated in solvers/rk45_integrator.h's
// header comment, and hold for every method built on it.
//
// The controller (Hairer, Norsett & Wanner II.4; the codes DOPRI5 and
// DOP853): a step is accepted when err <= 1, and then
//   h_new = h clamp(safety err^-expo errold^beta, min_factor, max_factor),
// after a rejection h_new = h clamp(safety err^-expo, min_factor, 1), with
// the method's expo (DOPRI5: 1/5 - 0.75 beta; DOP853: 1/8 - 0.2 beta).
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstring>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "solvers/ode_system.h"

#ifdef __FMA__
#include <immintrin.h>
#endif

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

// Shortest text that reads back as the same double ("-1e-06", "nan", "inf").
inline std::string format_value(double v) {
  std::array<char, 32> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), result.ptr);
}

inline std::string format_state(std::span<const double> x) {
  constexpr std::size_t kMaxShown = 16;  // keeps messages readable for big systems
  std::string out = "[";
  for (std::size_t i = 0; i < x.size() && i < kMaxShown; ++i) {
    out += (i ? ", " : "") + format_value(x[i]);
  }
  if (x.size() > kMaxShown) out += ", ... (" + std::to_string(x.size()) + " values)";
  return out + "]";
}

// who: the integrator ("Rk45Integrator") or function that refuses the value.
[[noreturn]] inline void bad_setting(const char* who, const std::string& name,
                                     const std::string& rule, double value) {
  throw std::invalid_argument(std::string(who) + ": " + name + " must be " + rule + ", got " +
                              format_value(value));
}

// v / sk, with sk = 0 (atol = 0 on a zero component) meaning "no error allowed".
inline double scaled(double v, double sk) {
  if (sk > 0.0) return v / sk;
  return v == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
}

inline int sign_of(double v) { return (v > 0.0) - (v < 0.0); }

inline bool all_finite(std::span<const double> v) {
  return std::all_of(v.begin(), v.end(), [](double vi) { return std::isfinite(vi); });
}

struct IgnoreEvent {
  void operator()(double, std::span<double>, std::size_t, int) const {}
};

struct IgnoreStep {
  template <class Step>
  void operator()(const Step&) const {}
};

}  // namespace integrator_detail

// Builds {t0 + k dt : k = 0..n}, each computed from k (no accumulation).
inline std::vector<double> uniform_grid(double t0, double dt, std::size_t n) {
  if (!std::isfinite(t0)) integrator_detail::bad_setting("uniform_grid", "grid t0", "finite", t0);
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    integrator_detail::bad_setting("uniform_grid", "grid dt", "finite and > 0", dt);
  }
  std::vector<double> times(n + 1);
  for (std::size_t k = 0; k <= n; ++k) times[k] = t0 + static_cast<double>(k) * dt;
  return times;
}

// The step-size controller's defaults of a method's code (Hairer's SAFE,
// FAC1, FAC2 and BETA).
struct ControllerDefaults {
  double safety;
  double min_factor;
  double max_factor;
  double beta;
};

// Settings of an adaptive explicit Runge-Kutta integrator.
template <ControllerDefaults Defaults>
struct ExplicitRkOptions {
  static constexpr double kUnbounded = std::numeric_limits<double>::infinity();
  double rtol = 1e-6;                         // relative tolerance, >= 100 eps
  double atol = 1e-9;                         // absolute tolerance, >= 0
  double max_step = kUnbounded;               // > 0; adaptive mode only
  double min_step = 0.0;                      // user floor for the step, >= 0 (0: only the ulp floor)
  double initial_step = 0.0;                  // > 0: first step; 0: Hairer's algorithm
  double fixed_step = 0.0;                    // > 0: fixed-step mode, no error control, no max_step
  double safety = Defaults.safety;            // controller safety factor, in (0, 1]
  double min_factor = Defaults.min_factor;    // smallest step-size ratio, in (0, 1]
  double max_factor = Defaults.max_factor;    // largest step-size ratio, >= 1
  double beta = Defaults.beta;                // Lund stabilisation, [0, 0.2]
  double event_time_rtol = 1e-12;             // event bracket width relative to the step, (0, 0.5]
  std::size_t max_steps = 1'000'000;          // step attempts before a hard failure, > 0
};

struct ExplicitRkStats : SolverStats {
  // SolverStats::steps: accepted steps; SolverStats::rhs_evaluations: all rhs calls.
  std::size_t rejected_steps = 0;
  std::size_t initial_step_probes = 0;         // rhs calls only for the first step size (0 or 1)
  std::size_t restarts = 0;                    // rhs calls without FSAL: t0 and each event time
  std::size_t dense_output_stages = 0;         // rhs calls only for dense output (DOP853's 3 a step)
  std::size_t events_located = 0;              // on_event calls
  std::size_t event_function_evaluations = 0;  // step ends and root-search points where g was evaluated
  bool stopped_by_event = false;
  double t_final = 0.0;  // time of the returned state (t_end, or the stopping event time)
};

// Buffers of one integration: Stages stage derivatives (k[0] = f at the
// step's start; the method's FSAL stage, f at the step's end).
template <int Stages>
struct ExplicitRkWork {
  ExplicitRkWork(std::size_t n, std::size_t m)
      : xs(n), xs2(n), x_new(n), x_out(n), g_old(m), g_new(m), g_tmp(m), t_located(m) {
    for (auto& kj : k) kj.resize(n);
  }
  std::array<std::vector<double>, Stages> k;
  // xs2: the second stage state of a pair (a split trial step).
  std::vector<double> xs, xs2, x_new, x_out, g_old, g_new, g_tmp, t_located;
};

// The stage sums of a tableau. Tableau::coefficient(row, j) is the weight of
// k_j in a row (a stage's a_ij, an error or dense-output row): a constant
// expression, so zero weights cost nothing.
template <class Tableau>
struct RkStageSums {
  template <std::size_t>
  using StageDerivative = const double* __restrict;
  using Pair = double __attribute__((vector_size(16)));  // two lanes, each its own IEEE double

  template <int Row, std::size_t J, class V>
  static void add_term(V& sum, V kjq) {
    // V{} + c: the coefficient in every lane of V (c itself for a double).
    constexpr double c = Tableau::coefficient(Row, J);
    if constexpr (c != 0.0) sum = multiply_add(V{} + c, kjq, sum);
  }
  // a b + c: one rounding (a fused multiply-add) where the target has FMA,
  // two elsewhere; the same in every lane and in the scalar tail, so the
  // stages' values do not depend on how a size splits into pairs.
  static double multiply_add(double a, double b, double c) {
#ifdef __FMA__
    return std::fma(a, b, c);
#else
    return a * b + c;
#endif
  }
  static Pair multiply_add(Pair a, Pair b, Pair c) {
#ifdef __FMA__
    return _mm_fmadd_pd(a, b, c);
#else
    return a * b + c;
#endif
  }
  static Pair load_pair(const double* p) {
    Pair v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  // out[q] = base[q] + h sum_j coefficient(Row, j) k_j[q] for q < n (no
  // base: h times the sum), the sum over the nonzero coefficients in
  // ascending j from 0.0: the same sum as over every j (a zero coefficient
  // adds a zero to a sum that starts at +0.0, which changes no bit of it; the
  // stage derivatives are finite). Two components at a time, each with the
  // scalar operations in the scalar order. Returns whether every out[q] is
  // finite (v - v is 0 for a finite v, NaN otherwise). out, base and the k_j
  // are distinct buffers.
  template <int Row, bool WithBase, class Count, std::size_t... J>
  static bool combine_rows(double* __restrict out, const double* __restrict base, double h,
                           Count n, StageDerivative<J>... kj) {
    const Pair hh = {h, h};
    Pair zero = {0.0, 0.0};
    std::size_t q = 0;
    for (; q + 2 <= n; q += 2) {
      Pair sum = {0.0, 0.0};
      (add_term<Row, J>(sum, load_pair(kj + q)), ...);
      Pair v;
      if constexpr (WithBase) {
        v = multiply_add(hh, sum, load_pair(base + q));
      } else {
        v = hh * sum;
      }
      std::memcpy(out + q, &v, sizeof v);
      zero += v - v;
    }
    double tail = 0.0;
    for (; q < n; ++q) {
      double sum = 0.0;
      (add_term<Row, J>(sum, kj[q]), ...);
      const double v = WithBase ? multiply_add(h, sum, base[q]) : h * sum;
      out[q] = v;
      tail += v - v;
    }
    return zero[0] == 0.0 && zero[1] == 0.0 && tail == 0.0;
  }
  // Count: std::size_t, or std::integral_constant for a size fixed at
  // compile time (the loops then unroll; the same operations).
  template <int Row, bool WithBase, class Count, std::size_t... J>
  static bool combine(double* out, const double* base, double h, Count n,
                      const double* const* k, std::index_sequence<J...>) {
    return combine_rows<Row, WithBase, Count, J...>(out, base, h, n, k[J]...);
  }
};

// What a method's dense output keeps of an accepted step [t0, t1]: Terms
// coefficient vectors r_[m] (r_[0] = x(t0)), the end state x1, and the
// parts every extension shares: evaluate() with its range check and exact
// end, and the Hermite part of Shampine's (DOPRI5) and Hairer's (DOP853)
// extensions. Derived (CRTP) provides kName and value(i, s, 1 - s), its
// polynomial in s = (t - t0) / (t1 - t0) for component i.
template <class Derived, int Terms>
class RkDenseOutput {
 public:
  double t_begin() const { return t0_; }
  double t_end() const { return t1_; }
  std::size_t size() const { return x1_.size(); }
  std::span<const double> state_begin() const { return r_[0]; }
  std::span<const double> state_end() const { return x1_; }

  // u(t) for t in [t_begin, t_end]; exactly the step's states at both ends.
  void evaluate(double t, std::span<double> out) const {
    if (!(t >= t0_ && t <= t1_)) {
      throw std::out_of_range(std::string(Derived::kName) + ": t = " +
                              integrator_detail::format_value(t) + " outside the step [" +
                              integrator_detail::format_value(t0_) + ", " +
                              integrator_detail::format_value(t1_) + "]");
    }
    if (t == t1_) {
      std::copy(x1_.begin(), x1_.end(), out.begin());
      return;
    }
    const double s = (t - t0_) / (t1_ - t0_);
    const double s1 = 1.0 - s;
    const Derived& self = static_cast<const Derived&>(*this);
    for (std::size_t i = 0; i < x1_.size(); ++i) out[i] = self.value(i, s, s1);
  }

 protected:
  explicit RkDenseOutput(std::size_t n) : x1_(n) {
    for (auto& r : r_) r.resize(n);
  }

  // Component i: r0 = x0, r1 = x1 - x0, r2 = h f0 - r1, r3 = r1 - h f1 - r2,
  // and the end state x1.
  void set_hermite(std::size_t i, double h, double x0, double x1, double f0, double f1) {
    const double diff = x1 - x0;
    const double bspl = h * f0 - diff;
    r_[0][i] = x0;
    r_[1][i] = diff;
    r_[2][i] = bspl;
    r_[3][i] = diff - h * f1 - bspl;
    x1_[i] = x1;
  }

  double t0_ = 0.0;
  double t1_ = 0.0;
  std::array<std::vector<double>, Terms> r_;
  std::vector<double> x1_;
};

// The driver. Method (derived from it, CRTP) provides:
//   kName, the integrator's name in messages (Stages: the size of its k);
//   Tableau (c, coefficient(row, j)) and Sums = RkStageSums<Tableau>;
//   kFsalStage, the index of f(t_next, x_new); kStagesPerStep, the rhs calls
//   of one trial step; kInitialStepOrder, Hairer's IORD for the starting
//   step; controller_exponent(); Dense (constructed from n, with t_begin,
//   t_end, evaluate(t, out));
//   attempt(system, t, h, t_next, x, w, g): one trial step, x_new and
//   k[1..kFsalStage], returning err^2 (throws on a non-finite value);
//   build_dense(system, dense, t, t_next, x, w, stats): the dense output of
//   the accepted step.
template <class Method, class Options, int Stages>
class ExplicitRkDriver {
 public:
  using Stats = ExplicitRkStats;
  using Work = ExplicitRkWork<Stages>;

  explicit ExplicitRkDriver(Options options) : options_(options) { validate_options(); }

  const Options& options() const { return options_; }

  // Without events.
  template <OdeSystem System, class Observer>
  Stats integrate(const System& system, std::vector<double>& x, double t0, double t_end,
                  std::span<const double> output_times, Observer&& observer) const {
    return integrate(system, x, t0, t_end, output_times, observer, NoEvents{},
                     integrator_detail::IgnoreEvent{});
  }

  // Integrates x from t0 to t_end (x holds the final state on return), calling
  // observer(t, std::span<const double>) at each output time, on_event(t,
  // std::span<double>, std::size_t k, int direction) at each event, and
  // on_step(const Dense&) after each accepted step, before events are looked
  // for in it (diagnostics; the part after an event is discarded).
  template <OdeSystem System, class Observer, EventFunctions Events, class OnEvent,
            class OnStep = integrator_detail::IgnoreStep>
  Stats integrate(const System& system, std::vector<double>& x, double t0, double t_end,
                  std::span<const double> output_times, Observer&& observer,
                  const Events& events, OnEvent&& on_event, OnStep&& on_step = OnStep{}) const {
    using integrator_detail::format_state;
    using integrator_detail::format_value;
    const Method& method = static_cast<const Method&>(*this);
    const std::size_t n = system.size();
    validate_call(n, x, t0, t_end, output_times);
    const Options& o = options_;
    const bool fixed = o.fixed_step > 0.0;

    Work w(n, events.count());
    Stats stats;
    // The system as its own event functions: g at each step end comes with the FSAL stage.
    bool fused_events = false;
    if constexpr (std::is_same_v<System, Events> && fuses_events<System>()) {
      fused_events = static_cast<const void*>(&system) == static_cast<const void*>(&events) &&
                     !w.g_new.empty();
    }
    double t = t0;
    system.rhs(t, std::span<const double>(x), std::span<double>(w.k[0]));
    ++stats.rhs_evaluations;
    ++stats.restarts;
    check_derivative(w.k[0], "at the initial state", t, 0.0, x);

    const std::size_t m = w.g_old.size();
    std::vector<int> sign_ref(m, 0);
    if (m > 0) {
      eval_events(events, t, x, w.g_old, stats);
      for (std::size_t j = 0; j < m; ++j) sign_ref[j] = integrator_detail::sign_of(w.g_old[j]);
    }
    std::size_t next_out = 0;
    while (next_out < output_times.size() && output_times[next_out] <= t) {
      observer(output_times[next_out], std::span<const double>(x));
      ++next_out;
    }

    double h = fixed ? o.fixed_step : o.initial_step;
    if (!fixed && h == 0.0) h = hairer_initial_step(system, t, x, t_end, w, stats);
    const double expo = method.controller_exponent();
    double err_old = kMinErrOld;
    bool last_rejected = false;
    double segment_t = t;  // fixed-step mode: steps are segment_t + k fixed_step
    std::size_t segment_k = 0;
    typename Method::Dense dense(n);

    while (t < t_end) {
      if (stats.steps + stats.rejected_steps >= o.max_steps) {
        throw std::runtime_error(std::string(Method::kName) + ": more than max_steps = " +
                                 std::to_string(o.max_steps) + " step attempts, at t = " +
                                 format_value(t) + " (h = " + format_value(h) +
                                 "); last good values x = " + format_state(x));
      }
      double t_next = 0.0;
      if (fixed) {
        t_next = segment_t + static_cast<double>(segment_k + 1) * o.fixed_step;
        if (t_next + kLastStepStretch * o.fixed_step >= t_end) t_next = t_end;
      } else {
        h = std::min(h, o.max_step);
        const double h_min =
            std::max(o.min_step, kUnderflowUlps * kEps * std::max(std::abs(t), t_end - t0));
        if (!(h >= h_min)) {
          throw std::runtime_error(std::string(Method::kName) + ": step size underflow at t = " +
                                   format_value(t) + ": step h = " + format_value(h) +
                                   " below the minimum " + format_value(h_min) +
                                   "; last good values x = " + format_state(x));
        }
        t_next = (t + (1.0 + kLastStepStretch) * h >= t_end) ? t_end : t + h;
      }
      const double h_step = t_next - t;
      double* const g_fused = fused_events ? w.g_new.data() : nullptr;
      const double err2 = method.attempt(system, t, h_step, t_next, x, w, g_fused);  // err^2
      stats.rhs_evaluations += Method::kStagesPerStep;

      double h_new = h_step;
      if (!fixed) {
        // err^-expo from err^2 itself: no square root or division before
        // the power on the path every later stage waits on.
        const double inverse_fac_err = std::pow(err2, -0.5 * expo);
        if (!(err2 <= 1.0)) {  // err <= 1
          ++stats.rejected_steps;
          h = h_step * std::clamp(o.safety * inverse_fac_err, o.min_factor, 1.0);
          last_rejected = true;
          continue;
        }
        const double err = std::sqrt(err2);
        const double factor = o.safety * inverse_fac_err * std::pow(err_old, o.beta);
        h_new = h_step * std::clamp(factor, o.min_factor, o.max_factor);
        if (last_rejected) h_new = std::min(h_new, h_step);
        err_old = std::max(err, kMinErrOld);
      }
      ++stats.steps;
      ++segment_k;
      // The dense output of the step is built only when something reads it
      // (on_step, an output time in the step, an event); it is the same
      // whenever it is built.
      bool dense_ready = false;
      auto ensure_dense = [&] {
        if (dense_ready) return;
        method.build_dense(system, dense, t, t_next, x, w, stats);
        dense_ready = true;
      };
      if constexpr (!std::is_same_v<std::decay_t<OnStep>, integrator_detail::IgnoreStep>) {
        ensure_dense();
        on_step(std::as_const(dense));
      }

      bool event_fired = false;
      if (m > 0) {
        if (fused_events) {
          ++stats.event_function_evaluations;  // computed with the last stage
        } else {
          eval_events(events, t_next, w.x_new, w.g_new, stats);
        }
        const double tol = event_time_tolerance(t, t_next);
        double t_star = t_next;
        std::size_t k_star = m;
        std::vector<double>& located = w.t_located;
        for (std::size_t j = 0; j < m; ++j) {
          located[j] = kNotTriggered;
          if (sign_ref[j] == 0 || w.g_new[j] * sign_ref[j] >= 0.0) continue;
          ensure_dense();
          located[j] =
              locate_event(events, j, sign_ref[j], dense, w.g_old[j], w.g_new[j], tol, w, stats);
          if (k_star == m || located[j] < t_star) {
            t_star = located[j];
            k_star = j;
          }
        }
        if (k_star < m) {
          event_fired = true;
          report(observer, output_times, next_out, t_star, dense, w.x_out);
          dense.evaluate(t_star, x);
          t = t_star;
          eval_events(events, t, x, w.g_tmp, stats);
          std::vector<int> direction(m, 0);
          for (std::size_t j = 0; j < m; ++j) {
            if (sign_ref[j] == 0) continue;
            const bool same_time = located[j] - t_star <= tol;  // indistinguishable from t*
            const bool reversed = w.g_tmp[j] * sign_ref[j] < 0.0;
            if (same_time || reversed) direction[j] = -sign_ref[j];
          }
          bool stop = false;
          for (std::size_t j = 0; j < m; ++j) {
            if (direction[j] == 0) continue;
            ++stats.events_located;
            stop = call_on_event(on_event, t, std::span<double>(x), j, direction[j]) || stop;
          }
          if (stop) {
            stats.stopped_by_event = true;
            stats.t_final = t;
            return stats;
          }
          system.rhs(t, std::span<const double>(x), std::span<double>(w.k[0]));
          ++stats.rhs_evaluations;
          ++stats.restarts;
          check_derivative(w.k[0], "after the event", t, 0.0, x);
          eval_events(events, t, x, w.g_old, stats);
          for (std::size_t j = 0; j < m; ++j) {
            if (direction[j] != 0) {
              sign_ref[j] = 0;
            } else if (w.g_old[j] != 0.0) {
              sign_ref[j] = integrator_detail::sign_of(w.g_old[j]);
            }
          }
          segment_t = t;
          segment_k = 0;
        }
      }
      if (!event_fired) {
        if (next_out < output_times.size() && output_times[next_out] <= t_next) ensure_dense();
        report(observer, output_times, next_out, t_next, dense, w.x_out);
        t = t_next;
        std::copy(w.x_new.begin(), w.x_new.end(), x.begin());
        std::swap(w.k[0], w.k[Method::kFsalStage]);  // FSAL
        for (std::size_t j = 0; j < m; ++j) {
          if (w.g_new[j] != 0.0) sign_ref[j] = integrator_detail::sign_of(w.g_new[j]);
        }
        std::swap(w.g_old, w.g_new);
      }
      if (!fixed) {
        h = h_new;
        last_rejected = false;
      }
    }
    stats.t_final = t;
    return stats;
  }

 protected:
  static constexpr double kEps = std::numeric_limits<double>::epsilon();
  static constexpr double kLastStepStretch = 0.01;  // DOPRI5, DOP853: land on t_end if within 1 %
  static constexpr double kUnderflowUlps = 16.0;    // a step below this many ulps of t is lost
  static constexpr double kMinErrOld = 1e-4;        // DOPRI5's floor for the previous error
  static constexpr int kMaxRootIterations = 200;    // far above bisection's ~45 to 1e-12
  static constexpr double kRootUlps = 4.0;          // event bracket never below 4 ulp of t
  static constexpr double kNotTriggered = std::numeric_limits<double>::infinity();

  [[noreturn]] static void bad_setting(const std::string& name, const std::string& rule,
                                       double value) {
    integrator_detail::bad_setting(Method::kName, name, rule, value);
  }

  void validate_options() const {
    const Options& o = options_;
    const double rtol_min = 100.0 * kEps;
    if (!(o.rtol >= rtol_min) || !std::isfinite(o.rtol)) {
      bad_setting("rtol",
                  "finite and >= " + integrator_detail::format_value(rtol_min) +
                      " (100 machine epsilons)",
                  o.rtol);
    }
    if (!(o.atol >= 0.0) || !std::isfinite(o.atol)) bad_setting("atol", "finite and >= 0", o.atol);
    if (!(o.max_step > 0.0)) bad_setting("max_step", "> 0 (infinity allowed)", o.max_step);
    if (!(o.min_step >= 0.0) || !std::isfinite(o.min_step)) {
      bad_setting("min_step", "finite and >= 0", o.min_step);
    }
    if (!(o.min_step < o.max_step)) bad_setting("min_step", "< max_step", o.min_step);
    if (!(o.initial_step >= 0.0) || !std::isfinite(o.initial_step)) {
      bad_setting("initial_step", "finite and >= 0 (0: automatic)", o.initial_step);
    }
    if (!(o.fixed_step >= 0.0) || !std::isfinite(o.fixed_step)) {
      bad_setting("fixed_step", "finite and >= 0 (0: adaptive)", o.fixed_step);
    }
    if (!(o.safety > 0.0 && o.safety <= 1.0)) bad_setting("safety", "in (0, 1]", o.safety);
    if (!(o.min_factor > 0.0 && o.min_factor <= 1.0)) {
      bad_setting("min_factor", "in (0, 1]", o.min_factor);
    }
    if (!(o.max_factor >= 1.0) || !std::isfinite(o.max_factor)) {
      bad_setting("max_factor", "finite and >= 1", o.max_factor);
    }
    if (!(o.beta >= 0.0 && o.beta <= 0.2)) bad_setting("beta", "in [0, 0.2]", o.beta);
    if (!(o.event_time_rtol > 0.0 && o.event_time_rtol <= 0.5)) {
      bad_setting("event_time_rtol", "in (0, 0.5]", o.event_time_rtol);
    }
    if (o.max_steps == 0) bad_setting("max_steps", "> 0", 0.0);
  }

  static void validate_call(std::size_t n, const std::vector<double>& x, double t0, double t_end,
                            std::span<const double> output_times) {
    using integrator_detail::format_value;
    if (x.size() != n) {
      throw std::invalid_argument(std::string(Method::kName) +
                                  ": x.size() must equal system.size() = " + std::to_string(n) +
                                  ", got " + std::to_string(x.size()));
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(x[i])) bad_setting("x0[" + std::to_string(i) + "]", "finite", x[i]);
    }
    if (!std::isfinite(t0)) bad_setting("t0", "finite", t0);
    if (!std::isfinite(t_end)) bad_setting("t_end", "finite", t_end);
    if (!(t_end > t0)) bad_setting("t_end", "> t0 = " + format_value(t0), t_end);
    double previous = t0;
    for (std::size_t i = 0; i < output_times.size(); ++i) {
      const double ti = output_times[i];
      const std::string name = "output_times[" + std::to_string(i) + "]";
      if (!(ti >= t0 && ti <= t_end)) {
        bad_setting(name, "in [t0, t_end] = [" + format_value(t0) + ", " + format_value(t_end) + "]",
                    ti);
      }
      if (i > 0 && !(ti > previous)) {
        bad_setting(name,
                    "> output_times[" + std::to_string(i - 1) + "] = " + format_value(previous) +
                        " (strictly increasing)",
                    ti);
      }
      previous = ti;
    }
  }

  static void check_derivative(std::span<const double> f, const char* where, double t, double h,
                               std::span<const double> x_good) {
    using integrator_detail::format_value;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (std::isfinite(f[i])) continue;
      throw std::runtime_error(std::string(Method::kName) + ": non-finite derivative dx/dt[" +
                               std::to_string(i) + "] = " + format_value(f[i]) + " " + where +
                               " at t = " + format_value(t) + " (h = " + format_value(h) +
                               "); last good values x = " + integrator_detail::format_state(x_good));
    }
  }

  // A non-finite component of a trial step's state xs (after its
  // derivatives were found finite).
  static void check_state(const double* xs, double t, double h, std::span<const double> x) {
    using integrator_detail::format_value;
    for (std::size_t q = 0; q < x.size(); ++q) {
      if (std::isfinite(xs[q])) continue;
      throw std::runtime_error(std::string(Method::kName) + ": non-finite state x[" +
                               std::to_string(q) + "] = " + format_value(xs[q]) +
                               " in the step from t = " + format_value(t) +
                               " (h = " + format_value(h) + "); last good values at t = " +
                               format_value(t) + ": x = " + integrator_detail::format_state(x));
    }
  }

  template <EventFunctions Events>
  static void eval_events(const Events& events, double t, std::span<const double> x,
                          std::span<double> g, Stats& stats) {
    events.values(t, x, g);
    ++stats.event_function_evaluations;
  }

  template <class OnEvent>
  static bool call_on_event(OnEvent& on_event, double t, std::span<double> x, std::size_t k,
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

  template <class Observer, class Dense>
  static void report(Observer& observer, std::span<const double> times, std::size_t& next,
                     double t_upper, const Dense& dense, std::vector<double>& buf) {
    while (next < times.size() && times[next] <= t_upper) {
      dense.evaluate(times[next], buf);
      observer(times[next], std::span<const double>(buf));
      ++next;
    }
  }

  // The error scale of component i: atol + rtol max(|x_i|, |x_new_i|).
  double error_scale(double xi, double x_new_i) const {
    return options_.atol + options_.rtol * std::max(std::abs(xi), std::abs(x_new_i));
  }

  // err^2, the mean of the squared scaled errors (the controller takes its
  // power directly; err itself is its square root). Two running sums, even
  // and odd components, halve the chain of additions the next step waits on.
  double error_mean_square(std::span<const double> x, std::span<const double> x_new,
                           std::span<const double> e) const {
    if (x.empty()) return 0.0;
    double sum[2] = {0.0, 0.0};
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double r = integrator_detail::scaled(e[i], error_scale(x[i], x_new[i]));
      sum[i % 2] += r * r;
    }
    return (sum[0] + sum[1]) * (1.0 / static_cast<double>(x.size()));
  }

  // Hairer, Norsett & Wanner II.4, "starting step size" (one rhs probe).
  template <OdeSystem System>
  double hairer_initial_step(const System& system, double t0, std::span<const double> x,
                             double t_end, Work& w, Stats& stats) const {
    constexpr double kSmallNorm = 1e-5;        // Hairer: norms below this give no scale
    constexpr double kFallbackStep = 1e-6;     // Hairer's h0 without a scale
    constexpr double kFirstGuess = 0.01;       // h0 = 0.01 |x| / |f|
    constexpr double kMaxGrowth = 100.0;       // h <= 100 h0
    constexpr double kFlatDerivative = 1e-15;  // Hairer: |f|, |f'| this small give no scale
    constexpr double kFlatShrink = 1e-3;       // ... and then h1 = max(1e-6, 1e-3 h0)
    // 1/IORD: DOPRI5 5 (p + 1, p = 4 the estimator's order), DOP853 8.
    constexpr double kExponent = 1.0 / Method::kInitialStepOrder;
    const std::size_t n = x.size();
    const std::vector<double>& f0 = w.k[0];
    auto rms = [&](auto&& component) {
      if (n == 0) return 0.0;
      double sum = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double sk = options_.atol + options_.rtol * std::abs(x[i]);
        const double r = integrator_detail::scaled(component(i), sk);
        sum += r * r;
      }
      return std::sqrt(sum / static_cast<double>(n));
    };
    const double d0 = rms([&](std::size_t i) { return x[i]; });
    const double d1 = rms([&](std::size_t i) { return f0[i]; });
    double h0 = (d0 < kSmallNorm || d1 < kSmallNorm) ? kFallbackStep : kFirstGuess * d0 / d1;
    if (!(h0 > 0.0) || !std::isfinite(h0)) h0 = kFallbackStep;
    h0 = std::min({h0, options_.max_step, t_end - t0});
    for (std::size_t i = 0; i < n; ++i) w.xs[i] = x[i] + h0 * f0[i];
    std::vector<double>& f1 = w.k[1];
    system.rhs(t0 + h0, std::span<const double>(w.xs), std::span<double>(f1));
    ++stats.rhs_evaluations;
    ++stats.initial_step_probes;
    check_derivative(f1, "at the initial step probe", t0 + h0, h0, x);
    const double d2 = rms([&](std::size_t i) { return f1[i] - f0[i]; }) / h0;
    const double d_max = std::max(d1, d2);
    const double h1 = (d_max <= kFlatDerivative) ? std::max(kFallbackStep, h0 * kFlatShrink)
                                                 : std::pow(kFirstGuess / d_max, kExponent);
    double h = std::min(kMaxGrowth * h0, h1);
    if (!(h > 0.0) || !std::isfinite(h)) h = h0;
    return h;
  }

  // Width to which an event in the step [t0, t1] is bracketed.
  double event_time_tolerance(double t0, double t1) const {
    return std::max({options_.event_time_rtol * (t1 - t0),
                     kRootUlps * kEps * std::max(std::abs(t0), std::abs(t1)),
                     std::numeric_limits<double>::min()});
  }

  // Brackets the sign reversal of g_k on the step (see rk45_integrator.h).
  template <EventFunctions Events, class Dense>
  double locate_event(const Events& events, std::size_t k, int sign_ref, const Dense& dense,
                      double ga, double gb, double tol, Work& w, Stats& stats) const {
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
      dense.evaluate(c, w.xs);
      eval_events(events, c, w.xs, w.g_tmp, stats);
      const double gc = w.g_tmp[k];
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

  // --- The stages of a trial step, for any tableau (Method::Tableau,
  // Method::Sums = RkStageSums<Tableau>, stage Method::kFsalStage = f at
  // (t_next, x_new)).

  // Stage I's time: stages with c = 1 are evaluated at t_next itself, so FSAL
  // sees the exact end time.
  template <int I>
  static double stage_time(double t, double h, double t_next) {
    using T = typename Method::Tableau;
    return (T::c[I] == 1.0) ? t_next : t + T::c[I] * h;
  }

  // Throws if k_I (the derivatives of stage I) has a non-finite value.
  template <int I>
  static void check_stage_derivative(const double* k, std::size_t n, double t, double h,
                                     double t_next, std::span<const double> x) {
    const std::span<const double> derivative(k, n);
    if (integrator_detail::all_finite(derivative)) return;
    const std::string where = "at stage " + std::to_string(I + 1) +
                              " of the step from t = " + integrator_detail::format_value(t);
    check_derivative(derivative, where.c_str(), stage_time<I>(t, h, t_next), h, x);
  }

  // Stage I's state xs has a non-finite value: throws for the derivative of
  // stage I - 1 that made it so or, from the FSAL stage on, for the state
  // itself (k_0 was checked when it was computed: FSAL, as the last step's
  // FSAL stage).
  template <int I>
  static void stage_state_failure(const double* xs, const double* const* k, double t, double h,
                                  double t_next, std::span<const double> x) {
    const std::size_t n = x.size();
    if constexpr (I > 1) check_stage_derivative<I - 1>(k[I - 1], n, t, h, t_next, x);
    if constexpr (I >= Method::kFsalStage) check_state(xs, t, h, x);
  }

  // Stage I of a trial step: its state x + h sum_j a_Ij k_j, then
  // k_I = f(t_I, state); the FSAL stage's state is x_new and, when g is not
  // null, the event functions at (t_next, x_new) come with it. The
  // derivatives of a stage are checked through the next stage's state: each
  // takes k_{I-1} with a nonzero coefficient, so a non-finite derivative
  // makes it non-finite, and only then are the derivatives looked at, before
  // any further evaluation: the same failures, with the same messages, as
  // checking every k_I at once. (The FSAL stage's k is checked by the method.)
  template <int I, OdeSystem System>
  static void stage(const System& system, double t, double h, double t_next,
                    std::span<const double> x, Work& w, double* const* k, double* g) {
    using Sums = typename Method::Sums;
    static_assert(Method::Tableau::coefficient(I, I - 1) != 0.0, "the check of k_{I-1} relies on it");
    constexpr bool last = I == Method::kFsalStage;
    const std::size_t n = x.size();
    double* xs = last ? w.x_new.data() : w.xs.data();
    const bool finite =
        Sums::template combine<I, true>(xs, x.data(), h, n, k, std::make_index_sequence<I>{});
    if (!finite) stage_state_failure<I>(xs, k, t, h, t_next, x);
    const double ti = stage_time<I>(t, h, t_next);
    const std::span<const double> state(xs, n);
    const std::span<double> derivative(k[I], n);
    if constexpr (last && RhsWithEventValues<System>) {
      if (g) {
        system.rhs_and_values(ti, state, derivative, std::span<double>(g, w.g_new.size()));
      } else {
        system.rhs(ti, state, derivative);
      }
    } else {
      system.rhs(ti, state, derivative);
    }
  }

  // Stages First..Last of a trial step, in order.
  template <int First, int Last, OdeSystem System>
  static void stages(const System& system, double t, double h, double t_next,
                     std::span<const double> x, Work& w, double* const* k, double* g) {
    [&]<int... I>(std::integer_sequence<int, I...>) {
      (stage<First + I>(system, t, h, t_next, x, w, k, g), ...);
    }(std::make_integer_sequence<int, Last - First + 1>{});
  }

  // The stage derivatives' buffers.
  static std::array<double*, Stages> stage_pointers(Work& w) {
    std::array<double*, Stages> k{};
    for (std::size_t j = 0; j < k.size(); ++j) k[j] = w.k[j].data();
    return k;
  }

  template <std::size_t N>
  using Fixed = std::integral_constant<std::size_t, N>;
  static std::size_t twice(std::size_t n) { return 2 * n; }
  template <std::size_t N>
  static Fixed<2 * N> twice(Fixed<N>) { return {}; }

  // f(n) with n = x.size() / 2 as a Fixed size for the cam-follower sizes
  // (7 and 4 DOF), the loops unrolled, any other at run time: the same
  // operations; the unrolled ones 3 % faster on the basic case (measured
  // A/B, warm, RK45).
  template <class F>
  static decltype(auto) with_half_size(std::size_t size, F&& f) {
    switch (size) {
      case 14: return f(Fixed<7>{});
      case 8: return f(Fixed<4>{});
      default: return f(size / 2);
    }
  }

  // out[q] = in[q] for q < n, two at a time: with n fixed at compile time
  // these are plain loads and stores, where std::copy (and a plain loop,
  // which GCC turns back into one) calls memmove: 4 % of the basic case, in
  // six calls per step (measured, RK45).
  template <class Half>
  static void copy_half(double* out, const double* in, Half n) {
    using Sums = typename Method::Sums;
    std::size_t q = 0;
    for (; q + 2 <= n; q += 2) {
      const typename Sums::Pair v = Sums::load_pair(in + q);
      std::memcpy(out + q, &v, sizeof v);
    }
    if (q < n) out[q] = in[q];
  }

  // Stages I and I + 1 of a trial step of a SecondOrderSplitSystem, with the
  // arithmetic of stage() and so the same results. A stage's positions
  // x_q + h sum_j a_Ij v_j read only the velocities of the earlier stages
  // (the position half of k_j is stage j's velocity), so once stage I's
  // state is known, stage I + 1's positions are too; the position terms of
  // the two stages (nearly all of the cost) are then evaluated side by side,
  // one after the other with no data between them, so the processor overlaps
  // them. The checks are those of stage(), at the same points: a stage's
  // state is checked, whole, before its accelerations are evaluated.
  // n = x.size() / 2.
  template <int I, SecondOrderSplitSystem System, class Half>
  static void split_pair(const System& system, double t, double h, double t_next,
                         std::span<const double> x, Work& w, double* const* k, double* g,
                         Half n) {
    using Sums = typename Method::Sums;
    constexpr int J = I + 1;
    constexpr bool last = J == Method::kFsalStage;
    const std::size_t size = twice(n);
    std::array<const double*, Stages> kv{};
    for (std::size_t j = 0; j < kv.size(); ++j) kv[j] = k[j] + n;
    double* const xi = w.xs.data();
    double* const xj = last ? w.x_new.data() : w.xs2.data();
    // Stage I's state, whole; its velocities are its position derivatives.
    bool finite = Sums::template combine<I, true>(xi, x.data(), h, n, k, std::make_index_sequence<I>{});
    finite = Sums::template combine<I, true>(xi + n, x.data() + n, h, n, kv.data(),
                                             std::make_index_sequence<I>{}) &&
             finite;
    if (!finite) stage_state_failure<I>(xi, k, t, h, t_next, x);
    copy_half(k[I], xi + n, n);
    // Stage J's positions; then both stages' position terms, side by side.
    const bool positions_finite =
        Sums::template combine<J, true>(xj, x.data(), h, n, k, std::make_index_sequence<J>{});
    const double ti = stage_time<I>(t, h, t_next);
    const double tj = stage_time<J>(t, h, t_next);
    const typename System::PositionTerms terms_i = system.position_terms(ti, xi);
    const typename System::PositionTerms terms_j = system.position_terms(tj, xj);
    system.accelerations(ti, xi, xi + n, terms_i, k[I] + n);
    // Stage J's velocities, with stage I's accelerations.
    finite = Sums::template combine<J, true>(xj + n, x.data() + n, h, n, kv.data(),
                                             std::make_index_sequence<J>{}) &&
             positions_finite;
    if (!finite) stage_state_failure<J>(xj, k, t, h, t_next, x);
    copy_half(k[J], xj + n, n);
    system.accelerations(tj, xj, xj + n, terms_j, k[J] + n);
    if constexpr (last && SplitWithEventValues<System>) {
      if (g) system.values_with(tj, std::span<const double>(xj, size), terms_j,
                                std::span<double>(g, w.g_new.size()));
    }
  }

  // The pairs (First, First + 1), (First + 2, First + 3), .. up to the FSAL stage.
  template <int First, SecondOrderSplitSystem System, class Half>
  static void split_pairs(const System& system, double t, double h, double t_next,
                          std::span<const double> x, Work& w, double* const* k, double* g,
                          Half n) {
    static_assert((Method::kFsalStage - First) % 2 == 1, "stages First..FSAL must pair up");
    [&]<int... P>(std::integer_sequence<int, P...>) {
      (split_pair<First + 2 * P>(system, t, h, t_next, x, w, k, g, n), ...);
    }(std::make_integer_sequence<int, (Method::kFsalStage - First + 1) / 2>{});
  }

  // Whether the trial step can fill g at the FSAL point itself.
  template <class System>
  static constexpr bool fuses_events() {
    return RhsWithEventValues<System> || SplitWithEventValues<System>;
  }

  Options options_;
};

}  // namespace coscad
