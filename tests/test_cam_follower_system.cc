// The 7-DOF model: static equilibrium, state sizes, and physics on cases
// that are not in the thesis's tables: other parameter values and programs
// must behave as the physics says.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <span>
#include <tuple>
#include <vector>

#include "engine/case_keys.h"
#include "engine/run.h"
#include "reference/cam_follower_system.h"
#include "solvers/rk45_integrator.h"
#include "tests/plain_view.h"

using namespace coscad;

namespace {
Case with(std::initializer_list<const char*> settings) {
  Case c;
  for (const char* s : settings) apply_assignment(c, s);
  return c;
}
}  // namespace

TEST_CASE("the initial state is a static equilibrium on the lower dwell", "[system]") {
  for (bool surge : {true, false}) {
    CamFollowerParameters p = thesis_basic_parameters();
    p.spring.surge = surge;
    const CamFollowerSystem sys(p);
    REQUIRE(sys.size() == (surge ? 14u : 8u));
    const std::vector<double> x = sys.initial_state();
    std::vector<double> dx(sys.size());
    sys.rhs(0.0, x, dx);
    // Translational accelerations vanish: F_v = F_p exactly on the dwell.
    for (std::size_t i = 1; i < sys.degrees_of_freedom(); ++i) {
      CHECK(dx[sys.degrees_of_freedom() + i] == 0.0);
    }
    // Torsional: the steady twist balances the bearing drag: theta_c'' = 0
    // to rounding of K_sf (w t - theta) against C_b w (1e-9 N m / I_c).
    constexpr double kTwistBalanceAtol = 1e-5;  // rad/s^2
    CHECK(std::abs(dx[sys.degrees_of_freedom()]) <= kTwistBalanceAtol);
    const SystemSample s = sys.sample(0.0, x);
    CHECK(s.vertical_force_N == sys.derived().preload_N);
  }
}

TEST_CASE("a constant work load adds to the contact force on the upper dwell", "[system]") {
  // On the upper dwell the follower rests: F_v = F_p + K_rs (h - compressions)
  // + F_w, so a work load of 100 N raises the dwell force by about 100 N
  // (less the part taken by the follower's compliance, K_rs/K_e ~ 3e-4).
  constexpr double kStaticShareAtol = 2.0;  // N: residual vibration on the dwell
  const SimulationResult base = simulate_case(with({}));
  const SimulationResult loaded = simulate_case(with({"follower.work_load_N=100"}));
  CHECK(*loaded.criteria.contact_force_upper_dwell_max_N - *base.criteria.contact_force_upper_dwell_max_N ==
        Approx(100.0).margin(kStaticShareAtol));
}

TEST_CASE("raising the speed lowers the minimum contact force until the follower jumps", "[system]") {
  double previous = 1e9;
  for (const char* rpm : {"speed_rpm=1200", "speed_rpm=1500", "speed_rpm=1800"}) {
    const SimulationResult r = simulate_case(with({rpm}));
    const double min_force = std::min(*r.criteria.contact_force_rise_min_N, *r.criteria.contact_force_return_min_N);
    INFO(rpm << ": minimum contact force " << min_force);
    CHECK(min_force < previous);
    CHECK_FALSE(*r.criteria.jump_rise);
    previous = min_force;
  }
  // Section 6.2.1: for the perfect cycloidal cam "follower jump occurs just
  // above" 2100 rpm; well above it the clamp must report it.
  const SimulationResult fast = simulate_case(with({"speed_rpm=2600"}));
  CHECK((*fast.criteria.jump_rise || *fast.criteria.jump_return));
}

TEST_CASE("a softer return spring lowers the contact force and a stiffer follower rings faster", "[system]") {
  const SimulationResult base = simulate_case(with({}));
  const SimulationResult soft = simulate_case(with({"spring.stiffness_N_per_m=1.5e4"}));
  CHECK(*soft.criteria.contact_force_upper_dwell_max_N < *base.criteria.contact_force_upper_dwell_max_N);
  CHECK(*soft.criteria.contact_force_return_min_N < *base.criteria.contact_force_return_min_N);
  // More damping in the follower reduces the residual vibration.
  const SimulationResult damped = simulate_case(with({"program.motion=modified_trapezoidal", "follower.damping_ratio=0.3"}));
  const SimulationResult light = simulate_case(with({"program.motion=modified_trapezoidal", "follower.damping_ratio=0.05"}));
  CHECK(damped.criteria.rms_deviation_m_per_s2 < light.criteria.rms_deviation_m_per_s2);
}

