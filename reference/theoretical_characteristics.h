// Theoretical maxima of a cam program (Table 6.1), its signed extrema per
// segment (SVAJ), the rigid follower's contact stress and spring margin, and
// the closed-form natural frequencies of section 5.5 (docs/model.md
// sections 12.2, 12.3 and 13).
#pragma once

#include <optional>
#include <vector>

#include "reference/cam_follower_system.h"
#include "reference/cam_geometry.h"  // AtAngle

namespace coscad {

// Table 6.1: maxima over the cycle, sampled every `step_deg` of cam angle
// (the thesis's values look like a 1 degree grid; 0.01 degree is within
// 1e-5 of the continuous maximum for the seven laws).
//   velocity     max |ds| w            [m/s]
//   acceleration max |d2s| w^2         [m/s^2]
//   pressure     max |phi|             [deg]
//   cam torque   max |(F_p + K_rs s) ds|  [N m]: the spring force alone,
//                which reproduces the table's column (docs/model.md R13)
//   jerk         max |d3s| w^3         [m/s^3] (not in the table)
struct TheoreticalMaxima {
  double velocity_m_per_s;
  double acceleration_m_per_s2;
  double pressure_angle_deg;
  double cam_torque_N_m;
  double jerk_m_per_s3;
};
TheoreticalMaxima theoretical_maxima(const CamFollowerSystem& system, double step_deg = 0.01);

// SVAJ per segment of the ideal program (docs/model.md section 13.3): the
// signed largest and smallest lift s, velocity ds w, acceleration d2s w^2
// and jerk d3s w^3 (time derivatives at the nominal speed w), each with the
// cam angle where it is first reached, over the segment's closed interval
// [start, end] sampled every step_deg or less (both ends included, each
// evaluated with the segment's own law: the one-sided values where the
// program steps).
struct SignedExtrema {
  AtAngle max;
  AtAngle min;
};
struct SegmentExtrema {
  std::size_t index;  // into the program's segments, from 0
  SegmentKind kind;
  double start_deg;
  double end_deg;
  SignedExtrema lift_m;
  SignedExtrema velocity_m_per_s;
  SignedExtrema acceleration_m_per_s2;
  SignedExtrema jerk_m_per_s3;
};
std::vector<SegmentExtrema> segment_extrema(const CamFollowerSystem& system, double step_deg = 0.01);

// The rigid follower on the ideal program at the nominal speed (the forces
// of reference/rigid_kinematics.h from the design acceleration), sampled as
// theoretical_maxima (docs/model.md sections 12.2 and 12.3):
//   contact_stress_preload  p_max under the preload on the base circle,
//                           F_c = F_p / cos(phi_base) [Pa]
//   contact_stress_max      the largest p_max of the rigid follower's F_c
//   spring_margin_min       the smallest S / Q over the angles with Q > 0
//                           (empty if there is none); below 1 the spring
//                           cannot hold the rigid follower on the cam
struct RigidFollowerMargins {
  double contact_stress_preload_Pa;
  std::optional<AtAngle> contact_stress_max_Pa;
  std::optional<AtAngle> spring_margin_min;
};
RigidFollowerMargins rigid_follower_margins(const CamFollowerSystem& system, double step_deg = 0.01);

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
