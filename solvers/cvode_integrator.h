// SUNDIALS CVODE (6.x) behind the system interface of solvers/: variable-
// order, variable-step BDF (orders 1-5, for stiff problems) or Adams-Moulton
// (orders 1-12), Newton iteration with a dense direct linear solver and a
// difference-quotient Jacobian (CVODE's default, SUNLinSol_Dense), root
// finding for events, output on a caller-given grid via CVodeGetDky.
// Reference: A. C. Hindmarsh et al., "SUNDIALS: Suite of nonlinear and
// differential/algebraic equation solvers", ACM TOMS 31 (2005); the CVODE
// user guide, v6.4 (call sequence as in examples/cvode/serial, the
// discontinuity handling of cvDisc_dns.c).
//
// Event semantics (CVODE rootfinding). With m event functions g_k(t, x):
// after each internal step (t_n-1, t_n], CVODE looks for sign changes of
// every g_k and locates the earliest by its modified secant (Illinois)
// method to within 100 ulp of t; a g_k that is exactly zero at a step end
// without changing sign is not reported; a g_k zero at the (re)start time is
// ignored until it moves away from zero. On a root the grid times up to it
// are reported from the interpolant, on_event(t*, x, k, direction) is called
// for each k found (direction +1 rising, -1 falling), the callback may
// change x, and the integration restarts at t* with CVodeReInit (order 1,
// fresh history), so a discontinuous right-hand side is never stepped across.
// on_event may return EventAction::kStop to end the run at t*. With
// event_rearm_delay_s > 0 a fired g_k reads as its new sign for that long
// (then a reversal is located at the end of the hold).
//
// Jacobian. A system that offers mode_at(t, x) and rhs_in_mode(t, x, mode,
// dx) (the branches of its switches, as reference/cam_follower_system.h
// has them) gets a dense difference-quotient Jacobian evaluated with the
// mode frozen at the base state: column j = (f_m(y + inc_j e_j) - f(y)) /
// inc_j with m = mode_at(t, y), the increments of CVODE's own
// cvLsDenseDQJac (inc_j = max(sqrt(eps) |y_j|, min_inc / ewt_j), min_inc =
// 1000 |h| eps n ||f(y)||_wrms), so no perturbation crosses a switch of the
// right-hand side; where the model is smooth it is CVODE's Jacobian to the
// bit. Other systems, or frozen_mode_jacobian = false, get CVODE's own.
//
// Every SUNDIALS return code is checked: a failure throws std::runtime_error
// with the time, the flag name and message, and the last good state. All
// SUNDIALS resources are owned RAII-style (cvode_integrator.cc).
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

#include "solvers/cvode_method.h"
#include "solvers/ode_system.h"
#include "solvers/tolerance_limits.h"

