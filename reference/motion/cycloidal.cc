// Cycloidal motion: s = u - sin(2 pi u) / (2 pi); Cv = 2, Ca = 2 pi
// (Table 6.1a: 1.57). Acceleration is zero at both ends; jerk is finite.
#include "reference/motion/closed_forms.h"
#include "reference/motion/laws.h"

namespace coscad::motion {
namespace {

class Cycloidal final : public MotionLaw {
 public:
  std::string_view name() const override { return "cycloidal"; }
  MotionValues at(double u) const override { return cycloidal_values(u); }
  ClosedForm closed_form() const override { return {ClosedForm::Kind::kCycloidal, {}}; }
};

}  // namespace

MotionLawPtr cycloidal() { return std::make_shared<Cycloidal>(); }

}  // namespace coscad::motion
