// What rounding a lift table does to the dynamics (docs/lift-tables.md,
// "Rounding"). For each of the five laws whose acceleration is continuous
// (cycloidal, modified trapezoidal, 3-4-5, 4-5-6-7, modified sine: zero
// acceleration at both ends of a stroke and no interior step), the case's
// program under that law is run in closed form, and again as a whole-cam
// table (program.motion = "table", the case's segments given, default fit
// settings unless the case sets program.table_smoothing) of its lift every
// 0.5 degree rounded to a quantum q:
//
//   fine    q = 0.1 um: one table, the lift rounded to the nearest
//           multiple of q; its criteria and their relative differences
//           from the closed form's;
//   coarse  q = 1 um: `samples` tables of the same law, table k rounded on
//           a grid shifted by d_k = u_k q (u_k uniform in [-1/2, 1/2),
//           seeded): row_i = q round((s_i + d_k) / q) - d_k. Every row is
//           within q/2 of the law, as in the unshifted table, so each is a
//           table a CAD export could have written (the same lift exported
//           with its zero a sub-quantum d_k away, then referred back); the
//           spread of a criterion over them is the rounding's own
//           contribution. The fine tables get the same spread.
//
// The criteria are simulate's: rms_deviation_m_per_s2,
// peak_deviation_m_per_s2.*, contact_force_N.*, cam_torque_N_m.*.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/case.h"
#include "reference/lift_table.h"

namespace coscad {

class LiftProfile;  // reference/lift.h

// The five laws, in the thesis's table order.
const std::vector<std::string>& continuous_acceleration_laws();

// `profile` tabulated every step_deg over 0-360 deg (360 excluded), each
// lift rounded on the grid of quantum q shifted by offset_m:
// q round((s + offset_m) / q) - offset_m.
LiftTable rounded_lift_table(const LiftProfile& profile, double step_deg, double q_m, double offset_m);

// Offset of coarse table k for a seed: (u - 1/2) q, u uniform in [0, 1)
// from mt19937_64 seeded by realisation_seed(seed, k); the unshifted table
// is not among them.
double table_offset(double q_m, std::uint64_t seed, std::size_t k);

struct TableRoundingOptions {
  double step_deg = 0.5;         // the tabulation pitch
  double fine_rounding_m = 1e-7;
  double coarse_rounding_m = 1e-6;
  std::size_t samples = 40;      // shifted tables per law and rounding
  std::uint64_t seed = 1;
  std::vector<std::string> laws = continuous_acceleration_laws();
};

// JSON {"step_deg", "samples", "seed", "method", "laws": {law: {
//   "closed_form": {criteria},
//   "unrounded_fitted_as": [{"rounding_m", "rms_deviation_m_per_s2",
//     "rms_relative_difference"}]: the law's rows to every digit fitted with
//     the dy of q = 10 um ... 1 nm, the fit's own part against q;
//   "fine" and "coarse": {
//     "rounding_m",
//     "criteria", "relative_difference" (per criterion, (table - closed form)
//       / |closed form|), "rms_relative_difference",
//       "forces_torques_max_relative_difference": of the unshifted table;
//     "by_law_sign": the same run with its samples sorted into the force
//       criteria by the sign of the law's acceleration, not the fit's;
//     "split_at_velocity_maximum": {"forces_torques_max_relative_difference"}
//       of the same run with each stroke split where its fitted velocity is
//       largest instead of by the sign of each sample's acceleration;
//     "fit_acceleration_error_m_per_s2": {"stroke_ends_max", "interior_max"},
//       the largest |S'' - s''| w^2 of the fitted program in the first and
//       last 3 degrees of each stroke and in the rest of it;
//     "unrounded": the law's rows to every digit fitted as if rounded to q
//       (the same dy and SM): the fit's own part, without the rounding;
//     "spread": per criterion over the shifted tables, "mean", "min", "max",
//       "p2.5", "p97.5", "relative_mean", "relative_min", "relative_max",
//       "tables"}}}}.
// Throws InputError unless the case's program is a law program.
nlohmann::json table_rounding_study(const Case& c, const TableRoundingOptions& o);

}  // namespace coscad
