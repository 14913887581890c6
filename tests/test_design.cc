// Design aids (engine/design.h): the spring's least preload against the
// jump onset that `jump-speed` finds, and the flywheel's energy method
// against an independent integration of the run's cam torque and against a
// simulation with the inertia added.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "engine/case_keys.h"
#include "engine/design.h"
#include "engine/jump_speed.h"
#include "engine/run.h"
#include "input_error_message.h"

using namespace coscad;
using coscad::test::message_of;

TEST_CASE("design spring: the least preload for an onset at 1.1 x 2000 rpm", "[design]") {
  // The acceptance: `jump-speed` (its default 1 rpm resolution)
  // reports an onset of at least 2200 rpm with the preload found, and below
  // 2200 rpm with 2 % less.
  constexpr double kTargetRpm = 2000.0, kMargin = 1.1;
  constexpr double kLessPreload = 0.98;
  SpringDesignOptions o;
  o.target_rpm = kTargetRpm;
  o.margin = kMargin;
  const Case base;
  const SpringDesign d = design_spring(base, o);
  CHECK(d.design_rpm == Approx(2200.0));
  CHECK(d.stiffness_N_per_m == base.model.spring.stiffness_N_per_m);
  CHECK(d.preload_N == Approx(d.stiffness_N_per_m * d.initial_compression_m));
  // Found by bisection to 1e-4 of the preload.
  CHECK(d.initial_compression_m - d.jumping_compression_m <= 1e-4 * d.initial_compression_m);

  Case designed = base;
  apply_case_value(designed, "spring.initial_compression_m", CaseValue(d.initial_compression_m), "test");
  const JumpOnset at = find_jump_onset(designed);
  REQUIRE(at.found);
  CHECK(at.onset_rpm >= kMargin * kTargetRpm);
  Case less = base;
  apply_case_value(less, "spring.initial_compression_m", CaseValue(kLessPreload * d.initial_compression_m), "test");
  const JumpOnset below = find_jump_onset(less);
  REQUIRE(below.found);
  CHECK(below.onset_rpm < kMargin * kTargetRpm);
  // The force and stress reported are the designed case's at the target speed.
  Case target = designed;
  target.model.speed_rpm = kTargetRpm;
  const SimulationResult r = simulate_case(target);
  CHECK(d.contact_force_max_N == r.criteria.contact_force_max_N->value);
  CHECK(d.contact_stress_max_Pa == r.criteria.contact_stress_max_Pa->value);
}

TEST_CASE("design spring with the rate: a softer peak force, the same margin", "[design]") {
  // Among rates in [K/4, 4K] (K the basic data's, so the fixed-rate design
  // is one of the candidates' neighbours), the one with the least peak
  // contact force at the target speed, each with its least preload.
  SpringDesignOptions o;
  o.target_rpm = 2000.0;
  o.margin = 1.1;
  const SpringDesign fixed = design_spring(Case{}, o);
  o.rate = true;
  const SpringDesign both = design_spring(Case{}, o);
  CHECK(both.stiffness_N_per_m >= Case{}.model.spring.stiffness_N_per_m / 4.0);
  CHECK(both.stiffness_N_per_m <= Case{}.model.spring.stiffness_N_per_m * 4.0);
  CHECK(both.contact_force_max_N <= fixed.contact_force_max_N);
  REQUIRE(both.onset.found);
  CHECK(both.onset.onset_rpm >= 2200.0);
}

TEST_CASE("design spring refuses a bad target or margin", "[design][input]") {
  auto run = [](double rpm, double margin) {
    return message_of([&] {
      SpringDesignOptions o;
      o.target_rpm = rpm, o.margin = margin;
      design_spring(Case{}, o);
    });
  };
  CHECK(run(0.0, 1.1) == "--target-rpm: expected a speed in (0, 100000] rpm, got 0");
  CHECK(run(2000.0, 0.9) == "--margin: expected a margin against jump in [1, 10] (onset / target speed), got 0.9");
}

TEST_CASE("design flywheel: the energy method, checked by simulation", "[design]") {
  constexpr double kFluctuation = 0.002;
  const Case base;
  const FlywheelDesign d = design_flywheel(base, kFluctuation);
  // dE independently: the cam torque of the run integrated by Simpson's
  // rule over the cycle's drive-angle grid (3600 intervals, even).
  const SimulationResult r = simulate_case(base);
  const std::size_t n = r.cycle.size();
  double mean = 0.0;
  for (const SystemSample& s : r.cycle) mean += s.cam_torque_N_m;
  mean /= n;
  const double h = base.solver.output_step_deg * std::numbers::pi / 180.0;
  double e = 0.0, lo = 0.0, hi = 0.0;
  for (std::size_t i = 2; i < n; i += 2) {
    e += h / 3.0 * (r.cycle[i - 2].cam_torque_N_m + 4.0 * r.cycle[i - 1].cam_torque_N_m + r.cycle[i].cam_torque_N_m - 6.0 * mean);
    lo = std::min(lo, e), hi = std::max(hi, e);
  }
  // Trapezoid against Simpson on every other sample: the extremes of the
  // integral are within a grid step of each other.
  constexpr double kEnergyRtol = 5e-3;
  CHECK(d.energy_J == Approx(hi - lo).epsilon(kEnergyRtol));
  CHECK(d.required_inertia_kg_m2 == Approx(d.energy_J / (kFluctuation * d.omega_rad_per_s * d.omega_rad_per_s)));
  CHECK(d.extra_inertia_kg_m2 == Approx(d.required_inertia_kg_m2 - base.model.camshaft.inertia_kg_m2));
  // The check is the torsional model with the inertia added.
  Case heavy = base;
  heavy.model.camshaft.inertia_kg_m2 += d.extra_inertia_kg_m2;
  CHECK(d.speed_variation_pct_after == simulate_case(heavy).criteria.speed_variation_pct);
  CHECK(d.speed_variation_pct_before == r.criteria.speed_variation_pct);
  // For the basic case at C = 0.002 the torsional model keeps within C.
  CHECK(d.fluctuation_after <= kFluctuation);
  CHECK(message_of([&] { design_flywheel(base, 0.0); }) ==
        "--fluctuation: expected a coefficient of speed fluctuation (w_max - w_min) / w in (0, 1), got 0");
}
