// Corners in lift tables: steps of the acceleration S'' that a smooth fit
// cannot carry (docs/lift-tables.md, "Corners"; docs/model.md section 5.4).
//
// A C1 curve with a step J in S'' at x_b is a C2 curve plus J phi(x), phi a
// fixed function with a unit step of phi'' at x_b and no other corner. The
// fit of such a table (lift_table.cc) estimates J from the rows on either
// side (estimate_step), fits the table minus J phi with the smoothing spline
// (C2), and adds J phi back: the result is continuous in lift and slope at
// x_b, steps by J in acceleration there, and has no overshoot beside it.
//
// Finding a step: the third difference of four consecutive rows is h^3 S'''
// on a smooth curve, and the three differences that straddle a step J sum
// to J h^2 (find_steps); the rounding q changes one difference by at most
// 4 q (the weights 1, 3, 3, 1 times q/2). A step is found where that sum
// stands well above both.
#pragma once

#include <span>
#include <vector>

#include "reference/lift.h"

namespace coscad {

// phi of a step at x_b (radians throughout), with phi, phi' (and phi'' off
// x_b) continuous and the curve's own end conditions kept:
//  periodic (period P): phi''(x) = 1/2 - w/P, w = (x - x_b) mod P in [0, P)
//    (the periodic Bernoulli polynomial of degree 3, scaled: mean zero, so
//    phi and phi' close over the period);
//  rest to rest on [x_0, x_n]: phi''(x) = H(x - x_b) - r(u), u = (x - x_0)/L,
//    L = x_n - x_0, r a cubic with r(0) = 0, r(1) = 1 and the two moments
//    that make phi = phi' = 0 at x_n (phi is at rest at both ends; x_b may
//    be an end: the step is then the end's own, against the dwell).
class StepFunction {
 public:
  static StepFunction periodic(double at_rad, double period_rad);
  static StepFunction at_rest(double at_rad, double start_rad, double end_rad);
  LiftValues at(double x) const;  // phi, phi', phi'', phi''' (phi''' without the delta)
  double where() const { return at_; }

 private:
  StepFunction() = default;
  double at_ = 0.0, period_ = 0.0, start_ = 0.0, end_ = 0.0, length_ = 0.0;
  double a_ = 0.0, b_ = 0.0, c_ = 0.0;  // r(u) = a u + b u^2 + c u^3
};

// J = S''(x_b+) - S''(x_b-) by least squares on the rows beside x_b: one
// cubic on each side, joined with equal value and slope at x_b, on up to
// kStepRows rows each side (fewer where another break or the end is nearer).
// sd: the standard deviation of J from the rows' dy (uniform rounding).
// side = 0: two-sided; +1: only the rows at and after x_b (the step from a
// dwell at rest before it: J = S''(x_b+)); -1: only those at and before
// (J = -S''(x_b-)). Returns ok = false with fewer than 4 rows on a used side.
struct StepEstimate {
  bool ok = false;
  double step = 0.0;  // J (m/rad^2)
  double sd = 0.0;
  double residual = 0.0;  // sum of squared residuals of the local fit (m^2)
};
constexpr int kStepRows = 8;
// x: the fit's knots (radians, increasing); period > 0: x wraps with it.
// lo, hi: the rows may be taken only strictly between lo and hi (radians,
// unwrapped about at_rad; the neighbouring breaks), the rows at at_rad aside.
StepEstimate estimate_step(std::span<const double> x, std::span<const double> y, double dy, double period,
                           double at_rad, int side, double lo, double hi);

// The angle in [at_rad - half_width, at_rad + half_width] where the two-sided
// local fit of estimate_step leaves the least residual (golden-section
// search): a found step's angle refined from its spike's centroid.
double refine_step_angle(std::span<const double> x, std::span<const double> y, double period, double at_rad,
                         double half_width, double lo, double hi);

// A spike of the third differences: where and how large, against the
// rounding's bound and the smooth curve's own third differences.
struct StepCandidate {
  double at_rad = 0.0;   // the centroid of the spike (the step's angle)
  double sum_m = 0.0;    // the spike's excess over the local third differences, ~ J h^2
  double rounding_bound_m = 0.0;  // the largest excess the rounding alone can make
  double smooth_m = 0.0;          // the local third differences' size (h^3 S''')
};
// Local maxima of the spike sum, largest first not guaranteed (by angle),
// every one whose excess exceeds the rounding's bound; q the rounding (m).
std::vector<StepCandidate> find_steps(std::span<const double> x, std::span<const double> y, double q,
                                      double period);

// A found step is honoured when its excess is at least this many times the
// rounding's bound and the local third differences (docs/lift-tables.md).
constexpr double kFoundOverRounding = 4.0;
constexpr double kFoundOverSmooth = 30.0;

}  // namespace coscad
