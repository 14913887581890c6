// A system seen only through size(), rhs() and, if it has them, its event
// functions count() and values(): the solvers' generic path, without the
// split of a SecondOrderSplitSystem or the fused event values. Tests compare
// the two paths bit for bit.
#pragma once

#include <cstddef>
#include <span>

namespace coscad::testing {

template <class System>
struct PlainView {
  const System& inner;
  std::size_t size() const { return inner.size(); }
  void rhs(double t, std::span<const double> x, std::span<double> dx) const { inner.rhs(t, x, dx); }
  std::size_t count() const { return inner.count(); }
  void values(double t, std::span<const double> x, std::span<double> g) const {
    inner.values(t, x, g);
  }
};

}  // namespace coscad::testing
