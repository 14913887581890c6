#include "engine/trace_csv.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "reference/input_error.h"
#include "reference/lift.h"

namespace coscad {

std::string trace_csv(const SimulationResult& r) {
  std::ostringstream out;
  const double deg = 180.0 / std::numbers::pi;
  // cam_angle_deg is the drive angle w t of the output grid (0, 0.1, ...);
  // the cam's own angle theta_c, which lags it by the shaft twist, follows.
  const double omega = r.derived.omega_rad_per_s;
  out << "time_s,cam_angle_deg,cam_angle_actual_deg,segment,theoretical_accel_m_per_s2,follower_accel_m_per_s2,"
         "contact_force_N,vertical_force_N,pressure_angle_deg,cam_torque_N_m,cam_speed_rad_per_s,"
         "contact_stiffness_N_per_m,lift_m,lift_error_m";
  const std::size_t n = r.state_size;
  const std::size_t dof = n / 2;
  static const char* names[] = {"theta_c_rad", "y1_m", "y2_m", "y3_m", "y4_m", "y5_m", "y6_m"};
  static const char* rates[] = {"theta_c_dot_rad_per_s", "y1_dot_m_per_s", "y2_dot_m_per_s",
                                "y3_dot_m_per_s",        "y4_dot_m_per_s", "y5_dot_m_per_s",
                                "y6_dot_m_per_s"};
  for (std::size_t i = 0; i < dof; ++i) out << ',' << names[i];
  for (std::size_t i = 0; i < dof; ++i) out << ',' << rates[i];
  // drive_angle_deg repeats cam_angle_deg (kept for existing readers) under
  // a name that says which angle it is.
  out << ",drive_angle_deg\n";
  for (std::size_t k = 0; k < r.cycle.size(); ++k) {
    const SystemSample& s = r.cycle[k];
    const double drive_deg = std::round(std::fmod(omega * s.time_s * deg, 360.0) * 1e9) / 1e9;
    out << format_number(s.time_s) << ',' << format_number(drive_deg == 360.0 ? 0.0 : drive_deg) << ','
        << format_number(wrap_angle(s.cam_angle_rad) * deg) << ','
        << segment_kind_name(r.resolved.model.program.segments[s.segment].kind) << ','
        << format_number(s.theoretical_accel_m_per_s2) << ','
        << format_number(s.follower_accel_m_per_s2) << ',' << format_number(s.contact_force_N)
        << ',' << format_number(s.vertical_force_N) << ','
        << format_number(s.pressure_angle_rad * deg) << ',' << format_number(s.cam_torque_N_m)
        << ',' << format_number(s.cam_speed_rad_per_s) << ','
        << format_number(s.contact_stiffness_N_per_m) << ',' << format_number(s.lift_m) << ','
        << format_number(s.lift_m - s.ideal_lift_m);
    for (std::size_t i = 0; i < n; ++i) out << ',' << format_number(r.states[k * n + i]);
    out << ',' << format_number(drive_deg == 360.0 ? 0.0 : drive_deg) << '\n';
  }
  return out.str();
}

}  // namespace coscad
