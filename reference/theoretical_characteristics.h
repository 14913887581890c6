// Theoretical maxima of a cam program (Table 6.1) and the closed-form
// natural frequencies of section 5.5 (docs/model.md section 13).
#pragma once

#include "reference/cam_follower_system.h"

namespace coscad {

// Table 6.1: maxima over the cycle, sampled every `step_deg` of cam angle
// (the thesis's values look like a 1 degree grid; 0.01 degree is within
// 1e-5 of the continuous maximum for the seven laws).
//   velocity     max |ds| w            [m/s]
//   acceleration max |d2s| w^2         [m/s^2]
//   pressure     max |phi|             [deg]
//   cam torque   max |(F_p + K_rs s) ds|  [N m]: the spring force alone,
//                which reproduces the table's column (docs/model.md R13)
struct TheoreticalMaxima {
  double velocity_m_per_s;
  double acceleration_m_per_s2;
  double pressure_angle_deg;
  double cam_torque_N_m;
};
TheoreticalMaxima theoretical_maxima(const CamFollowerSystem& system, double step_deg = 0.01);

// Section 5.5 closed forms [rad/s]:
//   torsional  sqrt(K_sf / I_c), I_c = cam + I_cs
//   follower   sqrt(K_e / M_f), K_e = K_rs + K_f K_h / (K_f + K_h), K_h on
//              the base circle
//   spring     2 sqrt(K0 / M0), the chain's fundamental (A.12)
struct NaturalFrequencies {
  double torsional_rad_per_s;
  double follower_rad_per_s;
  double spring_rad_per_s;
};
NaturalFrequencies natural_frequencies(const CamFollowerSystem& system);

}  // namespace coscad