TEST_CASE("D-R-R-D and R-R-R programs run and omit criteria with no segment", "[system]") {
  Case c;
  c.model.program.motion = "modified_sine";
  c.model.program.segments = {{SegmentKind::dwell, 60, "", 0}, {SegmentKind::rise, 180, "", 0},
                              {SegmentKind::fall, 300, "", 0}, {SegmentKind::dwell, 360, "", 0}};
  const SimulationResult r = simulate_case(c);
  CHECK_FALSE(r.criteria.contact_force_upper_dwell_max_N.has_value());
  CHECK(r.criteria.contact_force_rise_max_N.has_value());
  CHECK(r.criteria.cam_torque_return_min_N_m.has_value());

  c.model.program.segments = {{SegmentKind::rise, 120, "", 0}, {SegmentKind::fall, 240, "", 0.0127},
                              {SegmentKind::fall, 360, "", 0.0127}};
  c.model.program.motion = "cycloidal";
  const SimulationResult rrr = simulate_case(c);
  CHECK_FALSE(rrr.criteria.contact_force_upper_dwell_max_N.has_value());
  CHECK(rrr.criteria.peak_deviation_return_m_per_s2.has_value());
  CHECK(std::isfinite(rrr.criteria.rms_deviation_m_per_s2));
}

TEST_CASE("turning spring surge off (IRS = 0) matters less at 1500 rpm than at 1900 rpm", "[system]") {
  // Section 6.2.3: the surge-minus-IRS=0 differences of Table 6.10 (1900 rpm,
  // up to 15 % of the minimum force) "were not observed at the lower cam
  // speed of 1500 RPM". The chain's inertia scales with speed squared, so
  // they shrink there: within 5 % (a difference a reader of the tables,
  // printed beside 15 % ones, would not call observed) and below 1900 rpm's.
  constexpr double kLowSpeedRtol = 0.05;
  const auto relative = [](const char* rpm, auto field) {
    const SimulationResult surge = simulate_case(with({rpm}));
    const SimulationResult none = simulate_case(with({rpm, "spring.surge=false"}));
    return std::abs(*(none.criteria.*field) - *(surge.criteria.*field)) / *(surge.criteria.*field);
  };
  for (auto field : {&Criteria::contact_force_rise_max_N, &Criteria::contact_force_return_min_N}) {
    const double low = relative("speed_rpm=1500", field), high = relative("speed_rpm=1900", field);
    CHECK(low <= kLowSpeedRtol);
    CHECK(low < high);
  }
}

TEST_CASE("the split right-hand side is the right-hand side to the bit, and RK45 steps it alike",
          "[system]") {
  for (bool surge : {true, false}) {
    CamFollowerParameters p = thesis_basic_parameters();
    p.spring.surge = surge;
    p.speed_rpm = 1900.0;
    const CamFollowerSystem sys(p);
    static_assert(SecondOrderSplitSystem<CamFollowerSystem>);
    const std::size_t n = sys.degrees_of_freedom();
    // States on every segment, with the roller pressed in and pulled off.
    std::vector<double> x = sys.initial_state(), dx(sys.size()), split(sys.size());
    for (double theta_deg : {10.0, 45.0, 90.0, 149.0, 180.0, 250.0, 320.0, 359.0}) {
      for (double squeeze_m : {-1e-5, 0.0, 2e-6}) {
        x[0] = theta_deg * std::numbers::pi / 180.0;
        x[1] = squeeze_m;
        x[n + 3] = 0.1;  // follower moving up: friction acts
        sys.rhs(0.01, x, dx);
        for (std::size_t i = 0; i < n; ++i) split[i] = x[n + i];
        sys.accelerations(0.01, x.data(), x.data() + n, sys.position_terms(0.01, x.data()),
                          split.data() + n);
        CHECK(split == dx);
      }
    }
    // One cycle with its events, through the paired stages and the plain ones.
    Rk45Options o;
    o.rtol = 1e-7;
    o.atol = 1e-11;
    const double t_end = 2.0 * std::numbers::pi / sys.derived().omega_rad_per_s;
    auto run = [&](const auto& system) {
      std::vector<double> state = sys.initial_state(), out;
      std::vector<double> events;
      const Rk45Stats s = Rk45Integrator(o).integrate(
          system, state, 0.0, t_end, uniform_grid(0.0, t_end / 360.0, 360),
          [&](double, std::span<const double> u) { out.insert(out.end(), u.begin(), u.end()); },
          system, [&](double t, std::span<double>, std::size_t, int) { events.push_back(t); });
      out.insert(out.end(), state.begin(), state.end());
      return std::tuple(s.steps, s.rhs_evaluations, events, out);
    };
    const testing::PlainView<CamFollowerSystem> plain{sys};
    const auto a = run(sys);
    const auto b = run(plain);
    CHECK(std::get<0>(a) == std::get<0>(b));
    CHECK(std::get<1>(a) == std::get<1>(b));
    CHECK(std::get<2>(a) == std::get<2>(b));
    CHECK(std::get<3>(a) == std::get<3>(b));
  }
}
