#include "reference/contact.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace coscad {

ContactStiffness::ContactStiffness(const ContactSpec& c)
    : r1_(c.roller_radius_m),
      inverse_r1_(1.0 / c.roller_radius_m),
      four_r1_(4.0 * c.roller_radius_m),
      radius_cap_m_(c.radius_cap_m) {
  constexpr double load_N = 1.0;  // unit load of (4.11)
  const double q = load_N / c.length_m;
  b2_per_r_ = 1.13 * 1.13 * q * 2.0 * c.eta_m2_per_N;
  delta_scale_ = 0.638 * q * c.eta_m2_per_N;
  four_per_b2_per_r_ = 4.0 / b2_per_r_;
}

double contact_stiffness(const ContactSpec& c, double r2) { return ContactStiffness(c)(r2); }

double hertz_contact_stress_Pa(const ContactSpec& c, double force_N, double r2) {
  if (!(force_N > 0.0)) return 0.0;
  const double inverse_r = 1.0 / c.roller_radius_m + (std::isinf(r2) ? 0.0 : 1.0 / r2);
  if (!(inverse_r > 0.0)) return std::numeric_limits<double>::infinity();
  return std::sqrt(force_N * inverse_r / (2.0 * c.eta_m2_per_N * std::numbers::pi * c.length_m));
}

double preload(double kf, double kh, double kvs, double krs, double delta_rs) {
  const double keq = 1.0 / (1.0 / kf + 1.0 / kh + 1.0 / kvs);
  return keq * krs * delta_rs / (keq + krs);
}

}  // namespace coscad
