#include "reference/banded_ldlt.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace coscad {

EnvelopeProfile::EnvelopeProfile(std::vector<std::size_t> first) : first_(std::move(first)) {
  const std::size_t n = first_.size();
  origin_.resize(n);
  below_start_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (first_[i] > i) {
      throw std::invalid_argument("envelope row " + std::to_string(i) + " starts at column " +
                                  std::to_string(first_[i]) + ", right of its diagonal");
    }
    // Row i's entries follow the earlier rows' (stored_ >= i >= first(i)).
    origin_[i] = stored_ - first_[i];
    stored_ += i - first_[i];
    widest_ = std::max(widest_, i - first_[i]);
    for (std::size_t j = first_[i]; j < i; ++j) ++below_start_[j + 1];
  }
  band_ = widest_;
  for (std::size_t i = 0; i < n; ++i) {
    if (first_[i] != (i > widest_ ? i - widest_ : 0)) band_ = 0;
  }
  if (band_ > 0) return;  // back substitution finds a band's columns without lists
  for (std::size_t j = 0; j < n; ++j) below_start_[j + 1] += below_start_[j];
  below_row_.resize(stored_);
  below_at_.resize(stored_);
  std::vector<std::size_t> next(below_start_.begin(), below_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = first_[i]; j < i; ++j) {
      below_row_[next[j]] = i;
      below_at_[next[j]++] = origin_[i] + j;
    }
  }
}

EnvelopeProfile EnvelopeProfile::band(std::size_t n, std::size_t half_width) {
  std::vector<std::size_t> first(n);
  for (std::size_t i = 0; i < n; ++i) first[i] = i > half_width ? i - half_width : 0;
  return EnvelopeProfile(std::move(first));
}

EnvelopeLdlt::EnvelopeLdlt(const EnvelopeProfile& profile, SumOrder order)
    : profile_(&profile), order_(order), lower_(profile.stored_, 0.0), diagonal_(profile.size(), 0.0) {}

