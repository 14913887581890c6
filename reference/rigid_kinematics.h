// Kinematic analysis: a perfectly rigid system driven at constant speed
// (thesis 6.2.2, Table 6.5: "tolerance effects alone"; docs/model.md
// section 10). The follower moves
// exactly with the machined lift, a = s''(theta) w^2, and the contact force
// is what a rigid follower needs (F_w(theta): docs/model.md section 7.3):
//   F_v (1 - C_cb (2A+B)/B |tan phi| sgn v) = F_p + K_rs s + m_e a + F_w,
// with m_e = M_r + M_f + the spring mass the dynamics move with the
// follower (spring_moving_mass_kg: the chain's quasi-static share with
// surge, the lumped share without; docs/model.md section 10 and R31),
// clamped at zero (jump); T_c = F_v ds/dtheta.
#pragma once

#include <vector>

#include "reference/cam_follower_system.h"

namespace coscad {

// The rigid follower at cam angle theta on the lift `l` (the machined lift
// of rigid_cycle, or the ideal program in theory): a = s'' w^2, and the
// forces above. The spring margin's S = F_p + K_rs s and
// Q = -(m_e a + F_w) (docs/model.md section 12.3), so that
// F_v (1 - C_cb (2A+B)/B |tan phi| sgn v) = S - Q before the clamp.
struct RigidFollower {
  double accel_m_per_s2;           // a
  double tan_phi;
  double vertical_force_N;         // F_v, clamped at zero
  double contact_force_N;          // F_c = F_v / cos(phi)
  double friction_force_N;         // F_cb = C_cb (2A+B)/B F_v |tan phi| sgn v
  double spring_force_N;           // S
  double spring_required_force_N;  // Q
  double contact_stress_Pa;        // Hertz p_max under F_c (contact.h)
};
// m_e of the header comment.
double rigid_moving_mass_kg(const CamFollowerSystem& system);
RigidFollower rigid_follower(const CamFollowerSystem& system, double moving_mass_kg, double theta_rad,
                             const LiftValues& l);

// One cycle sampled every step_deg from 0 degrees.
std::vector<SystemSample> rigid_cycle(const CamFollowerSystem& system, double step_deg);

}  // namespace coscad
