// The system interface every solver takes (after Boost.Odeint and Drake):
// a type that knows its state size and fills dx/dt = f(t, x). Solvers never
// include model headers; anything with this shape can be integrated.
#pragma once

#include <concepts>
#include <cstddef>
#include <iterator>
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

// A system whose state size is one of a few known at compile time may list
// them, as  static constexpr std::size_t kStateSizes[] = {...};  (or a
// std::array): a solver may then specialise its loops for a state of a
// listed size (the explicit Runge-Kutta methods unroll their stage sums over
// a SecondOrderSplitSystem's n = size / 2; solvers/rk_trial_stages.h), with
// the same operations and so the same results, and take the run-time size
// for any other. Listing no sizes, or not the one of a run, costs only speed.
template <class System>
concept ListsStateSizes = requires {
  { std::size(System::kStateSizes) } -> std::convertible_to<std::size_t>;
  { System::kStateSizes[0] } -> std::convertible_to<std::size_t>;
};

// Work counters every solver reports.
struct SolverStats {
  std::size_t steps = 0;
  std::size_t rhs_evaluations = 0;
};

}  // namespace coscad
