// Cycloidal motion: s = u - sin(2 pi u) / (2 pi); Cv = 2, Ca = 2 pi
// (Table 6.1a: 1.57). Acceleration is zero at both ends; jerk is finite.
#include <cmath>
#include <numbers>

#include "reference/motion/laws.h"

namespace coscad::motion {
namespace {

class Cycloidal final : public MotionLaw {
 public:
  std::string_view name() const override { return "cycloidal"; }
  MotionValues at(double u) const override {
    constexpr double two_pi = 2.0 * std::numbers::pi;
    const double s = std::sin(two_pi * u);
    const double c = std::cos(two_pi * u);
    constexpr double inverse_two_pi = 1.0 / two_pi;  // a product: the lift waits on it in every stage
    return {u - s * inverse_two_pi, 1.0 - c, two_pi * s, two_pi * two_pi * c};
  }
};

}  // namespace

MotionLawPtr cycloidal() { return std::make_shared<Cycloidal>(); }

}  // namespace coscad::motion
