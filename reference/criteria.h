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
//
// Beside the thesis's criteria, over every sample of the cycle whatever its
// segment (docs/model.md sections 12, 12.2, 12.3), each with the cam angle
// theta_c (reduced to [0, 360) deg) of its sample, the first where several
// samples share the extremum:
// - contact_force max, min: the largest and smallest F_c;
// - contact_stress max: the largest Hertz pressure p_max;
// - spring_margin min: the smallest S / Q over the samples with Q > 0.
#pragma once

#include <optional>
#include <span>

#include "reference/cam_follower_system.h"
#include "reference/cam_geometry.h"  // AtAngle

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
  // Whole-cycle extrema with their cam angles (empty for an empty cycle,
  // the margin also where no sample has Q > 0).
  std::optional<AtAngle> contact_force_max_N;
  std::optional<AtAngle> contact_force_min_N;
  std::optional<AtAngle> contact_stress_max_Pa;
  std::optional<AtAngle> spring_margin_min;
};

Criteria compute_criteria(std::span<const SystemSample> cycle, const CamProgram& program,
                          double omega_rad_per_s);

}  // namespace coscad