namespace {

// The loops of the header's equations, one instance per order and row shape.
// Row i's L(i,k) is li[k], li = lower + origin[i]; d holds the pivots. A row
// kernel with kWidth > 0 serves the rows i >= max(kWidth, 2 kWidth - 2) of a
// band of that half-width, whose loops then have fixed trip counts and
// unroll; kWidth = 0 serves any row. Both perform the same operations in the
// same order.
struct Rows {
  const EnvelopeProfile& pf;
  const std::size_t* origin;
  template <std::size_t kWidth>
  std::size_t first(std::size_t i) const {
    if constexpr (kWidth > 0) {
      return i - kWidth;
    } else {
      return pf.first(i);
    }
  }
  // origin[i]; in a band of half-width kWidth, for rows i >= kWidth - 1, it
  // is (kWidth - 1) i - kWidth (kWidth - 1) / 2 (modulo 2^64, as size_t
  // wraps), which the compiler can step along a loop.
  template <std::size_t kWidth>
  std::size_t origin_of(std::size_t i) const {
    if constexpr (kWidth > 0) {
      return (kWidth - 1) * i - kWidth * (kWidth - 1) / 2;
    } else {
      return origin[i];
    }
  }
};

// f(0), f(1), ..., f(kCount - 1) in turn, as straight-line code; each
// argument a std::integral_constant, so usable as a template argument.
template <std::size_t kCount, class F>
inline void unrolled(F f) {
  [&]<std::size_t... kA>(std::index_sequence<kA...>) {
    (f(std::integral_constant<std::size_t, kA>{}), ...);
  }(std::make_index_sequence<kCount>{});
}

// One term of L(i,j)'s sum.
template <SumOrder kOrder>
inline double factor_term(const double* li, const double* lj, const double* d, std::size_t k) {
  if constexpr (kOrder == SumOrder::outward_grouped) {
    return lj[k] * d[k] * li[k];
  } else {
    return li[k] * d[k] * lj[k];
  }
}

// L(i,j): M(i,j) less its terms k = k0..j-1 (upwards), divided by d_j.
template <SumOrder kOrder>
inline void factor_entry(double* li, const double* lj, const double* d, std::size_t k0, std::size_t j) {
  double sum = li[j];
  for (std::size_t k = k0; k < j; ++k) sum -= factor_term<kOrder>(li, lj, d, k);
  li[j] = sum / d[j];
}

// The same for j - k0 = kTerms known at compile time.
template <SumOrder kOrder, std::size_t kTerms>
inline void factor_entry(double* li, const double* lj, const double* d, std::size_t k0) {
  const std::size_t j = k0 + kTerms;
  double sum = li[j];
  unrolled<kTerms>([&](auto t) { sum -= factor_term<kOrder>(li, lj, d, k0 + t); });
  li[j] = sum / d[j];
}

template <SumOrder kOrder, std::size_t kWidth>
void factor_row(const Rows& rows, double* lower, double* d, std::size_t i) {
  const std::size_t fi = rows.first<kWidth>(i);
  const std::size_t length = kWidth > 0 ? kWidth : i - fi;
  double* li = lower + rows.origin_of<kWidth>(i);
  if constexpr (kWidth > 0) {
    // In a band, row j starts at or before row i: the sums start at fi. Row
    // j = fi + a is read only for a >= 1, and the caller keeps j >= kWidth - 1.
    unrolled<kWidth>([&](auto a) {
      const double* lj = a > 0 ? lower + rows.origin_of<kWidth>(fi + a) : nullptr;
      factor_entry<kOrder, a>(li, lj, d, fi);
    });
  } else {
    for (std::size_t j = fi; j < i; ++j) {
      factor_entry<kOrder>(li, lower + rows.origin[j], d, std::max(fi, rows.pf.first(j)), j);
    }
  }
  double di = d[i];
  if constexpr (kOrder == SumOrder::inward) {
    for (std::size_t a = 0; a < length; ++a) di -= li[fi + a] * li[fi + a] * d[fi + a];
  } else if constexpr (kWidth > 0) {
    unrolled<kWidth>([&](auto a) { di -= li[i - 1 - a] * li[i - 1 - a] * d[i - 1 - a]; });
  } else {
    for (std::size_t a = length; a-- > 0;) di -= li[fi + a] * li[fi + a] * d[fi + a];
  }
  d[i] = di;
}

template <SumOrder kOrder, std::size_t kWidth>
void forward_row(const Rows& rows, std::size_t widest, const double* lower, double* z, std::size_t i) {
  const std::size_t fi = rows.first<kWidth>(i);
  const std::size_t length = kWidth > 0 ? kWidth : i - fi;
  const double* li = lower + rows.origin_of<kWidth>(i);
  if constexpr (kOrder == SumOrder::inward) {
    for (std::size_t a = 0; a < length; ++a) z[i] -= li[fi + a] * z[fi + a];
  } else if constexpr (kOrder == SumOrder::outward && kWidth > 0) {
    unrolled<kWidth>([&](auto a) { z[i] -= li[i - 1 - a] * z[i - 1 - a]; });
  } else if constexpr (kOrder == SumOrder::outward) {
    for (std::size_t a = length; a-- > 0;) z[i] -= li[fi + a] * z[fi + a];
  } else if constexpr (kWidth > 0) {
    double sum = li[i - 1] * z[i - 1];
    unrolled<kWidth - 1>([&](auto a) { sum += li[i - 2 - a] * z[i - 2 - a]; });
    z[i] -= sum;  // a band row away from the top has the widest row's terms
  } else {
    double sum = length > 0 ? li[i - 1] * z[i - 1] : 0.0;
    for (std::size_t a = length - 1; length > 1 && a-- > 0;) sum += li[fi + a] * z[fi + a];
    for (std::size_t m = std::max<std::size_t>(length, 1); m < widest; ++m) sum += 0.0;  // not a no-op for -0.0
    z[i] -= sum;
  }
}

// Back substitution by the columns of L^T (SumOrder::inward): row i, once
// z_i is final, updates the z_j it holds.
template <std::size_t kWidth>
void back_by_columns_row(const Rows& rows, const double* lower, double* z, std::size_t i) {
  const std::size_t fi = rows.first<kWidth>(i);
  const std::size_t length = kWidth > 0 ? kWidth : i - fi;
  const double* li = lower + rows.origin[i];
  for (std::size_t a = 0; a < length; ++a) z[fi + a] -= li[fi + a] * z[i];
}

// The row kernels over all rows: a band's top rows and any other profile's
// rows by the general kernel, the band's others by the fixed-width one.
template <std::size_t kWidth, class Row>
void each_row(std::size_t n, Row row) {
  // From row 2 kWidth - 2 on, the rows a fixed-width row reads (i - kWidth + 1
  // and below it) are past kWidth - 1, where Rows::origin_of holds.
  const std::size_t top = kWidth > 0 ? std::min(n, std::max(kWidth, 2 * kWidth - 2)) : n;
  for (std::size_t i = 0; i < top; ++i) row.template operator()<0>(i);
  for (std::size_t i = top; i < n; ++i) row.template operator()<kWidth>(i);
}

template <SumOrder kOrder, std::size_t kWidth>
void factor_in(const Rows& rows, double* lower, double* d) {
  each_row<kWidth>(rows.pf.size(), [&]<std::size_t kW>(std::size_t i) { factor_row<kOrder, kW>(rows, lower, d, i); });
}

template <SumOrder kOrder, std::size_t kWidth>
void forward_in(const Rows& rows, std::size_t widest, const double* lower, double* z) {
  each_row<kWidth>(rows.pf.size(),
                   [&]<std::size_t kW>(std::size_t i) { forward_row<kOrder, kW>(rows, widest, lower, z, i); });
}

// Calls f.template operator()<kOrder, kWidth>() for the order and the band
// half-width (0: not a band of width 2 or 3, the two the fits use).
template <class F>
void dispatch(SumOrder order, std::size_t band, F f) {
  const auto by_width = [&]<SumOrder kOrder>() {
    switch (band) {
      case 2: f.template operator()<kOrder, 2>(); break;
      case 3: f.template operator()<kOrder, 3>(); break;
      default: f.template operator()<kOrder, 0>(); break;
    }
  };
  switch (order) {
    case SumOrder::inward: by_width.template operator()<SumOrder::inward>(); break;
    case SumOrder::outward: by_width.template operator()<SumOrder::outward>(); break;
    case SumOrder::outward_grouped: by_width.template operator()<SumOrder::outward_grouped>(); break;
  }
}

}  // namespace

