// Random valid cases (a property test): cases drawn across the documented key
// ranges (every thesis motion, three program shapes, surge and friction on
// and off, lift error on and off, speeds from well below to beyond jump) run
// through RK4, RK45 and CVODE. Each run must finish or fail as a
// SolverFailure naming its state; every output must be finite; a too-coarse
// RK4 step must be warned about; where no solver sees contact lost, the
// three agree on the contact-force criteria within the cross-solver
// tolerance. The seed is fixed (reproducible); the default run draws a few
// cases, the hidden [.long] case (ctest label long) many more. A failure
// found here becomes a fixed regression case below.
#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "engine/case_keys.h"
#include "engine/run.h"
#include "reference/input_error.h"
#include "reference/motion/motion_law.h"

using namespace coscad;

namespace {

// The cross-solver agreement the solvers suite asks of contact forces.
constexpr double kCrossSolverRtol = 0.005;

std::vector<SegmentSpec> shape(int which) {
  using K = SegmentKind;
  auto seg = [](K kind, double end_deg) {
    SegmentSpec s;
    s.kind = kind;
    s.end_deg = end_deg;
    return s;
  };
  switch (which) {
    case 0: return {seg(K::dwell, 30), seg(K::rise, 150), seg(K::dwell, 210), seg(K::return_, 330), seg(K::dwell, 360)};
    case 1: return {seg(K::dwell, 60), seg(K::rise, 180), seg(K::return_, 300), seg(K::dwell, 360)};  // D-R-R-D
    default: return {seg(K::rise, 180), seg(K::return_, 360)};                                          // R-R
  }
}

struct Draw {
  Case c;
  std::string text;  // the settings, for the failure message
};

Draw draw(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto motions = thesis_motion_names();
  Draw d;
  auto set = [&](const std::string& s) {
    apply_assignment(d.c, s);
    d.text += s + " ";
  };
  set("program.motion=" + std::string(motions[static_cast<std::size_t>(u(rng) * motions.size()) % motions.size()]));
  const int s = static_cast<int>(u(rng) * 3) % 3;
  d.c.model.program.segments = shape(s);
  d.text += "shape=" + std::to_string(s) + " ";
  set("speed_rpm=" + format_number(std::round(600.0 + 2600.0 * u(rng))));  // up to beyond the ~2300 rpm onset
  set(std::string("spring.surge=") + (u(rng) < 0.5 ? "true" : "false"));
  set("follower.friction_coefficient=" + format_number(u(rng) < 0.3 ? 0.0 : std::round(200.0 * u(rng)) / 1000.0));
  if (u(rng) < 0.4) {
    set("lift_error.mode=simulated");
    set("lift_error.seed=" + std::to_string(static_cast<int>(1000 * u(rng))));
  }
  set("cycles=1");
  return d;
}

bool finite(const SimulationResult& r) {
  for (const SystemSample& s : r.cycle) {
    for (double v : {s.contact_force_N, s.follower_accel_m_per_s2, s.cam_torque_N_m, s.cam_speed_rad_per_s,
                     s.pressure_angle_rad, s.contact_stiffness_N_per_m}) {
      if (!std::isfinite(v)) return false;
    }
  }
  for (double v : r.states) {
    if (!std::isfinite(v)) return false;
  }
  return std::isfinite(r.criteria.rms_deviation_m_per_s2);
}

bool contact_lost(const SimulationResult& r) {
  if (r.criteria.jump_rise.value_or(false) || r.criteria.jump_return.value_or(false)) return true;
  for (const SolverEvent& e : r.events) {
    if (e.kind == "lift_off") return true;
  }
  return false;
}

std::optional<SimulationResult> run(const Draw& d, const std::vector<std::string>& solver) {
  Case c = d.c;
  for (const std::string& s : solver) apply_assignment(c, s);
  try {
    return simulate_case(c);
  } catch (const SolverFailure& e) {
    // A failure is reported with its state (exit 4 in the CLI).
    INFO(d.text << e.what());
    CHECK(std::string(e.what()).find("state") != std::string::npos);
    return std::nullopt;
  }
}

void check_draws(std::uint64_t seed, int draws) {
  std::mt19937_64 rng(seed);
  for (int i = 0; i < draws; ++i) {
    const Draw d = draw(rng);
    INFO("draw " << i << ": " << d.text);
    // A step beyond RK4's stability on the stiffest mode is warned about.
    Case coarse = d.c;
    apply_assignment(coarse, "solver.step_deg=2");
    apply_assignment(coarse, "solver.output_step_deg=2");
    CHECK_FALSE(rk4_stability_warning(resolve(coarse)).empty());
    // Run anyway, it diverges: a SolverFailure with the last good state.
    CHECK_THROWS_AS(simulate_case(coarse), SolverFailure);
    CHECK_THROWS_WITH(simulate_case(coarse), Catch::Contains("last good state"));

    const auto rk4 = run(d, {"solver.method=rk4", "solver.step_deg=0.025"});
    const auto rk45 = run(d, {"solver.method=rk45", "solver.rtol=1e-8"});
    const auto cvode = run(d, {"solver.method=cvode", "solver.rtol=1e-8"});
    for (const auto* r : {&rk4, &rk45, &cvode}) {
      if (*r) CHECK(finite(**r));
    }
    if (!rk4 || !rk45 || !cvode || contact_lost(*rk4) || contact_lost(*rk45) || contact_lost(*cvode)) continue;
    const Criteria& a = rk4->criteria;
    for (const Criteria* b : {&rk45->criteria, &cvode->criteria}) {
      for (auto m : {&Criteria::contact_force_rise_max_N, &Criteria::contact_force_rise_min_N,
                     &Criteria::contact_force_return_max_N, &Criteria::contact_force_return_min_N}) {
        if (!(a.*m) || !(b->*m)) continue;
        CHECK((b->*m).value() == Approx((a.*m).value()).epsilon(kCrossSolverRtol));
      }
    }
  }
}

}  // namespace

TEST_CASE("random valid cases run, stay finite and agree without jump", "[random]") {
  check_draws(15, 20);
}

TEST_CASE("random valid cases, many draws", "[.long]") {
  check_draws(1015, 60);
}

// Found by the draws above (seed 15, draw 3): with a lift-error spline, a
// diverging RK4 run reached the spline with a non-finite cam angle inside a
// step and stopped as bad input (exit 2) instead of a solver failure (exit 4).
TEST_CASE("regression: a diverging RK4 run with lift error is a solver failure", "[random]") {
  Case c;
  for (const char* s : {"program.motion=modified_sine", "speed_rpm=2034", "spring.surge=false",
                        "follower.friction_coefficient=0.137", "lift_error.mode=simulated", "lift_error.seed=349",
                        "cycles=1", "solver.step_deg=2", "solver.output_step_deg=2"}) {
    apply_assignment(c, s);
  }
  c.model.program.segments = shape(2);
  CHECK_THROWS_AS(simulate_case(c), SolverFailure);
  CHECK_THROWS_WITH(simulate_case(c), Catch::Contains("last good state"));
}
