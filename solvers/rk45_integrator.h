// Adaptive Dormand-Prince 5(4) ("DOPRI5") with dense output and event location.
//
// References: J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta
// formulae", J. Comp. Appl. Math. 6 (1980) 19-26; E. Hairer, S. P. Norsett,
// G. Wanner, "Solving Ordinary Differential Equations I", 2nd ed., Springer
// 1993: section II.4 (error control, initial step), II.5 (the DOPRI5 table),
// II.6 (dense output, discontinuities); the controller and the continuous
// extension follow Hairer's code DOPRI5 (Shampine 1986 dense output, CONTD5).
//
// Butcher tableau (7 stages, FSAL: the last stage is f at the new point):
//      0   |
//     1/5  | 1/5
//    3/10  | 3/40        9/40
//     4/5  | 44/45      -56/15       32/9
//     8/9  | 19372/6561 -25360/2187  64448/6561  -212/729
//      1   | 9017/3168  -355/33      46732/5247   49/176   -5103/18656
//      1   | 35/384      0           500/1113     125/192  -2187/6784    11/84
//  --------+-----------------------------------------------------------------------------
//   b (5)  | 35/384      0           500/1113     125/192  -2187/6784    11/84     0
//   b^ (4) | 5179/57600  0           7571/16695   393/640  -92097/339200 187/2100  1/40
//   e=b-b^ | 71/57600    0          -71/16695     71/1920  -17253/339200 22/525   -1/40
//   d      | -12715105075/11282082432, 0, 87487479700/32700410799,
//          | -10690763975/1880347072, 701980252875/199316789632,
//          | -1453857185/822651844, 69997945/29380423          (dense output, CONTD5)
// The 5th-order solution is propagated (local extrapolation); the 4th-order one
// only measures the error. Stability function R(z) = sum_{j<=5} z^j/j! + z^6/600.
//
// Error control (Hairer II.4): with e_i = h sum_j e_j k_j,i,
//   err = sqrt(mean_i (e_i / (atol + rtol max(|x_i|, |xnew_i|)))^2);
// a step is accepted when err <= 1. Step-size controller (DOPRI5, PI form with
// Lund stabilisation beta; beta = 0 gives the classical I controller):
//   h_new = h clamp(safety err^-(1/5 - 0.75 beta) errold^beta, min_factor, max_factor),
// with errold = max(err of the last accepted step, 1e-4); after a rejection the
// factor is clamp(safety err^-(1/5 - 0.75 beta), min_factor, 1) and the next
// accepted step may not grow. The first step comes from Hairer's algorithm
// (II.4, "starting step size", one extra rhs probe) unless initial_step is set.
// The last step is stretched by up to 1 % to land on t_end (as DOPRI5 does).
// Stage sums: each term of x + h sum_j a_ij k_j (and of the error estimate)
// is a product and a sum, fused into one rounding (an FMA) where the target
// has FMA (cmake/instruction_set.cmake), rounded twice elsewhere; the same in
// every component either way.
// Fixed-step mode (fixed_step > 0): every step is t_seg + k fixed_step (t_seg
// is t0 or the last event time), no error control; for order studies.
//
// Hard failures (std::runtime_error, message with t, h and the last good
// state): a proposed step below max(min_step, 16 eps max(|t|, t_end - t0));
// more than max_steps step attempts; any non-finite component of a stage
// derivative or of the new state in a trial step (no retry with a smaller
// step: a NaN from the model is a model error, not a step-size problem).
// Bad settings or arguments: std::invalid_argument naming the setting and the
// value received.
//
// Dense output: Dopri5DenseOutput, valid on [t_begin, t_end] of each accepted
// step, the 4th-order continuous extension
//   u(t_n + theta h) = x_n + theta (r2 + (1-theta) (r3 + theta (r4 + (1-theta) r5))),
//   r2 = x_{n+1} - x_n, r3 = h k1 - r2, r4 = r2 - h k7 - r3, r5 = h sum_j d_j k_j.
// It returns x_n and x_{n+1} bit for bit at the step ends.
//
// Output grid: integrate() takes strictly increasing output times in
// [t0, t_end] (uniform_grid(t0, dt, n) builds t0 + k dt, k = 0..n, exactly) and
// calls observer(t, x) once at each of them, with x from the dense output; steps
// are never shortened for output, so the step sequence does not depend on the
// grid. A grid time equal to t0 reports x0; one equal to t_end the final state;
// one equal to an event time the state before the event callbacks run.
//
// Events (after Drake's witness functions). The caller gives m event functions
// through an EventFunctions object (count() = m, values(t, x, g) fills g[0..m-1])
// and a callback on_event(t, x, k, direction). For each k the integrator keeps
// a reference sign s_k in {-1, 0, +1}:
//   * at t0, s_k = sign(g_k(t0, x0)); a zero at t0 is not an event;
//   * event k occurs in an accepted step (t_n, t_{n+1}] iff s_k != 0 and
//     g_k(t_{n+1}) s_k < 0: a strict sign reversal against the last nonzero
//     value. A value exactly zero at a step end is not a reversal, so a g that
//     touches zero without changing sign (g = (t-1)^2) is never an event, even
//     when a step ends exactly at the touch; a crossing through an exact zero at
//     a step end fires at the following step end, located at that zero;
//   * otherwise, s_k = sign(g_k(t_{n+1})) whenever g_k(t_{n+1}) != 0.
// Location: on u(t) of the step, g_k(t, u(t)) is bracketed by [a, b] with
// g_k(a) of sign s_k (or a = t_n) and g_k(b) of the opposite sign or zero;
// Illinois regula falsi with bisection whenever two iterations fail to halve the
// bracket, until b - a <= max(event_time_rtol (t_{n+1} - t_n), 4 ulp(t)). The
// event time is t*_k = b, the first bracketed time at which the reversal has
// happened: the root of the interpolated g_k lies in [t*_k - tol, t*_k].
// Firing: t* = min_k t*_k (ties to the lowest k). Grid times in (t_n, t*] are
// reported from the dense output; the state becomes x* = u(t*) (Hairer II.6:
// restart from the interpolated point; the rest of the step is discarded). The
// events that fire at t* are the earliest one, every other one located within
// the bracket width of t* (indistinguishable in time), and every j with s_j != 0
// and g_j(t*, x*) s_j < 0; on_event(t*, x, k, direction) is called for them in
// ascending k, direction = +1 if g_k rose through zero, -1 if it fell. x is a
// mutable span: the callback may apply a jump, and may switch any mode the
// system and the event functions read. on_event returns void (continue) or
// EventAction; kStop from any of them ends integrate() at t* with x as left by
// the callbacks (later grid times are not reported). Otherwise the step restarts
// at t*: f(t*, x) is evaluated afresh (the FSAL derivative is discarded, the
// right-hand side may be discontinuous there), the fired functions get s = 0
// (re-armed, silently, at the first later step end where they are nonzero: an
// event fires once, and a mode switch whose new g starts at zero does not fire
// again), the others take sign(g_j(t*, x)) when it is nonzero (a jump made by a
// callback is not an event). The step size continues from the controller.
// Limits: an even number of reversals of g_k inside one step, or a reversal of
// a just-fired g_k back before the end of the first step after its event, is
// not seen; bound the step with max_step where that matters.
//
// Statistics: Rk45Stats. steps counts accepted steps; every step attempt costs
// exactly 6 rhs calls (stages 2..7; stage 1 is the previous stage 7, FSAL), so
//   rhs_evaluations = 6 (steps + rejected_steps) + initial_step_probes + restarts,
// restarts = 1 (at t0) + the number of distinct event times, less one if a
// callback stopped the run (kStop returns before the fresh evaluation).
#pragma once