void EnvelopeLdlt::factor() {
  const Rows rows{*profile_, profile_->origin_.data()};
  dispatch(order_, profile_->band_, [&]<SumOrder kOrder, std::size_t kWidth>() {
    factor_in<kOrder, kWidth>(rows, lower_.data(), diagonal_.data());
  });
}

bool EnvelopeLdlt::positive_definite() const {
  return std::all_of(diagonal_.begin(), diagonal_.end(), [](double d) { return std::isfinite(d) && d > 0.0; });
}

void EnvelopeLdlt::forward(std::span<double> z) const {
  const Rows rows{*profile_, profile_->origin_.data()};
  dispatch(order_, profile_->band_, [&]<SumOrder kOrder, std::size_t kWidth>() {
    forward_in<kOrder, kWidth>(rows, profile_->widest_, lower_.data(), z.data());
  });
}

void EnvelopeLdlt::divide(std::span<double> z) const {
  for (std::size_t i = 0; i < diagonal_.size(); ++i) z[i] /= diagonal_[i];
}

void EnvelopeLdlt::back(std::span<double> z) const { back_after(z, false); }

// Back substitution; with divide_first, the diagonal solve too, for the
// orders whose back substitution goes by rows: z_j / d_j is then formed just
// before z_j's terms are subtracted, the same operations as divide() first.
void EnvelopeLdlt::back_after(std::span<double> z, bool divide_first) const {
  const EnvelopeProfile& pf = *profile_;
  const std::size_t n = pf.size();
  const Rows rows{pf, pf.origin_.data()};
  const double* lower = lower_.data();
  const double* d = diagonal_.data();
  if (order_ == SumOrder::inward) {
    if (divide_first) divide(z);
    for (std::size_t i = n; i-- > 0;) back_by_columns_row<0>(rows, lower, z.data(), i);
    return;
  }
  // By the rows of L^T: z_j gathers L(i,j) z_i over the rows below, nearest
  // first. In a band of half-width w those are rows j+1..j+w.
  const auto by_rows = [&]<std::size_t kWidth, bool kDivide>() {
    const std::size_t* origin = pf.origin_.data();
    if constexpr (kWidth > 0) {
      // Rows j >= n - kWidth: their columns end at row n - 1. Rows j below:
      // kWidth rows each, read through Rows::origin_of once they are past
      // row kWidth - 1 (j >= kWidth - 2).
      const auto step = [&](std::size_t j, auto rows_below) {
        double zj = z[j];
        if constexpr (kDivide) zj /= d[j];
        rows_below(j, zj);
        z[j] = zj;
      };
      const std::size_t full = n > kWidth ? n - kWidth : 0;  // rows j < full have kWidth below
      for (std::size_t j = n; j-- > full;) {
        step(j, [&](std::size_t c, double& zc) {
          for (std::size_t i = c + 1; i < n; ++i) zc -= lower[origin[i] + c] * z[i];
        });
      }
      const std::size_t linear = std::min(full, kWidth - 2);  // rows j >= linear: by formula
      for (std::size_t j = full; j-- > linear;) {
        step(j, [&](std::size_t c, double& zc) {
          unrolled<kWidth>([&](auto a) { zc -= lower[rows.origin_of<kWidth>(c + 1 + a) + c] * z[c + 1 + a]; });
        });
      }
      for (std::size_t j = linear; j-- > 0;) {
        step(j, [&](std::size_t c, double& zc) {
          unrolled<kWidth>([&](auto a) { zc -= lower[origin[c + 1 + a] + c] * z[c + 1 + a]; });
        });
      }
    } else if (pf.band_ > 0) {  // a band of another width: rows j+1..j+w
      for (std::size_t j = n; j-- > 0;) {
        double zj = z[j];
        if constexpr (kDivide) zj /= d[j];
        for (std::size_t i = j + 1; i < n && i <= j + pf.band_; ++i) zj -= lower[origin[i] + j] * z[i];
        z[j] = zj;
      }
    } else {
      for (std::size_t j = n; j-- > 0;) {
        double zj = z[j];
        if constexpr (kDivide) zj /= d[j];
        for (std::size_t t = pf.below_start_[j]; t < pf.below_start_[j + 1]; ++t) {
          zj -= lower[pf.below_at_[t]] * z[pf.below_row_[t]];
        }
        z[j] = zj;
      }
    }
  };
  const auto with_width = [&]<bool kDivide>() {
    switch (pf.band_) {
      case 2: by_rows.template operator()<2, kDivide>(); break;
      case 3: by_rows.template operator()<3, kDivide>(); break;
      default: by_rows.template operator()<0, kDivide>(); break;
    }
  };
  if (divide_first) {
    with_width.template operator()<true>();
  } else {
    with_width.template operator()<false>();
  }
}

void EnvelopeLdlt::solve(std::span<double> z) const {
  forward(z);
  back_after(z, true);
}

double EnvelopeLdlt::inverse_form(std::span<double> w) const {
  forward(w);
  double g = 0.0;
  for (std::size_t i = 0; i < diagonal_.size(); ++i) g += w[i] * w[i] / diagonal_[i];
  return g;
}

}  // namespace coscad
