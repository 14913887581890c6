// The stages of an explicit Runge-Kutta trial step, for any tableau (RK45,
// DOP853; the driver is solvers/explicit_rk_driver.h): the buffers of an
// integration (ExplicitRkWork), each stage's state and derivative, the
// checks that a stage is finite, and the paired stages of a
// SecondOrderSplitSystem, with the state size fixed at compile time where
// the system lists its sizes (solvers/ode_system.h, ListsStateSizes).
//
// A method (CRTP, through the driver; it befriends ExplicitRkStages)
// provides kName, Tableau (c, coefficient(row, j)), Sums =
// RkStageSums<Tableau> and kFsalStage, the index of f(t_next, x_new).
#pragma once

#include <array>
#include <cstddef>
#include <cstring>
#include <iterator>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "solvers/ode_system.h"
#include "solvers/rk_events.h"
#include "solvers/rk_messages.h"
#include "solvers/rk_stage_sums.h"

namespace coscad {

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

template <class Method, int Stages>
class ExplicitRkStages {
 public:
  using Work = ExplicitRkWork<Stages>;

 protected:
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
    integrator_detail::check_derivative(Method::kName, derivative, where.c_str(),
                                        stage_time<I>(t, h, t_next), h, x);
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
    if constexpr (I >= Method::kFsalStage) integrator_detail::check_state(Method::kName, xs, t, h, x);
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

  // f(n) with n = size / 2 (a SecondOrderSplitSystem's degrees of freedom)
  // as a Fixed size when size is one of the sizes System lists (the
  // cam-follower model: 14 and 8), the loops unrolled, and at run time
  // otherwise: the same operations; the unrolled ones 3 % faster on the
  // basic case (measured A/B, warm, RK45).
  template <class System, class F>
  static decltype(auto) with_half_size(const System&, std::size_t size, F&& f) {
    if constexpr (ListsStateSizes<System>) {
      return with_listed_half_size<System, 0>(size, f);
    } else {
      return f(size / 2);
    }
  }
  template <class System, std::size_t I, class F>
  static decltype(auto) with_listed_half_size(std::size_t size, F& f) {
    if constexpr (I < std::size(System::kStateSizes)) {
      constexpr std::size_t listed = System::kStateSizes[I];
      static_assert(listed % 2 == 0, "a SecondOrderSplitSystem's state sizes are even");
      if (size == listed) return f(Fixed<listed / 2>{});
      return with_listed_half_size<System, I + 1>(size, f);
    } else {
      return f(size / 2);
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
    // Stage I's state, whole, in one pass over both halves (the same
    // operations on each component as two passes, one pair fewer where the
    // half is odd); its velocities are its position derivatives.
    const bool finite_i =
        Sums::template combine<I, true>(xi, x.data(), h, size, k, std::make_index_sequence<I>{});
    if (!finite_i) stage_state_failure<I>(xi, k, t, h, t_next, x);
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
    const bool finite = Sums::template combine<J, true>(xj + n, x.data() + n, h, n, kv.data(),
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

  // Stage I alone of a SecondOrderSplitSystem (a stage after the FSAL one:
  // DOP853's last dense-output stage), with the arithmetic and checks of
  // stage() and so the same results. n = x.size() / 2.
  template <int I, SecondOrderSplitSystem System, class Half>
  static void split_stage(const System& system, double t, double h, double t_next,
                          std::span<const double> x, Work& w, double* const* k, Half n) {
    static_assert(I > Method::kFsalStage, "split_stage is for stages after the FSAL one");
    using Sums = typename Method::Sums;
    double* const xi = w.xs.data();
    const bool finite =
        Sums::template combine<I, true>(xi, x.data(), h, twice(n), k, std::make_index_sequence<I>{});
    if (!finite) stage_state_failure<I>(xi, k, t, h, t_next, x);
    copy_half(k[I], xi + n, n);
    const double ti = stage_time<I>(t, h, t_next);
    const typename System::PositionTerms terms = system.position_terms(ti, xi);
    system.accelerations(ti, xi, xi + n, terms, k[I] + n);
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
};

}  // namespace coscad
