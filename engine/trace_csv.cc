#include "engine/trace_csv.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <sstream>

#include "reference/input_error.h"
#include "reference/lift.h"

namespace coscad {

TraceColumns trace_columns(const SimulationResult& r) {
  TraceColumns t;
  t.names = {"time_s",
             "cam_angle_deg",
             "cam_angle_actual_deg",
             "segment",
             "theoretical_accel_m_per_s2",
             "follower_accel_m_per_s2",
             "contact_force_N",
             "vertical_force_N",
             "pressure_angle_deg",
             "cam_torque_N_m",
             "cam_speed_rad_per_s",
             "contact_stiffness_N_per_m",
             "lift_m",
             "lift_error_m"};
  const std::size_t n = r.state_size;
  const std::size_t dof = n / 2;
  static const char* names[] = {"theta_c_rad", "y1_m", "y2_m", "y3_m", "y4_m", "y5_m", "y6_m"};
  static const char* rates[] = {"theta_c_dot_rad_per_s", "y1_dot_m_per_s", "y2_dot_m_per_s",
                                "y3_dot_m_per_s",        "y4_dot_m_per_s", "y5_dot_m_per_s",
                                "y6_dot_m_per_s"};
  for (std::size_t i = 0; i < dof; ++i) t.names.push_back(names[i]);
  for (std::size_t i = 0; i < dof; ++i) t.names.push_back(rates[i]);
  // drive_angle_deg repeats cam_angle_deg (kept for existing readers) under
  // a name that says which angle it is.
  t.names.push_back("drive_angle_deg");
  // The designer's numbers (docs/model.md sections 11.3, 12.2, 12.3),
  // appended after the columns readers already know.
  static const char* designer[] = {"theoretical_lift_m",      "theoretical_velocity_m_per_s",
                                   "theoretical_jerk_m_per_s3", "contact_stress_Pa",
                                   "spring_force_N",          "spring_required_force_N",
                                   TraceColumns::spring_margin_name};
  const std::size_t first_designer = t.names.size();
  for (const char* name : designer) t.names.push_back(name);
  const std::size_t rows = r.cycle.size();
  t.rows = rows;
  t.values = std::make_unique_for_overwrite<double[]>(t.names.size() * rows);
  t.segment_codes.resize(rows);
  double* v = t.values.get();
  // Segment kinds are coded in the order they first occur; rows come
  // segment by segment, so the kind is looked up when the segment changes.
  std::vector<SegmentKind> kinds;
  std::size_t last_segment = SIZE_MAX;
  std::uint8_t code = 0;
  const auto& segments = r.program->segments();
  const double deg = 180.0 / std::numbers::pi;
  // cam_angle_deg is the drive angle w t of the output grid (0, 0.1, ...);
  // the cam's own angle theta_c, which lags it by the shaft twist, follows.
  const double omega = r.derived.omega_rad_per_s;
  for (std::size_t k = 0; k < rows; ++k) {
    const SystemSample& s = r.cycle[k];
    double drive_deg = std::round(std::fmod(omega * s.time_s * deg, 360.0) * 1e9) / 1e9;
    if (drive_deg == 360.0) drive_deg = 0.0;
    const double row[] = {s.time_s,
                          drive_deg,
                          wrap_angle(s.cam_angle_rad) * deg,
                          0.0,  // segment: text
                          s.theoretical_accel_m_per_s2,
                          s.follower_accel_m_per_s2,
                          s.contact_force_N,
                          s.vertical_force_N,
                          s.pressure_angle_rad * deg,
                          s.cam_torque_N_m,
                          s.cam_speed_rad_per_s,
                          s.contact_stiffness_N_per_m,
                          s.lift_m,
                          s.lift_m - s.ideal_lift_m};
    constexpr std::size_t fixed = sizeof row / sizeof row[0];
    for (std::size_t c = 0; c < fixed; ++c) {
      if (c != TraceColumns::segment_column) v[c * rows + k] = row[c];
    }
    if (s.segment != last_segment) {
      last_segment = s.segment;
      const SegmentKind kind = segments[s.segment].kind;
      code = 0;
      while (code < kinds.size() && kinds[code] != kind) ++code;
      if (code == kinds.size()) {
        kinds.push_back(kind);
        t.segment_kinds.emplace_back(segment_kind_name(kind));
      }
    }
    t.segment_codes[k] = code;
    const double* state = r.states.data() + k * n;
    for (std::size_t i = 0; i < n; ++i) v[(fixed + i) * rows + k] = state[i];
    v[(first_designer - 1) * rows + k] = drive_deg;
    // S / Q where Q > 0; NaN (an empty CSV cell) where there is nothing to hold.
    const double more[] = {s.ideal_lift_m,
                           s.theoretical_velocity_m_per_s,
                           s.theoretical_jerk_m_per_s3,
                           s.contact_stress_Pa,
                           s.spring_force_N,
                           s.spring_required_force_N,
                           s.spring_margin().value_or(std::numeric_limits<double>::quiet_NaN())};
    for (std::size_t c = 0; c < sizeof more / sizeof more[0]; ++c) v[(first_designer + c) * rows + k] = more[c];
  }
  return t;
}

std::string trace_csv(const SimulationResult& r) {
  const TraceColumns t = trace_columns(r);
  std::ostringstream out;
  for (std::size_t c = 0; c < t.names.size(); ++c) out << (c ? "," : "") << t.names[c];
  out << '\n';
  const std::size_t margin = t.names.size() - 1;  // spring_margin, empty where undefined
  for (std::size_t k = 0; k < t.rows; ++k) {
    for (std::size_t c = 0; c < t.names.size(); ++c) {
      if (c) out << ',';
      if (c == TraceColumns::segment_column) out << t.segment_kinds[t.segment_codes[k]];
      else if (c != margin || !std::isnan(t.column(c)[k])) out << format_number(t.column(c)[k]);
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace coscad
