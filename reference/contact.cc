#include "reference/contact.h"

#include <cmath>

namespace coscad {

ContactStiffness::ContactStiffness(const ContactSpec& c)
    : inverse_r1_(1.0 / c.roller_radius_m),
      four_r1_(4.0 * c.roller_radius_m),
      radius_cap_m_(c.radius_cap_m) {
  constexpr double load_N = 1.0;  // unit load of (4.11)
  const double q = load_N / c.length_m;
  b2_per_r_ = 1.13 * 1.13 * q * 2.0 * c.eta_m2_per_N;
  delta_scale_ = 0.638 * q * c.eta_m2_per_N;
}

double ContactStiffness::operator()(double r2) const {
  const double inverse_r = inverse_r1_ + (std::isinf(r2) ? 0.0 : 1.0 / r2);
  // A concave profile tighter than the roller (R2 in (-R1, 0)) cannot carry
  // the roller at all; R stays positive for every admissible profile.
  const double r = 1.0 / inverse_r;
  // b^2 = 1.13^2 (P/l) 2 eta R (4.8); the two logarithms of (4.9) are taken
  // as one, ln(2 R1/b) + ln(2 R2'/b) = ln(4 R1 R2' / b^2): one log, no sqrt.
  const double b2 = b2_per_r_ * std::abs(r);
  const double r2_log = (r2 > 0.0 && r2 < radius_cap_m_) ? r2 : radius_cap_m_;
  const double delta = delta_scale_ * (2.0 / 3.0 + std::log(four_r1_ * r2_log / b2));
  return 1.0 / delta;
}

double contact_stiffness(const ContactSpec& c, double r2) { return ContactStiffness(c)(r2); }

double preload(double kf, double kh, double kvs, double krs, double delta_rs) {
  const double keq = 1.0 / (1.0 / kf + 1.0 / kh + 1.0 / kvs);
  return keq * krs * delta_rs / (keq + krs);
}

}  // namespace coscad
