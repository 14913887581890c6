// Cam-roller line contact (thesis 4.4.3, 4.4.4): docs/model.md sections 4.2
// (K_h) and 4.3 (preload), readings R2 and R4.
#pragma once

#include <cmath>

namespace coscad {

struct ContactSpec {
  double roller_radius_m;        // R1 = R_r
  double length_m;               // l, the cam thickness
  double eta_m2_per_N;           // (1 - nu^2)/E of each body
  double radius_cap_m;           // stands for a concave, infinite or larger R2 in the logs
};

// Contact stiffness K_h [N/m] for a cam profile radius of curvature
// `cam_radius_m` (signed, negative where concave, may be infinite), from the
// approach of two cylinders under a unit load P = 1 N (Burr; 4.8, 4.9, 4.11):
//   R = 1/(1/R1 + 1/R2)              (R2 signed; R2 = inf gives R = R1)
//   b = 1.13 sqrt((P/l) 2 eta R)      (4.8)
//   delta = 0.638 (P/l) eta [2/3 + ln(2 R1/b) + ln(2 R2'/b)]   (4.9)
//   K_h = 1/delta                     (4.11)
// where R2' = min(R2, cap) for a convex R2 and R2' = cap otherwise. The
// coefficients 1.13 and 0.638 are the thesis's printed roundings of
// sqrt(4/pi) and 2/pi, kept to reproduce its numbers.
double contact_stiffness(const ContactSpec& spec, double cam_radius_m);

// contact_stiffness for one spec, with the factors that depend on the spec
// alone multiplied out once (in the order the formula evaluates them, so the
// result is the same to the bit).
class ContactStiffness {
 public:
  ContactStiffness() = default;
  explicit ContactStiffness(const ContactSpec& spec);
  double operator()(double cam_radius_m) const;
  // 1/K_h [m/N] for the profile whose pitch curve (the roller centre's path)
  // has curvature radius `pitch_radius_m`, the profile's being that less R1
  // (the roller is R1). Then R = R1 R2 / (R1 + R2) = R1 R2 / rho_p, and for a
  // convex R2 below the cap the log of (4.9) is
  //   ln(4 R1 R2 / b^2) = ln(4 rho_p / (1.13^2 (P/l) 2 eta)):
  // one logarithm and no reciprocals, which the right-hand side needs; any
  // other R2 takes 1/operator()(R2). The same K_h as operator() to rounding.
  double compliance_at_pitch_radius(double pitch_radius_m) const;

 private:
  double r1_ = 0.0;            // R1
  double four_per_b2_per_r_ = 0.0;  // 4 / (1.13^2 (P/l) 2 eta)
  double inverse_r1_ = 0.0;    // 1/R1
  double four_r1_ = 0.0;       // 4 R1
  double b2_per_r_ = 0.0;      // 1.13^2 (P/l) 2 eta
  double delta_scale_ = 0.0;   // 0.638 (P/l) eta
  double radius_cap_m_ = 0.0;
};

// K_h is evaluated in every right-hand side: inline.
inline double ContactStiffness::operator()(double r2) const {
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

inline double ContactStiffness::compliance_at_pitch_radius(double rho_p) const {
  const double r2 = rho_p - r1_;
  if (r2 > 0.0 && r2 < radius_cap_m_) {
    return delta_scale_ * (2.0 / 3.0 + std::log(four_per_b2_per_r_ * rho_p));
  }
  return 1.0 / (*this)(r2);
}

// Hertz line contact of the roller on the cam (docs/model.md section 12.2):
// the largest pressure of the band the normal force F_c presses flat,
//   p_max = sqrt(F_c / (2 eta pi l R)),   1/R = 1/R1 + 1/R2,
// the eta and l of (4.8), R2 = `cam_radius_m` signed (negative where
// concave, infinite on a flat: R = R1) and not capped (the cap stands in for
// R2 only in the logarithms of (4.9)). It is 2 F_c / (pi b l) with the
// half-width b of (4.8) under F_c instead of the unit load, taken with
// sqrt(4/pi) exact (not (4.8)'s printed 1.13). [Pa]; 0 for F_c <= 0 (no
// contact); infinite where 1/R <= 0 (R2 in [-R1, 0): an undercut, no line
// contact, a cam that cannot be cut).
double hertz_contact_stress_Pa(const ContactSpec& spec, double normal_force_N, double cam_radius_m);

// Return-spring preload (4.6, 4.7): K_eq is K_f, K_h and K_vs in series and
// F_p = K_eq K_rs delta_rs / (K_eq + K_rs) [N].
double preload(double follower_stiffness_N_per_m, double contact_stiffness_N_per_m,
               double transverse_stiffness_N_per_m, double spring_stiffness_N_per_m,
               double initial_compression_m);

}  // namespace coscad
