// The lift the follower sees as a function of cam angle: the ideal program
// (cam_program.h) or, with manufacturing error, a spline of the discrete
// machined lift. The dynamics (cam_follower_system.h) only need this view.
#pragma once

#include <numbers>
#include <vector>

namespace coscad {

// Lift and its derivatives with respect to cam angle: s [m], ds [m/rad],
// d2s [m/rad^2], d3s [m/rad^3].
struct LiftValues {
  double s = 0.0;
  double ds = 0.0;
  double d2s = 0.0;
  double d3s = 0.0;
};

class LiftProfile {
 public:
  virtual ~LiftProfile() = default;
  // theta in radians, any value; the profile is 2 pi periodic.
  virtual LiftValues at(double theta_rad) const = 0;
  // Cam angles in [0, 2 pi), ascending, where d2s/dtheta2 jumps (the
  // right-hand side of the dynamics is discontinuous there); none for a
  // C2 profile.
  virtual std::vector<double> acceleration_discontinuities() const { return {}; }
};

// theta reduced to [0, 2 pi).
double wrap_angle_general(double theta_rad);  // any theta; wrap_angle's general case
inline double wrap_angle(double theta_rad) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  if (theta_rad >= 0.0 && theta_rad < two_pi) return theta_rad;  // the first turn: no work
  // Later turns (up to 1e6): the general case's k = floor(theta / 2 pi) read
  // off a product with 1/(2 pi) and a truncation, when theta is not within
  // 1e-6 of a turn of a multiple of 2 pi (the two quotients differ by less
  // than 1e-9 there, so both floors are k); theta - 2 pi k is then the
  // general case's result to the bit, without its division and floor.
  constexpr double kFastTurns = 1e6;
  constexpr double kMargin = 1e-6;
  if (theta_rad > 0.0 && theta_rad < kFastTurns * two_pi) {
    const double q = theta_rad * (1.0 / two_pi);  // >= 1 here
    // floor(q) as the nearest integer to q - 1/2 (exact for q >= 1), rounded
    // by adding and taking off 2^52: three additions, no conversions. A q
    // that is an integer (a tie) fails the margin test below either way.
    constexpr double kRound = 4503599627370496.0;  // 2^52
    const double k = ((q - 0.5) + kRound) - kRound;
    const double f = q - k;
    if (f > kMargin && f < 1.0 - kMargin) return theta_rad - two_pi * k;
  }
  return wrap_angle_general(theta_rad);
}

}  // namespace coscad
