// Design aids (docs/sensitivity.md, "Design aids"): the return spring for a
// margin against jump, and the flywheel for a coefficient of speed
// fluctuation.
//
// Spring: the least preload spring.initial_compression_m = delta for which
// the run at margin x target rpm keeps contact (first_contact_loss,
// engine/flights.h: the definition `jump-speed` bisects on), by bracketing
// and bisection on delta to a relative resolution; with the jump region
// connected above the onset (engine/jump_speed.h), the onset is then above
// margin x target. With the rate as well, the rate K_rs (each with its own
// least preload) that gives the smallest peak contact force at the target
// speed, by golden section on log K_rs over [K/4, 4 K] of the case's K.
//
// Flywheel (energy method): over the reported cycle of the case's run, the
// cam torque's energy excursion
//   dE = max - min over theta of integral_0^theta (T_c - mean T_c) d theta
// and the total camshaft inertia holding the speed within the coefficient
// of fluctuation C = (w_max - w_min) / w, I = dE / (C w^2); the extra is
// I - camshaft.inertia_kg_m2 (none when negative). The check simulates the
// case with the extra added to camshaft.inertia_kg_m2 and reports what the
// torsional model (driven through K_sf) gives.
#pragma once

#include <cstddef>
#include <optional>

#include <nlohmann/json_fwd.hpp>

#include "engine/case.h"
#include "engine/jump_speed.h"

namespace coscad {

struct SpringDesignOptions {
  double target_rpm = 0.0;
  double margin = 1.1;
  bool rate = false;                // also choose spring.stiffness_N_per_m
  double relative_resolution = 1e-4;  // of the preload
  double onset_resolution_rpm = 0.5;  // of the reported onset
};

struct SpringDesign {
  double initial_compression_m = 0.0;  // the least preload found
  double stiffness_N_per_m = 0.0;
  double preload_N = 0.0;              // K_rs delta_rs
  double design_rpm = 0.0;             // margin x target
  double jumping_compression_m = 0.0;  // just below: the run at design_rpm jumps
  JumpOnset onset;                     // of the designed case
  // At the target speed, of the designed case:
  double contact_force_max_N = 0.0;
  double contact_stress_max_Pa = 0.0;
  std::optional<double> spring_margin_min;
  std::size_t simulations = 0;
};

// Throws InputError for a target speed or margin out of range.
SpringDesign design_spring(const Case& c, const SpringDesignOptions& o);
nlohmann::json spring_design_to_json(const SpringDesign& d);

struct FlywheelDesign {
  double fluctuation = 0.0;         // C asked for
  double omega_rad_per_s = 0.0;
  double mean_torque_N_m = 0.0;
  double energy_J = 0.0;            // dE
  double required_inertia_kg_m2 = 0.0;  // I = dE / (C w^2)
  double camshaft_inertia_kg_m2 = 0.0;  // the case's
  double extra_inertia_kg_m2 = 0.0;
  // The torsional model without and with the extra inertia:
  double speed_variation_pct_before = 0.0, speed_variation_pct_after = 0.0;
  double fluctuation_before = 0.0, fluctuation_after = 0.0;  // (max - min theta_c') / w
};

// Throws InputError for C outside (0, 1).
FlywheelDesign design_flywheel(const Case& c, double fluctuation);
nlohmann::json flywheel_design_to_json(const FlywheelDesign& d);

}  // namespace coscad
