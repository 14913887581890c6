// Normalised cam motion laws on the unit interval (thesis chapter 6,
// Table 6.1a; closed forms as in Chen, "Mechanics and Design of Cam
// Mechanisms", and Rothbart, "Cam Design Handbook"; docs/model.md section 5,
// with the modified sine and trapezoidal constants).
//
// A law maps the fraction of the segment u in [0, 1] to the fraction of the
// lift s(u), with s(0) = 0 and s(1) = 1, and gives the first three
// derivatives with respect to u. The cam program scales them by the lift h
// and the segment angle beta: ds/dtheta = h s'(u) / beta, and so on.
//
// Adding a law: one new file that defines its factory, plus one line in
// registry.cc; the generic tests in tests/test_motion_laws.cc then cover it.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace coscad {

// s and its derivatives d/du, d2/du2, d3/du3 at one u.
struct MotionValues {
  double s = 0.0;
  double v = 0.0;
  double a = 0.0;
  double j = 0.0;
};

// A law that is one of the closed forms of closed_forms.h: which one, and
// for a polynomial its coefficients (owned by the law).
struct ClosedForm {
  enum class Kind { kNone, kCycloidal, kSimpleHarmonic, kPolynomial };
  Kind kind = Kind::kNone;
  std::span<const double> coefficients;  // kPolynomial: c_k of s(u) = sum c_k u^k
};

class MotionLaw {
 public:
  virtual ~MotionLaw() = default;
  virtual std::string_view name() const = 0;
  // u is clamped to [0, 1] by the caller (the cam program).
  virtual MotionValues at(double u) const = 0;
  // kNone, or the closed form at() evaluates (to the bit): the cam program
  // then evaluates it inline, without the virtual call.
  virtual ClosedForm closed_form() const { return {}; }
  // Interior u in (0, 1) where the acceleration steps (parabolic: 1/2).
  virtual std::vector<double> acceleration_steps() const { return {}; }
};

using MotionLawPtr = std::shared_ptr<const MotionLaw>;

// The seven named laws of the thesis and "user_polynomial". For the latter,
// `coefficients` are c_k of s(u) = sum_k c_k u^k (k = 0, 1, ...); they must
// satisfy s(0) = 0 and s(1) = 1. Unknown names throw InputError.
MotionLawPtr make_motion_law(std::string_view name, std::span<const double> coefficients = {});

// Names accepted by make_motion_law, in the thesis's table order
// ("user_polynomial" last).
std::span<const std::string_view> motion_law_names();

// The seven thesis laws only, in table order.
std::span<const std::string_view> thesis_motion_names();

}  // namespace coscad
