// Simple harmonic motion: s = (1 - cos(pi u)) / 2; Cv = pi/2,
// Ca = pi^2/2 = 4.9348 (Table 6.1a: 1.23). The acceleration steps at both
// ends (infinite jerk at the dwell transitions).
#include "reference/motion/closed_forms.h"
#include "reference/motion/laws.h"

namespace coscad::motion {
namespace {

class SimpleHarmonic final : public MotionLaw {
 public:
  std::string_view name() const override { return "simple_harmonic"; }
  MotionValues at(double u) const override { return simple_harmonic_values(u); }
  ClosedForm closed_form() const override { return {ClosedForm::Kind::kSimpleHarmonic, {}}; }
};

}  // namespace

MotionLawPtr simple_harmonic() { return std::make_shared<SimpleHarmonic>(); }

}  // namespace coscad::motion
