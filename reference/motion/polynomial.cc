// Polynomial motions s(u) = sum_k c_k u^k: the 3-4-5 law
// (10u^3 - 15u^4 + 6u^5; Ca = 5.7735, Cv = 1.875), the 4-5-6-7 law
// (35u^4 - 84u^5 + 70u^6 - 20u^7; Ca = 7.5132, Cv = 2.1875), and a
// user-defined polynomial from the case file.
#include <cmath>
#include <string>
#include <vector>

#include "reference/input_error.h"
#include "reference/motion/closed_forms.h"
#include "reference/motion/laws.h"

namespace coscad::motion {
namespace {

class Polynomial final : public MotionLaw {
 public:
  Polynomial(std::string name, std::vector<double> c) : name_(std::move(name)), c_(std::move(c)) {}
  std::string_view name() const override { return name_; }
  MotionValues at(double u) const override { return polynomial_values(c_, u); }
  ClosedForm closed_form() const override { return {ClosedForm::Kind::kPolynomial, c_}; }

 private:
  std::string name_;
  std::vector<double> c_;
};

}  // namespace

MotionLawPtr polynomial_345() {
  return std::make_shared<Polynomial>("polynomial_345",
                                      std::vector<double>{0, 0, 0, 10, -15, 6});
}

MotionLawPtr polynomial_4567() {
  return std::make_shared<Polynomial>("polynomial_4567",
                                      std::vector<double>{0, 0, 0, 0, 35, -84, 70, -20});
}

MotionLawPtr user_polynomial(std::span<const double> coefficients) {
  const std::string key = "program.polynomial_coefficients";
  if (coefficients.size() < 2) {
    throw_input_error(key, "at least 2 coefficients c0, c1, ... of s(u) = sum c_k u^k (dimensionless)",
                      std::to_string(coefficients.size()) + " coefficients");
  }
  double at_one = 0.0;
  for (std::size_t k = 0; k < coefficients.size(); ++k) {
    if (!std::isfinite(coefficients[k])) {
      throw_input_error(key + "[" + std::to_string(k) + "]", "a finite number (dimensionless)",
                        format_number(coefficients[k]));
    }
    at_one += coefficients[k];
  }
  // Rounding of typed coefficients: allow 1e-9 of the unit lift.
  constexpr double kEndTolerance = 1e-9;
  if (std::abs(coefficients[0]) > kEndTolerance) {
    throw_input_error(key, "s(0) = c0 = 0 (the segment starts at its level)",
                      "c0 = " + format_number(coefficients[0]));
  }
  if (std::abs(at_one - 1.0) > kEndTolerance) {
    throw_input_error(key, "s(1) = sum c_k = 1 (the segment ends one lift away)",
                      "sum c_k = " + format_number(at_one));
  }
  return std::make_shared<Polynomial>("user_polynomial",
                                      std::vector<double>(coefficients.begin(), coefficients.end()));
}

}  // namespace coscad::motion
