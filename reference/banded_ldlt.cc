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

// The loops of the header's equations, one instance per order. lower and d
// as in EnvelopeLdlt; row i's L(i,k) is li[k] with li = lower + origin[i].
template <SumOrder kOrder>
void factor_in(const EnvelopeProfile& pf, const std::size_t* origin, double* lower, double* d) {
  const std::size_t n = pf.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t fi = pf.first(i);
    double* li = lower + origin[i];
    for (std::size_t j = fi; j < i; ++j) {
      const double* lj = lower + origin[j];
      double sum = li[j];
      for (std::size_t k = std::max(fi, pf.first(j)); k < j; ++k) {
        if constexpr (kOrder == SumOrder::outward_grouped) {
          sum -= lj[k] * d[k] * li[k];
        } else {
          sum -= li[k] * d[k] * lj[k];
        }
      }
      li[j] = sum / d[j];
    }
    double di = d[i];
    if constexpr (kOrder == SumOrder::inward) {
      for (std::size_t k = fi; k < i; ++k) di -= li[k] * li[k] * d[k];
    } else {
      for (std::size_t k = i; k-- > fi;) di -= li[k] * li[k] * d[k];
    }
    d[i] = di;
  }
}

template <SumOrder kOrder>
void forward_in(const EnvelopeProfile& pf, const std::size_t* origin, std::size_t widest,
                const double* lower, double* z) {
  const std::size_t n = pf.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t fi = pf.first(i);
    const double* li = lower + origin[i];
    if constexpr (kOrder == SumOrder::inward) {
      for (std::size_t j = fi; j < i; ++j) z[i] -= li[j] * z[j];
    } else if constexpr (kOrder == SumOrder::outward) {
      for (std::size_t j = i; j-- > fi;) z[i] -= li[j] * z[j];
    } else {
      const std::size_t terms = i - fi;
      double sum = terms > 0 ? li[i - 1] * z[i - 1] : 0.0;
      for (std::size_t j = i - 1; terms > 1 && j-- > fi;) sum += li[j] * z[j];
      for (std::size_t m = std::max<std::size_t>(terms, 1); m < widest; ++m) sum += 0.0;  // not a no-op for -0.0
      z[i] -= sum;
    }
  }
}

}  // namespace

void EnvelopeLdlt::factor() {
  const std::size_t* origin = profile_->origin_.data();
  switch (order_) {
    case SumOrder::inward:
      factor_in<SumOrder::inward>(*profile_, origin, lower_.data(), diagonal_.data());
      break;
    case SumOrder::outward:
      factor_in<SumOrder::outward>(*profile_, origin, lower_.data(), diagonal_.data());
      break;
    case SumOrder::outward_grouped:
      factor_in<SumOrder::outward_grouped>(*profile_, origin, lower_.data(), diagonal_.data());
      break;
  }
}

bool EnvelopeLdlt::positive_definite() const {
  return std::all_of(diagonal_.begin(), diagonal_.end(), [](double d) { return std::isfinite(d) && d > 0.0; });
}

void EnvelopeLdlt::forward(std::span<double> z) const {
  const std::size_t* origin = profile_->origin_.data();
  const std::size_t widest = profile_->widest_;
  switch (order_) {
    case SumOrder::inward:
      forward_in<SumOrder::inward>(*profile_, origin, widest, lower_.data(), z.data());
      break;
    case SumOrder::outward:
      forward_in<SumOrder::outward>(*profile_, origin, widest, lower_.data(), z.data());
      break;
    case SumOrder::outward_grouped:
      forward_in<SumOrder::outward_grouped>(*profile_, origin, widest, lower_.data(), z.data());
      break;
  }
}

void EnvelopeLdlt::divide(std::span<double> z) const {
  for (std::size_t i = 0; i < diagonal_.size(); ++i) z[i] /= diagonal_[i];
}

void EnvelopeLdlt::back(std::span<double> z) const {
  const EnvelopeProfile& pf = *profile_;
  const std::size_t n = pf.size();
  if (order_ == SumOrder::inward) {
    // Columns of L^T: row i of L, once z_i is final, updates the z_j it holds.
    for (std::size_t i = n; i-- > 0;) {
      const double* li = lower_.data() + pf.origin_[i];
      for (std::size_t j = pf.first_[i]; j < i; ++j) z[j] -= li[j] * z[i];
    }
  } else {
    // Rows of L^T: z_j gathers L(i,j) z_i over the rows below, nearest first.
    for (std::size_t j = n; j-- > 0;) {
      double zj = z[j];
      for (std::size_t t = pf.below_start_[j]; t < pf.below_start_[j + 1]; ++t) {
        zj -= lower_[pf.below_at_[t]] * z[pf.below_row_[t]];
      }
      z[j] = zj;
    }
  }
}

void EnvelopeLdlt::solve(std::span<double> z) const {
  forward(z);
  divide(z);
  back(z);
}

double EnvelopeLdlt::inverse_form(std::span<double> w) const {
  forward(w);
  double g = 0.0;
  for (std::size_t i = 0; i < diagonal_.size(); ++i) g += w[i] * w[i] / diagonal_[i];
  return g;
}

}  // namespace coscad
