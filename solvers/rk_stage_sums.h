// The stage sums of an explicit Runge-Kutta tableau (RK45, DOP853):
// x + h sum_j a_ij k_j and the error and dense-output rows, two components
// at a time, with the rounding of the scalar sums (one fused multiply-add a
// term where the target has FMA: cmake/instruction_set.cmake), so the
// results do not depend on how a state size splits into pairs or whether it
// is known at compile time.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>
#include <utility>

#ifdef __FMA__
#include <immintrin.h>
#endif

namespace coscad {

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

  // out[r][q] = h sum_j coefficient(Rows[r], j) k_j[q] for every row r at
  // once (no base): each row's sum with the operations and order of
  // combine(), so the same bits, but each k_j[q] is loaded once for all the
  // rows (the four dense-output rows of DOP853 read the same twelve k_j).
  template <int... Rows, class Count, std::size_t... J>
  static void combine_many(std::integer_sequence<int, Rows...>, double* const* out, double h,
                           Count n, const double* const* k, std::index_sequence<J...>) {
    many_rows<std::integer_sequence<int, Rows...>, Count, J...>(out, h, n, k[J]...);
  }
  template <class RowSeq, class Count, std::size_t... J>
  static void many_rows(double* const* __restrict out, double h, Count n, StageDerivative<J>... kj) {
    constexpr std::size_t kRows = RowSeq::size();
    auto rows = []<int... Rows>(std::integer_sequence<int, Rows...>) {
      return std::array<int, kRows>{Rows...};
    };
    static constexpr std::array<int, kRows> row = rows(RowSeq{});
    const Pair hh = {h, h};
    std::size_t q = 0;
    for (; q + 2 <= n; q += 2) {
      Pair sum[kRows] = {};
      auto add_j = [&]<std::size_t Jj>(Pair kjq) {
        [&]<std::size_t... R>(std::index_sequence<R...>) {
          (add_term<row[R], Jj>(sum[R], kjq), ...);
        }(std::make_index_sequence<kRows>{});
      };
      (add_j.template operator()<J>(load_pair(kj + q)), ...);
      for (std::size_t r = 0; r < kRows; ++r) {
        const Pair v = hh * sum[r];
        std::memcpy(out[r] + q, &v, sizeof v);
      }
    }
    for (; q < n; ++q) {
      double sum[kRows] = {};
      auto add_j = [&]<std::size_t Jj>(double kjq) {
        [&]<std::size_t... R>(std::index_sequence<R...>) {
          (add_term<row[R], Jj>(sum[R], kjq), ...);
        }(std::make_index_sequence<kRows>{});
      };
      (add_j.template operator()<J>(kj[q]), ...);
      for (std::size_t r = 0; r < kRows; ++r) out[r][q] = h * sum[r];
    }
  }
};

}  // namespace coscad
