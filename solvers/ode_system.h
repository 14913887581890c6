// The system interface every solver takes (after Boost.Odeint and Drake):
// a type that knows its state size and fills dx/dt = f(t, x). Solvers never
// include model headers; anything with this shape can be integrated.
#pragma once

#include <concepts>
#include <cstddef>
#include <span>

namespace coscad {

template <class System>
concept OdeSystem = requires(const System& s, double t, std::span<const double> x,
                             std::span<double> dxdt) {
  { s.size() } -> std::convertible_to<std::size_t>;
  s.rhs(t, x, dxdt);
};

// A second-order system whose costly part reads the positions alone (after
// the Nystrom form of Hairer, Norsett & Wanner II.14): the state is x = (q, v),
// q = x[0..n) and v = x[n..2n) with n = degrees_of_freedom(), and
//   dq/dt = v,  dv/dt = accelerations(t, q, v, position_terms(t, q)),
// which rhs(t, x, dxdt) must equal to the bit. position_terms() holds the
// expensive work; accelerations() fills a[0..n). A stepper may then evaluate
// the position terms of two stages side by side where the positions of the
// later stage do not depend on the accelerations of the earlier one (an
// explicit Runge-Kutta stage's positions read only earlier stages'
// velocities), with the same arithmetic, so the same results.
template <class System>
concept SecondOrderSplitSystem =
    OdeSystem<System> &&
    requires(const System& s, double t, const double* q, const double* v, double* a,
             const typename System::PositionTerms& terms) {
      { s.degrees_of_freedom() } -> std::convertible_to<std::size_t>;
      { s.position_terms(t, q) } -> std::same_as<typename System::PositionTerms>;
      s.accelerations(t, q, v, terms, a);
    };

// Work counters every solver reports.
struct SolverStats {
  std::size_t steps = 0;
  std::size_t rhs_evaluations = 0;
};

}  // namespace coscad
