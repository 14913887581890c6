// The banded symmetric solver of the smoothing splines (smoothing_spline.h):
// an envelope (skyline) LDL^T factorisation, written for the three fits.
//
// Matrix. M is symmetric positive definite of order n, and row i of its lower
// triangle may be non-zero only from column first(i) to the diagonal:
//
//   M(i,j) = 0  for j < first(i),   first(i) <= i.
//
// That envelope covers the plain band of half-width w (first(i) = max(0, i-w):
// the natural spline's pentadiagonal system, w = 2, and the rest-to-rest
// B-spline system, w = 3) and the cyclic band (the periodic spline: its last
// two rows reach back to columns 0 and 1, the corner entries).
//
// Factor. M = L D L^T, L unit lower triangular, D = diag(d_0, ..., d_{n-1}).
// L keeps M's envelope: the factor fills in only between first(i) and i, so
// storage and work are O(sum of the row lengths), O(n w) for a band. Row by
// row, i = 0..n-1 (the column entries j in increasing order):
//
//   L(i,j) = (M(i,j) - Sum_{k = max(first(i), first(j))}^{j-1} L(i,k) d_k L(j,k)) / d_j,
//                                                         first(i) <= j < i,
//   d_i    =  M(i,i) - Sum_{k = first(i)}^{i-1} L(i,k)^2 d_k.
//
// Solve. M z = r in three steps on z (initially r):
//
//   forward substitution   z_i <- z_i - Sum_{j = first(i)}^{i-1} L(i,j) z_j,   i = 0..n-1   (z <- L^{-1} z)
//   diagonal solve         z_i <- z_i / d_i                                               (z <- D^{-1} z)
//   back substitution      z_j <- z_j - Sum_{i > j, first(i) <= j} L(i,j) z_i,  j = n-1..0  (z <- L^{-T} z)
//
// and w^T M^{-1} w = Sum_i (L^{-1} w)_i^2 / d_i (forward substitution only), the
// term the iteration on the smoothing parameter needs for dF/dp. When the
// back substitution goes by rows (SumOrder::outward*), solve() forms z_j / d_j
// as it reaches z_j rather than in a pass of its own: the same operations.
//
// Order of summation. Floating-point addition is not associative, so the
// order in which each sum above is accumulated is part of the result. The
// three fits were written with their own solvers, in three orders; SumOrder
// names each so that the shared solver returns their results to the bit
// (tests/test_smoothing_spline.cc compares against a copy of the old code).
// In every order the off-diagonal sum of the factor runs k upwards, each
// product is formed left to right as the order states (L(i,k)^2 d_k as
// (L(i,k) L(i,k)) d_k, L(i,j) z_j as written), and each term is subtracted
// on its own unless stated. Band rows of half-width 2 and 3 run kernels with
// fixed loop counts (banded_ldlt.cc), the same operations in the same order.
//
// Written here rather than taken from a library: the solver is part of
// Reinsch's algorithm as the fits implement it, and its arithmetic is pinned
// to theirs.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace coscad {

enum class SumOrder {
  // From the envelope's edge towards the diagonal: the pivot's and the
  // forward substitution's sums run k, j upwards; back substitution sweeps
  // the columns of L^T, so z_j takes its terms from the last row down.
  // Products (L(i,k) d_k) L(j,k). The periodic spline.
  inward,
  // From the diagonal outwards: the pivot's and the forward substitution's
  // sums run k, j downwards from i-1; back substitution sweeps the rows of
  // L^T, z_j taking its terms from row j+1 up. Products (L(i,k) d_k) L(j,k).
  // The rest-to-rest spline.
  outward,
  // As outward, except: the factor's products are (L(j,k) d_k) L(i,k), and
  // forward substitution forms each row's sum first, nearest term first, as
  // if every row had as many terms as the widest (the missing ones +0.0),
  // and subtracts it once: z_i <- z_i - (L(i,i-1) z_{i-1} + L(i,i-2) z_{i-2}
  // + ...). The natural spline.
  outward_grouped,
};

// The envelope of a symmetric matrix: for each row the first column of its
// lower triangle that may be non-zero.
class EnvelopeProfile {
 public:
  EnvelopeProfile() = default;  // of order 0
  // first[i] <= i for every i (else std::invalid_argument).
  explicit EnvelopeProfile(std::vector<std::size_t> first);
  // The band of half-width w: first(i) = max(0, i - w).
  static EnvelopeProfile band(std::size_t n, std::size_t half_width);

  std::size_t size() const { return first_.size(); }
  std::size_t first(std::size_t i) const { return first_[i]; }

 private:
  friend class EnvelopeLdlt;
  std::vector<std::size_t> first_;
  std::vector<std::size_t> origin_;  // L(i,k) at lower[origin_[i] + k], first(i) <= k < i
  // Column j of the strict lower triangle, rows ascending: row below_row_[t]
  // at lower[below_at_[t]], t = below_start_[j]..below_start_[j+1]-1.
  std::vector<std::size_t> below_start_, below_row_, below_at_;
  std::size_t stored_ = 0;           // entries below the diagonal
  std::size_t widest_ = 0;           // most entries below the diagonal in one row
  std::size_t band_ = 0;             // w if the profile is the band of half-width w, else 0
};

// M, then its factor, on a profile the caller keeps alive.
class EnvelopeLdlt {
 public:
  // M = 0 on the profile's envelope.
  EnvelopeLdlt(const EnvelopeProfile& profile, SumOrder order);

  std::size_t size() const { return diagonal_.size(); }
  // M(i,j) of the lower triangle, first(i) <= j <= i: set before factor().
  double& operator()(std::size_t i, std::size_t j) {
    return i == j ? diagonal_[i] : lower_[profile_->origin_[i] + j];
  }

  // M -> L, D in place. Does not check the pivots: see positive_definite().
  void factor();
  // After factor(): every d_i finite and > 0 (M numerically positive definite).
  bool positive_definite() const;
  std::span<const double> pivots() const { return diagonal_; }  // d_i

  // The steps of the solve, after factor(); z has size() entries.
  void forward(std::span<double> z) const;  // z <- L^{-1} z
  void divide(std::span<double> z) const;   // z <- D^{-1} z
  void back(std::span<double> z) const;     // z <- L^{-T} z
  void solve(std::span<double> z) const;    // z <- M^{-1} z: the three in turn
  // w^T M^{-1} w, leaving L^{-1} w in w.
  double inverse_form(std::span<double> w) const;

 private:
  void back_after(std::span<double> z, bool divide_first) const;

  const EnvelopeProfile* profile_;
  SumOrder order_;
  std::vector<double> lower_;     // L below the diagonal (M before factor())
  std::vector<double> diagonal_;  // d (M's diagonal before factor())
};

}  // namespace coscad
