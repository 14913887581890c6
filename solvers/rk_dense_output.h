// The dense output shared by the explicit Runge-Kutta methods' continuous
// extensions (Dopri5DenseOutput in solvers/rk45_integrator.h,
// Dop853DenseOutput in solvers/dop853_integrator.h).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "solvers/rk_messages.h"

namespace coscad {

// What a method's dense output keeps of an accepted step [t0, t1]: Terms
// coefficient vectors r_[m] (r_[0] = x(t0)), the end state x1, and the
// parts every extension shares: evaluate() with its range check and exact
// end, and the Hermite part of Shampine's (DOPRI5) and Hairer's (DOP853)
// extensions. Derived (CRTP) provides kName and value(i, s, 1 - s), its
// polynomial in s = (t - t0) / (t1 - t0) for component i.
template <class Derived, int Terms>
class RkDenseOutput {
 public:
  double t_begin() const { return t0_; }
  double t_end() const { return t1_; }
  std::size_t size() const { return x1_.size(); }
  std::span<const double> state_begin() const { return r_[0]; }
  std::span<const double> state_end() const { return x1_; }

  // u(t) for t in [t_begin, t_end]; exactly the step's states at both ends.
  void evaluate(double t, std::span<double> out) const {
    if (!(t >= t0_ && t <= t1_)) {
      throw std::out_of_range(std::string(Derived::kName) + ": t = " +
                              integrator_detail::format_value(t) + " outside the step [" +
                              integrator_detail::format_value(t0_) + ", " +
                              integrator_detail::format_value(t1_) + "]");
    }
    if (t == t1_) {
      std::copy(x1_.begin(), x1_.end(), out.begin());
      return;
    }
    const double s = (t - t0_) / (t1_ - t0_);
    const double s1 = 1.0 - s;
    const Derived& self = static_cast<const Derived&>(*this);
    for (std::size_t i = 0; i < x1_.size(); ++i) out[i] = self.value(i, s, s1);
  }

 protected:
  explicit RkDenseOutput(std::size_t n) : x1_(n) {
    for (auto& r : r_) r.resize(n);
  }

  // Component i: r0 = x0, r1 = x1 - x0, r2 = h f0 - r1, r3 = r1 - h f1 - r2,
  // and the end state x1.
  void set_hermite(std::size_t i, double h, double x0, double x1, double f0, double f1) {
    const double diff = x1 - x0;
    const double bspl = h * f0 - diff;
    r_[0][i] = x0;
    r_[1][i] = diff;
    r_[2][i] = bspl;
    r_[3][i] = diff - h * f1 - bspl;
    x1_[i] = x1;
  }

  double t0_ = 0.0;
  double t1_ = 0.0;
  std::array<std::vector<double>, Terms> r_;
  std::vector<double> x1_;
};

}  // namespace coscad
