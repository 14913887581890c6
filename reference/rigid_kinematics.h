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

// One cycle sampled every step_deg from 0 degrees.
std::vector<SystemSample> rigid_cycle(const CamFollowerSystem& system, double step_deg);

}  // namespace coscad
