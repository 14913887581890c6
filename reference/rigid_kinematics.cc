#include "reference/rigid_kinematics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "reference/return_spring.h"

namespace coscad {

double rigid_moving_mass_kg(const CamFollowerSystem& sys) {
  const CamFollowerParameters& p = sys.parameters();
  // The dynamics' own moving mass: M_r, M_f with any lumped spring share
  // (d.follower_mass_kg), and with surge the chain's quasi-static share.
  return p.follower.roller_mass_kg + sys.derived().follower_mass_kg +
         (p.spring.surge ? spring_moving_mass_kg(p.spring) : 0.0);
}

RigidFollower rigid_follower(const CamFollowerSystem& sys, double m_e, double theta, const LiftValues& l) {
  const CamFollowerParameters& p = sys.parameters();
  const DerivedProperties& d = sys.derived();
  const double w = d.omega_rad_per_s;
  RigidFollower r;
  const double a = l.d2s * w * w;
  const double tan_phi = (l.ds - d.geometry.offset_m) / (d.geometry.y0_m + l.s);
  const double sgn_v = l.ds > 0.0 ? 1.0 : (l.ds < 0.0 ? -1.0 : 0.0);
  const double load = sys.work_load_N(theta);
  const double demand = d.preload_N + p.spring.stiffness_N_per_m * l.s + m_e * a + load;
  const double fv = std::max(0.0, demand / (1.0 - d.friction_factor * std::abs(tan_phi) * sgn_v));
  r.accel_m_per_s2 = a;
  r.tan_phi = tan_phi;
  r.vertical_force_N = fv;
  r.contact_force_N = fv * std::sqrt(1.0 + tan_phi * tan_phi);
  r.friction_force_N = d.friction_factor * fv * std::abs(tan_phi) * sgn_v;
  r.spring_force_N = d.preload_N + p.spring.stiffness_N_per_m * l.s;
  r.spring_required_force_N = -(m_e * a + load);
  r.contact_stress_Pa =
      hertz_contact_stress_Pa(d.contact, r.contact_force_N, profile_curvature_radius(d.geometry, l));
  return r;
}

std::vector<SystemSample> rigid_cycle(const CamFollowerSystem& sys, double step_deg) {
  const DerivedProperties& d = sys.derived();
  const double w = d.omega_rad_per_s;
  const double m_e = rigid_moving_mass_kg(sys);
  const int n = static_cast<int>(std::lround(360.0 / step_deg));
  std::vector<SystemSample> out;
  out.reserve(n);
  for (int k = 0; k < n; ++k) {
    const double theta = 2.0 * std::numbers::pi * k / n;
    const LiftValues l = sys.lift().at(theta);
    const LiftValues ideal = sys.program().at(theta);
    const RigidFollower r = rigid_follower(sys, m_e, theta, l);
    SystemSample s{};
    s.time_s = theta / w;
    s.cam_angle_rad = theta;
    s.cam_speed_rad_per_s = w;
    s.segment = sys.program().segment_index(theta);
    s.theoretical_accel_m_per_s2 = ideal.d2s * w * w;
    s.follower_accel_m_per_s2 = r.accel_m_per_s2;
    s.vertical_force_N = r.vertical_force_N;
    s.contact_force_N = r.contact_force_N;
    s.pressure_angle_rad = std::atan(r.tan_phi);
    s.cam_torque_N_m = r.vertical_force_N * l.ds;
    s.contact_stiffness_N_per_m = contact_stiffness(d.contact, profile_curvature_radius(d.geometry, l));
    s.friction_force_N = r.friction_force_N;
    s.lift_m = l.s;
    s.ideal_lift_m = ideal.s;
    s.theoretical_velocity_m_per_s = ideal.ds * w;
    s.theoretical_jerk_m_per_s3 = ideal.d3s * (w * w * w);
    s.contact_stress_Pa = r.contact_stress_Pa;
    s.spring_force_N = r.spring_force_N;
    s.spring_required_force_N = r.spring_required_force_N;
    out.push_back(s);
  }
  return out;
}

}  // namespace coscad