#include <array>
#include <cstddef>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "solvers/explicit_rk_driver.h"

namespace coscad {

// The DOPRI5 coefficients (see the table above), row i of a for stage i.
struct Dopri5Tableau {
  static constexpr int kStages = 7;
  static constexpr std::array<double, kStages> c = {0.0,       1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0,
                                                    8.0 / 9.0, 1.0,       1.0};
  static constexpr std::array<std::array<double, kStages - 1>, kStages> a = {{
      {},
      {1.0 / 5.0},
      {3.0 / 40.0, 9.0 / 40.0},
      {44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0},
      {19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0},
      {9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0},
      {35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0},
  }};
  static constexpr std::array<double, kStages> b = {
      35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0};
  static constexpr std::array<double, kStages> b_hat = {
      5179.0 / 57600.0, 0.0,       7571.0 / 16695.0, 393.0 / 640.0, -92097.0 / 339200.0,
      187.0 / 2100.0,   1.0 / 40.0};
  static constexpr std::array<double, kStages> e = {
      71.0 / 57600.0,      0.0,          -71.0 / 16695.0, 71.0 / 1920.0,
      -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0};
  static constexpr std::array<double, kStages> d = {
      -12715105075.0 / 11282082432.0,  0.0,
      87487479700.0 / 32700410799.0,   -10690763975.0 / 1880347072.0,
      701980252875.0 / 199316789632.0, -1453857185.0 / 822651844.0,
      69997945.0 / 29380423.0};

  // The weight of k_j in a row: a[row] for row = 1..6, e for kErrorRow.
  static constexpr int kErrorRow = -1;
  static constexpr double coefficient(int row, std::size_t j) {
    return row == kErrorRow ? e[j] : a[static_cast<std::size_t>(row)][j];
  }
};

// The settings (solvers/rk_controller.h), with the controller defaults of
// Hairer's DOPRI5: safety 0.9, step ratio in [0.2, 10], beta 0.04 (PI).
using Rk45Options = ExplicitRkOptions<ControllerDefaults{0.9, 0.2, 10.0, 0.04}>;
using Rk45Stats = ExplicitRkStats;

// The continuous extension of one accepted step (see the header comment).
class Dopri5DenseOutput : public RkDenseOutput<Dopri5DenseOutput, 5> {
 public:
  static constexpr const char* kName = "Dopri5DenseOutput";
  explicit Dopri5DenseOutput(std::size_t n) : RkDenseOutput(n) {}

