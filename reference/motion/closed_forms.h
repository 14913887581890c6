// Closed forms of the single-piece motion laws (cycloidal, simple harmonic,
// polynomial), inline. The law classes' at() evaluate them, and so does the
// cam program (CamProgram::at) in place of the virtual call, on the model's
// innermost path: the two give the same values to the bit.
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>

#include "reference/motion/motion_law.h"

namespace coscad::motion {

// s = u - sin(2 pi u) / (2 pi).
inline MotionValues cycloidal_values(double u) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const double s = std::sin(two_pi * u);
  const double c = std::cos(two_pi * u);
  constexpr double inverse_two_pi = 1.0 / two_pi;  // a product: the lift waits on it in every stage
  return {u - s * inverse_two_pi, 1.0 - c, two_pi * s, two_pi * two_pi * c};
}

// s = (1 - cos(pi u)) / 2.
inline MotionValues simple_harmonic_values(double u) {
  constexpr double pi = std::numbers::pi;
  const double c = std::cos(pi * u);
  const double s = std::sin(pi * u);
  return {0.5 * (1.0 - c), 0.5 * pi * s, 0.5 * pi * pi * c, -0.5 * pi * pi * pi * s};
}

// s = sum_k c_k u^k.
inline MotionValues polynomial_values(std::span<const double> c, double u) {
  // Simultaneous Horner scheme: p1, p2, p3 accumulate s', s''/2!, s'''/3!.
  double p0 = 0.0, p1 = 0.0, p2 = 0.0, p3 = 0.0;
  for (std::size_t k = c.size(); k-- > 0;) {
    p3 = p3 * u + p2;
    p2 = p2 * u + p1;
    p1 = p1 * u + p0;
    p0 = p0 * u + c[k];
  }
  return {p0, p1, 2.0 * p2, 6.0 * p3};
}

// The law's values at u: its closed form (form = law.closed_form()) inline
// when it has one, else the virtual at(). The same values either way.
inline MotionValues law_values(const ClosedForm& form, const MotionLaw& law, double u) {
  switch (form.kind) {
    case ClosedForm::Kind::kCycloidal: return cycloidal_values(u);
    case ClosedForm::Kind::kSimpleHarmonic: return simple_harmonic_values(u);
    case ClosedForm::Kind::kPolynomial: return polynomial_values(form.coefficients, u);
    case ClosedForm::Kind::kNone: break;
  }
  return law.at(u);
}

}  // namespace coscad::motion
