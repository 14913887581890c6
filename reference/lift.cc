#include "reference/lift.h"

#include <cmath>
#include <numbers>

namespace coscad {

double wrap_angle_general(double theta) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (theta >= 0.0 && theta < kTwoPi) return theta;
  // floor is far cheaper than fmod; the reduction is exact to rounding of
  // the product (1e-16 rad for the few cycles simulated).
  double w = theta - kTwoPi * std::floor(theta / kTwoPi);
  if (w < 0.0) w += kTwoPi;
  if (w >= kTwoPi) w -= kTwoPi;  // fmod of a value just below a multiple
  return w;
}

}  // namespace coscad