namespace coscad {


struct CvodeOptions {
  // The rtol and atol CvodeIntegrator's constructor accepts
  // (solvers/tolerance_limits.h): finite and > 0. CVODE itself may still
  // fail at run time on a tolerance near the rounding ("too much accuracy
  // requested"): a failure of the run, not a refusal of the setting.
  static constexpr ToleranceLimits kLimits{
      .min_rtol = std::numeric_limits<double>::denorm_min(),
      .max_rtol = std::numeric_limits<double>::max(),
      .min_atol = std::numeric_limits<double>::denorm_min(),
      .max_atol = std::numeric_limits<double>::max()};
  CvodeMethod method = CvodeMethod::bdf;
  double rtol = 1e-6;  // > 0
  double atol = 1e-9;  // > 0 (scalar, every component)
  double max_step = std::numeric_limits<double>::infinity();  // > 0
  long max_steps = 10'000'000;  // internal steps before a failure
  // After event k fires at t*, g_k is held at its new sign until
  // t* + event_rearm_delay_s. A Coulomb-friction reversal at (nearly) zero
  // velocity can chatter (a Zeno sequence of reversals ~1e-9 s apart, each
  // forcing a restart); holding g_k lets CVODE step through it. 0: no hold.
  double event_rearm_delay_s = 0.0;
  // The mode-frozen difference-quotient Jacobian where the system offers
  // its modes (see above); false: CVODE's own difference quotient.
  bool frozen_mode_jacobian = true;
};

// The dense forward difference quotient of CVODE's cvLsDenseDQJac: column j
// of `jacobian` (column-major, n x n) is (f(y + inc_j e_j) - fy) / inc_j with
// inc_j = max(sqrt(eps) |y_j|, min_inc / ewt_j), where min_inc = 1000 |h| eps n
// ||fy||_wrms(ewt) (1 when fy = 0). Returns the number of f calls (n, or
// fewer if f returned nonzero, whose value it then gives as `failure`).
using RhsFunction = std::function<int(double, std::span<const double>, std::span<double>)>;
std::size_t difference_quotient_jacobian(const RhsFunction& f, double t, std::span<const double> y,
                                         std::span<const double> fy, std::span<const double> ewt, double h,
                                         std::span<double> jacobian, int* failure = nullptr);

// A system whose right-hand side can be evaluated with its switches held.
template <class S>
concept ModeFrozenSystem = requires(const S& s, double t, std::span<const double> x, std::span<double> dx) {
  s.rhs_in_mode(t, x, s.mode_at(t, x), dx);
};

struct CvodeStats : SolverStats {
  // steps: internal steps; rhs_evaluations: f calls including those of the
  // difference Jacobian.
  std::size_t events_located = 0;
  std::size_t restarts = 0;              // CVodeReInit calls after events
  std::size_t jacobian_evaluations = 0;
  bool frozen_mode_jacobian = false;     // the mode-frozen Jacobian was used
  std::size_t nonlinear_iterations = 0;
  std::size_t error_test_failures = 0;
  bool stopped_by_event = false;
};

// The type-erased problem the .cc hands to CVODE.
struct CvodeProblem {
  std::size_t size = 0;
  std::function<void(double, std::span<const double>, std::span<double>)> rhs;
  std::size_t event_count = 0;
  std::function<void(double, std::span<const double>, std::span<double>)> events;
  std::function<void(double, std::span<const double>)> observer;
  // Returns true to stop.
  std::function<bool(double, std::span<double>, std::size_t, int)> on_event;
  // Optional (both or neither): freeze(t, y) holds the mode at y,
  // rhs_frozen(t, y, dy) evaluates the right-hand side in the held mode.
  std::function<void(double, std::span<const double>)> freeze;
  std::function<void(double, std::span<const double>, std::span<double>)> rhs_frozen;
};

class CvodeIntegrator {
 public:
  explicit CvodeIntegrator(CvodeOptions options = {});

  const CvodeOptions& options() const { return options_; }

  // Integrates x from t0 to t_end (x holds the final state on return),
  // calling observer(t, x) at each of the strictly increasing output times
  // in [t0, t_end]. `events` has count() and values(t, x, g); on_event is
  // called as on_event(t, std::span<double> x, k, direction) and returns
  // void or EventAction.
  template <OdeSystem System, class Observer, class Events, class OnEvent>
  CvodeStats integrate(const System& system, std::vector<double>& x, double t0, double t_end,
                       std::span<const double> output_times, Observer&& observer, const Events& events,
                       OnEvent&& on_event) const {
    CvodeProblem p;
    p.size = system.size();
    p.rhs = [&system](double t, std::span<const double> y, std::span<double> dy) { system.rhs(t, y, dy); };
    p.event_count = events.count();
    p.events = [&events](double t, std::span<const double> y, std::span<double> g) { events.values(t, y, g); };
    p.observer = [&observer](double t, std::span<const double> y) { observer(t, y); };
    p.on_event = [&on_event](double t, std::span<double> y, std::size_t k, int direction) {
      using R = std::invoke_result_t<OnEvent&, double, std::span<double>, std::size_t, int>;
      if constexpr (std::is_void_v<R>) {
        on_event(t, y, k, direction);
        return false;
      } else {
        return static_cast<int>(on_event(t, y, k, direction)) != 0;  // EventAction::kStop
      }
    };
    if constexpr (ModeFrozenSystem<System>) {
      using Mode = std::remove_cvref_t<decltype(system.mode_at(t0, std::span<const double>(x)))>;
      auto mode = std::make_shared<Mode>();
      p.freeze = [&system, mode](double t, std::span<const double> y) { *mode = system.mode_at(t, y); };
      p.rhs_frozen = [&system, mode](double t, std::span<const double> y, std::span<double> dy) {
        system.rhs_in_mode(t, y, *mode, dy);
      };
    }
    return run(p, x, t0, t_end, output_times);
  }

 private:
  CvodeStats run(const CvodeProblem& p, std::vector<double>& x, double t0, double t_end,
                 std::span<const double> output_times) const;
  CvodeOptions options_;
};

}  // namespace coscad
