// The text of the explicit Runge-Kutta integrators' refusals and failures
// (RK45, DOP853: solvers/explicit_rk_driver.h; RK4: solvers/rk4_integrator.h):
// numbers in their shortest round-trip form, states truncated for big
// systems, and one function per message, so every integrator words a failure
// the same way. `who` is the integrator ("Rk45Integrator") or the function
// that refuses or fails.
//   bad_setting:          std::invalid_argument, a setting or argument and its rule;
//   non_finite_derivative: std::runtime_error, a stage derivative that is NaN or inf;
//   non_finite_state:     std::runtime_error, a trial step's state that is;
//   too_many_steps, step_underflow: std::runtime_error, the adaptive step loop's limits.
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>

namespace coscad::integrator_detail {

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

inline bool all_finite(std::span<const double> v) {
  return std::all_of(v.begin(), v.end(), [](double vi) { return std::isfinite(vi); });
}

[[noreturn]] inline void bad_setting(const char* who, const std::string& name,
                                     const std::string& rule, double value) {
  throw std::invalid_argument(std::string(who) + ": " + name + " must be " + rule + ", got " +
                              format_value(value));
}

// Throws for the first non-finite f[i], if any: `where` says which
// evaluation ("at the initial state"), t its time, h the step, x_good the
// last good state.
inline void check_derivative(const char* who, std::span<const double> f, const char* where,
                             double t, double h, std::span<const double> x_good) {
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (std::isfinite(f[i])) continue;
    throw std::runtime_error(std::string(who) + ": non-finite derivative dx/dt[" +
                             std::to_string(i) + "] = " + format_value(f[i]) + " " + where +
                             " at t = " + format_value(t) + " (h = " + format_value(h) +
                             "); last good values x = " + format_state(x_good));
  }
}

// Throws for the first non-finite component of xs, a state of the trial step
// from t (size x.size(); x the step's start, the last good state), if any.
inline void check_state(const char* who, const double* xs, double t, double h,
                        std::span<const double> x) {
  for (std::size_t q = 0; q < x.size(); ++q) {
    if (std::isfinite(xs[q])) continue;
    throw std::runtime_error(std::string(who) + ": non-finite state x[" + std::to_string(q) +
                             "] = " + format_value(xs[q]) + " in the step from t = " +
                             format_value(t) + " (h = " + format_value(h) +
                             "); last good values at t = " + format_value(t) +
                             ": x = " + format_state(x));
  }
}

[[noreturn]] inline void too_many_steps(const char* who, std::size_t max_steps, double t, double h,
                                        std::span<const double> x) {
  throw std::runtime_error(std::string(who) + ": more than max_steps = " +
                           std::to_string(max_steps) + " step attempts, at t = " +
                           format_value(t) + " (h = " + format_value(h) +
                           "); last good values x = " + format_state(x));
}

[[noreturn]] inline void step_underflow(const char* who, double t, double h, double h_min,
                                        std::span<const double> x) {
  throw std::runtime_error(std::string(who) + ": step size underflow at t = " + format_value(t) +
                           ": step h = " + format_value(h) + " below the minimum " +
                           format_value(h_min) + "; last good values x = " + format_state(x));
}

}  // namespace coscad::integrator_detail
