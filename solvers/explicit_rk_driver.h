// The step loop of the adaptive explicit Runge-Kutta integrators (RK45,
// solvers/rk45_integrator.h; DOP853, solvers/dop853_integrator.h):
// ExplicitRkDriver, with error control (solvers/rk_controller.h), output at
// the grid times from the dense output (solvers/rk_dense_output.h), and event
// location and firing (solvers/rk_events.h). A method supplies its tableau,
// its trial step (built from solvers/rk_trial_stages.h) and its dense output;
// the semantics of everything here are stated in solvers/rk45_integrator.h's
// header comment, and hold for every method built on it.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "solvers/ode_system.h"
#include "solvers/output_grid.h"
#include "solvers/rk_controller.h"
#include "solvers/rk_dense_output.h"
#include "solvers/rk_events.h"
#include "solvers/rk_messages.h"
#include "solvers/rk_stage_sums.h"
#include "solvers/rk_trial_stages.h"

namespace coscad {

namespace integrator_detail {

struct IgnoreStep {
  template <class Step>
  void operator()(const Step&) const {}
};

}  // namespace integrator_detail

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

// The driver. Method (derived from it, CRTP; it befriends the driver and
// ExplicitRkStages) provides:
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
class ExplicitRkDriver : public ExplicitRkController<Options>,
                         public ExplicitRkStages<Method, Stages> {
 public:
  using Stats = ExplicitRkStats;
  using Work = ExplicitRkWork<Stages>;

  explicit ExplicitRkDriver(Options options)
      : ExplicitRkController<Options>(Method::kName, options) {}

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
    using integrator_detail::eval_events;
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
    if (!fixed && h == 0.0) {
      h = this->template hairer_initial_step<Method::kInitialStepOrder>(Method::kName, system, t, x,
                                                                        t_end, w, stats);
    }
    const double expo = method.controller_exponent();
    typename Controller::StepHistory history;
    double segment_t = t;  // fixed-step mode: steps are segment_t + k fixed_step
    std::size_t segment_k = 0;
    typename Method::Dense dense(n);

    while (t < t_end) {
      if (stats.steps + stats.rejected_steps >= o.max_steps) {
        integrator_detail::too_many_steps(Method::kName, o.max_steps, t, h, x);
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
          integrator_detail::step_underflow(Method::kName, t, h, h_min, x);
        }
        t_next = (t + (1.0 + kLastStepStretch) * h >= t_end) ? t_end : t + h;
        if constexpr (aligns_with_output()) {
          // An output time in the last part of the step: end the step there
          // and report the step's end state, without the dense output.
          if (next_out < output_times.size()) {
            const double t_out = output_times[next_out];
            if (t_out < t_next && t_out > t + (1.0 - align_fraction()) * (t_next - t)) t_next = t_out;
          }
        }
      }
      const double h_step = t_next - t;
      double* const g_fused = fused_events ? w.g_new.data() : nullptr;
      const double err2 = method.attempt(system, t, h_step, t_next, x, w, g_fused);  // err^2
      stats.rhs_evaluations += Method::kStagesPerStep;

      double h_new = h_step;
      if (!fixed && !this->judge_step(err2, expo, h_step, history, h_new)) {
        ++stats.rejected_steps;
        h = h_new;  // the retry's
        continue;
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
        const double tol = integrator_detail::event_time_tolerance(o.event_time_rtol, t, t_next);
        double t_star = t_next;
        std::size_t k_star = m;
        std::vector<double>& located = w.t_located;
        for (std::size_t j = 0; j < m; ++j) {
          located[j] = kNotTriggered;
          if (sign_ref[j] == 0 || w.g_new[j] * sign_ref[j] >= 0.0) continue;
          ensure_dense();
          located[j] = integrator_detail::locate_event(events, j, sign_ref[j], dense, w.g_old[j],
                                                       w.g_new[j], tol, w.xs, w.g_tmp, stats);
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
            stop = integrator_detail::call_on_event(on_event, t, std::span<double>(x), j,
                                                    direction[j]) ||
                   stop;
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
        // An output time at the step's end only needs the end state (the
        // dense output returns it bit for bit there).
        if (next_out < output_times.size() && output_times[next_out] < t_next) ensure_dense();
        if (!dense_ready && next_out < output_times.size() && output_times[next_out] == t_next) {
          observer(t_next, std::span<const double>(w.x_new));
          ++next_out;
        }
        report(observer, output_times, next_out, t_next, dense, w.x_out);
        t = t_next;
        std::copy(w.x_new.begin(), w.x_new.end(), x.begin());
        std::swap(w.k[0], w.k[Method::kFsalStage]);  // FSAL
        for (std::size_t j = 0; j < m; ++j) {
          if (w.g_new[j] != 0.0) sign_ref[j] = integrator_detail::sign_of(w.g_new[j]);
        }
        std::swap(w.g_old, w.g_new);
      }
      if (!fixed) h = h_new;
    }
    stats.t_final = t;
    return stats;
  }

 protected:
  using Controller = ExplicitRkController<Options>;
  using Controller::error_mean_square;
  using Controller::error_scale;
  using Controller::options_;

  static constexpr double kEps = std::numeric_limits<double>::epsilon();
  static constexpr double kLastStepStretch = 0.01;  // DOPRI5, DOP853: land on t_end if within 1 %
  static constexpr double kUnderflowUlps = 16.0;    // a step below this many ulps of t is lost
  static constexpr double kNotTriggered = std::numeric_limits<double>::infinity();

  [[noreturn]] static void bad_setting(const std::string& name, const std::string& rule,
                                       double value) {
    integrator_detail::bad_setting(Method::kName, name, rule, value);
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
      if ((ti >= t0 && ti <= t_end) && (i == 0 || ti > previous)) {
        previous = ti;
        continue;  // the message's name only for a bad time (a grid has 1e4 of them)
      }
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
    integrator_detail::check_derivative(Method::kName, f, where, t, h, x_good);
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

  // Whether the method ends a step at an output time in its last
  // Method::kAlignFraction (DOP853, whose dense output costs 3 stages) rather
  // than only where its controller puts it (RK45).
  static constexpr bool aligns_with_output() {
    if constexpr (requires { Method::kAlignFraction; }) {
      return Method::kAlignFraction > 0.0;
    } else {
      return false;
    }
  }
  static constexpr double align_fraction() {
    if constexpr (requires { Method::kAlignFraction; }) {
      return Method::kAlignFraction;
    } else {
      return 0.0;
    }
  }

  // Whether the trial step can fill g at the FSAL point itself.
  template <class System>
  static constexpr bool fuses_events() {
    return RhsWithEventValues<System> || SplitWithEventValues<System>;
  }
};

}  // namespace coscad
