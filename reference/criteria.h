// Performance criteria of the thesis's tables (6.2, 6.3 and later), as
// docs/model.md section 12 defines them: extrema and means over the output
// grid samples of the reported cam cycle, segments by the cam's own angle
// theta_c (the ideal program's segments; upper dwell: a dwell at the
// program's highest level).
//
// - rms_deviation: RMS over the cycle of y3'' - s''_ideal(theta_c) w^2.
// - peak_deviation (rise, return): per segment kind, the larger of
//   |max y3'' - max a_th| and |min y3'' - min a_th| over its samples.
// - contact force F_c: rise_max where a_th > 0 on a rise, rise_min where
//   a_th < 0 on a rise, upper_dwell_max over the upper dwell, return_max
//   where a_th > 0 on a return, return_min where a_th < 0 on a return.
// - cam torque: rise_max the maximum T_c on a rise, return_min the minimum
//   on a return.
// - speed_variation_pct: max |theta_c' - w| / w, in percent.
// - jump (rise, return): any sample with F_v = 0 in a segment of that kind.
// A criterion with no sample to apply to (no such segment) is empty.
#pragma once

#include <optional>
#include <span>

#include "reference/cam_follower_system.h"

namespace coscad {

struct Criteria {
  double rms_deviation_m_per_s2 = 0.0;
  std::optional<double> peak_deviation_rise_m_per_s2;
  std::optional<double> peak_deviation_return_m_per_s2;
  std::optional<double> contact_force_rise_max_N;
  std::optional<double> contact_force_rise_min_N;
  std::optional<double> contact_force_upper_dwell_max_N;
  std::optional<double> contact_force_return_max_N;
  std::optional<double> contact_force_return_min_N;
  std::optional<double> cam_torque_rise_max_N_m;
  std::optional<double> cam_torque_return_min_N_m;
  double speed_variation_pct = 0.0;
  std::optional<bool> jump_rise;
  std::optional<bool> jump_return;
  // Of the lift-error function, when there is one (lift_error.h); set by
  // the caller, not from the samples.
  std::optional<double> max_rate_of_deviation_mm_per_deg;
};

Criteria compute_criteria(std::span<const SystemSample> cycle, const CamProgram& program,
                          double omega_rad_per_s);

}  // namespace coscad
