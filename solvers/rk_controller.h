// The error control of the adaptive explicit Runge-Kutta integrators (RK45,
// DOP853; the driver is solvers/explicit_rk_driver.h): their options and the
// options' checks, the error norm, the step-size controller and Hairer's
// starting step.
//
// The controller (Hairer, Norsett & Wanner II.4; the codes DOPRI5 and
// DOP853): a step is accepted when err <= 1, and then
//   h_new = h clamp(safety err^-expo errold^beta, min_factor, max_factor),
// after a rejection h_new = h clamp(safety err^-expo, min_factor, 1), with
// the method's expo (DOPRI5: 1/5 - 0.75 beta; DOP853: 1/8 - 0.2 beta).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "solvers/ode_system.h"
#include "solvers/rk_messages.h"
#include "solvers/tolerance_limits.h"

namespace coscad {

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
  // The rtol and atol the integrator accepts (solvers/tolerance_limits.h):
  // rtol in [100 eps, largest double], atol in [0, largest double].
  static constexpr ToleranceLimits kLimits{
      .min_rtol = 100.0 * std::numeric_limits<double>::epsilon(),
      .max_rtol = std::numeric_limits<double>::max(),
      .min_atol = 0.0,
      .max_atol = std::numeric_limits<double>::max()};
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

namespace integrator_detail {

// v / sk, with sk = 0 (atol = 0 on a zero component) meaning "no error allowed".
inline double scaled(double v, double sk) {
  if (sk > 0.0) return v / sk;
  return v == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
}

}  // namespace integrator_detail

// The options of an integration and what is computed from them alone: the
// error norm, the controller's verdict on a trial step, the starting step.
// The driver derives from it; `who` names the integrator in messages.
template <class Options>
class ExplicitRkController {
 public:
  ExplicitRkController(const char* who, Options options) : options_(options) {
    validate_options(who);
  }

  const Options& options() const { return options_; }

 protected:
  static constexpr double kMinErrOld = 1e-4;  // DOPRI5's floor for the previous error

  // What the controller remembers between trial steps.
  struct StepHistory {
    double err_old = kMinErrOld;  // err of the last accepted step, at least kMinErrOld
    bool last_rejected = false;
  };

  void validate_options(const char* who) const {
    const Options& o = options_;
    auto bad_setting = [who](const std::string& name, const std::string& rule, double value) {
      integrator_detail::bad_setting(who, name, rule, value);
    };
    const double rtol_min = Options::kLimits.min_rtol;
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

  // The verdict on a trial step of size h_step with err^2 = err2, for the
  // controller exponent expo (see the header comment): returns whether it is
  // accepted, and sets h_next to the next step size to try (after a
  // rejection, the retry's).
  bool judge_step(double err2, double expo, double h_step, StepHistory& history,
                  double& h_next) const {
    const Options& o = options_;
    // err^-expo from err^2 itself: no square root or division before
    // the power on the path every later stage waits on.
    const double inverse_fac_err = std::pow(err2, -0.5 * expo);
    if (!(err2 <= 1.0)) {  // err <= 1
      h_next = h_step * std::clamp(o.safety * inverse_fac_err, o.min_factor, 1.0);
      history.last_rejected = true;
      return false;
    }
    const double err = std::sqrt(err2);
    // err_old^0 = 1 exactly: no power for an I controller (beta = 0, DOP853's default).
    const double lund = o.beta == 0.0 ? 1.0 : std::pow(history.err_old, o.beta);
    const double factor = o.safety * inverse_fac_err * lund;
    h_next = h_step * std::clamp(factor, o.min_factor, o.max_factor);
    if (history.last_rejected) h_next = std::min(h_next, h_step);
    history.err_old = std::max(err, kMinErrOld);
    history.last_rejected = false;
    return true;
  }

  // Hairer, Norsett & Wanner II.4, "starting step size" (one rhs probe),
  // with Order = Hairer's IORD, f0 = w.k[0] = f(t0, x); w.xs and w.k[1] are
  // scratch.
  template <int Order, OdeSystem System, class Work, class Stats>
  double hairer_initial_step(const char* who, const System& system, double t0,
                             std::span<const double> x, double t_end, Work& w,
                             Stats& stats) const {
    constexpr double kSmallNorm = 1e-5;        // Hairer: norms below this give no scale
    constexpr double kFallbackStep = 1e-6;     // Hairer's h0 without a scale
    constexpr double kFirstGuess = 0.01;       // h0 = 0.01 |x| / |f|
    constexpr double kMaxGrowth = 100.0;       // h <= 100 h0
    constexpr double kFlatDerivative = 1e-15;  // Hairer: |f|, |f'| this small give no scale
    constexpr double kFlatShrink = 1e-3;       // ... and then h1 = max(1e-6, 1e-3 h0)
    // 1/IORD: DOPRI5 5 (p + 1, p = 4 the estimator's order), DOP853 8.
    constexpr double kExponent = 1.0 / Order;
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
    integrator_detail::check_derivative(who, f1, "at the initial step probe", t0 + h0, h0, x);
    const double d2 = rms([&](std::size_t i) { return f1[i] - f0[i]; }) / h0;
    const double d_max = std::max(d1, d2);
    const double h1 = (d_max <= kFlatDerivative) ? std::max(kFallbackStep, h0 * kFlatShrink)
                                                 : std::pow(kFirstGuess / d_max, kExponent);
    double h = std::min(kMaxGrowth * h0, h1);
    if (!(h > 0.0) || !std::isfinite(h)) h = h0;
    return h;
  }

  Options options_;
};

}  // namespace coscad