  // Component i of u(t_0 + theta h), theta1 = 1 - theta.
  double value(std::size_t i, double theta, double theta1) const {
    const auto& [r1, r2, r3, r4, r5] = r_;
    return r1[i] + theta * (r2[i] + theta1 * (r3[i] + theta * (r4[i] + theta1 * r5[i])));
  }

  // Set by the integrator after each accepted step (public for other steppers
  // and tests): k[j] = stage derivative j (k[0] = f(t0, x0), k[6] = f(t1, x1)).
  void assign(double t0, double t1, std::span<const double> x0, std::span<const double> x1,
              const std::array<std::vector<double>, Dopri5Tableau::kStages>& k) {
    using T = Dopri5Tableau;
    t0_ = t0;
    t1_ = t1;
    const double h = t1 - t0;
    for (std::size_t i = 0; i < x1_.size(); ++i) {
      set_hermite(i, h, x0[i], x1[i], k[0][i], k[6][i]);
      r_[4][i] = h * (T::d[0] * k[0][i] + T::d[2] * k[2][i] + T::d[3] * k[3][i] +
                      T::d[4] * k[4][i] + T::d[5] * k[5][i] + T::d[6] * k[6][i]);
    }
  }
};

class Rk45Integrator : public ExplicitRkDriver<Rk45Integrator, Rk45Options, Dopri5Tableau::kStages> {
 public:
  static constexpr int order() { return 5; }

  explicit Rk45Integrator(Rk45Options options = {}) : ExplicitRkDriver(options) {}

 private:
  friend class ExplicitRkDriver<Rk45Integrator, Rk45Options, Dopri5Tableau::kStages>;
  friend class ExplicitRkStages<Rk45Integrator, Dopri5Tableau::kStages>;
  using Dense = Dopri5DenseOutput;
  using Tableau = Dopri5Tableau;
  using Sums = RkStageSums<Dopri5Tableau>;
  static constexpr const char* kName = "Rk45Integrator";
  static constexpr int kStages = Dopri5Tableau::kStages;
  static constexpr int kFsalStage = kStages - 1;
  static constexpr int kStagesPerStep = 6;  // stages 2..7 (stage 1 is FSAL)
  static constexpr int kInitialStepOrder = 5;
  static constexpr int kErrorRow = Dopri5Tableau::kErrorRow;

  double controller_exponent() const { return 0.2 - 0.75 * options_.beta; }

  template <OdeSystem System>
  double attempt(const System& system, double t, double h, double t_next,
                 std::span<const double> x, Work& w, double* g) const {
    if constexpr (SecondOrderSplitSystem<System>) {
      return attempt_step_split(system, t, h, t_next, x, w, g);
    } else {
      return attempt_step(system, t, h, t_next, x, w, g);
    }
  }

  template <OdeSystem System>
  static void build_dense(const System&, Dense& dense, double t, double t_next,
                          std::span<const double> x, const Work& w, Stats&) {
    dense.assign(t, t_next, x, w.x_new, w.k);
  }

  // One trial step: stages 2..7 into w.k[1..6], the 5th-order state into
  // w.x_new (and, with g, the event functions there into g); returns the
  // scaled error norm. Throws on a non-finite value.
  template <OdeSystem System>
  double attempt_step(const System& system, double t, double h, double t_next,
                      std::span<const double> x, Work& w, double* g) const {
    using T = Dopri5Tableau;
    static_assert(T::e[T::kStages - 1] != 0.0, "the check of k_6 relies on it");
    const std::size_t n = x.size();
    const std::array<double*, T::kStages> k = stage_pointers(w);
    stages<1, T::kStages - 1>(system, t, h, t_next, x, w, k.data(), g);
    const bool finite = Sums::combine<kErrorRow, false>(w.xs.data(), nullptr, h, n, k.data(),
                                                        std::make_index_sequence<T::kStages>{});
    if (!finite) check_stage_derivative<T::kStages - 1>(k[T::kStages - 1], n, t, h, t_next, x);
    return error_mean_square(x, w.x_new, w.xs);
  }

  // attempt_step for a SecondOrderSplitSystem: the stages in pairs (1, 2),
  // (3, 4), (5, 6) (ExplicitRkDriver::split_pair), with the same arithmetic
  // and so the same results.
  template <SecondOrderSplitSystem System>
  double attempt_step_split(const System& system, double t, double h, double t_next,
                            std::span<const double> x, Work& w, double* g) const {
    using T = Dopri5Tableau;
    static_assert(T::e[T::kStages - 1] != 0.0, "the check of k_6 relies on it");
    return with_half_size(system, x.size(), [&](auto n) {
      const std::array<double*, T::kStages> k = stage_pointers(w);
      split_pairs<1>(system, t, h, t_next, x, w, k.data(), g, n);
      const bool finite = Sums::combine<kErrorRow, false>(w.xs.data(), nullptr, h, twice(n), k.data(),
                                                          std::make_index_sequence<T::kStages>{});
      if (!finite) check_stage_derivative<T::kStages - 1>(k[T::kStages - 1], x.size(), t, h, t_next, x);
      return error_mean_square(x, w.x_new, w.xs);
    });
  }
};

}  // namespace coscad
