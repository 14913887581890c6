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
#include "reference/return_spring.h"
#include "solvers/dop853_integrator.h"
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
    // One cycle with its events, through the paired stages and the plain
    // ones, for RK45 and DOP853 alike.
    Rk45Options o;
    o.rtol = 1e-7;
    o.atol = 1e-11;
    Dop853Options o8;
    o8.rtol = o.rtol;
    o8.atol = o.atol;
    const double t_end = 2.0 * std::numbers::pi / sys.derived().omega_rad_per_s;
    auto run = [&](const auto& integrator, const auto& system) {
      std::vector<double> state = sys.initial_state(), out;
      std::vector<double> events;
      const ExplicitRkStats s = integrator.integrate(
          system, state, 0.0, t_end, uniform_grid(0.0, t_end / 360.0, 360),
          [&](double, std::span<const double> u) { out.insert(out.end(), u.begin(), u.end()); },
          system, [&](double t, std::span<double>, std::size_t, int) { events.push_back(t); });
      out.insert(out.end(), state.begin(), state.end());
      return std::tuple(s.steps, s.rhs_evaluations, events, out);
    };
    const testing::PlainView<CamFollowerSystem> plain{sys};
    auto same = [](const auto& a, const auto& b) {
      CHECK(std::get<0>(a) == std::get<0>(b));
      CHECK(std::get<1>(a) == std::get<1>(b));
      CHECK(std::get<2>(a) == std::get<2>(b));
      CHECK(std::get<3>(a) == std::get<3>(b));
    };
    same(run(Rk45Integrator(o), sys), run(Rk45Integrator(o), plain));
    same(run(Dop853Integrator(o8), sys), run(Dop853Integrator(o8), plain));
  }
}

TEST_CASE("the rigid analysis moves the spring mass the dynamics move", "[system][kinematic]") {
  // With surge: the low-frequency term of the chain's dynamic stiffness,
  // F/s = K_rs - w^2 m, solved from the chain's own equations (follower end
  // held at s = 1, ground at 0) at a frequency far below its first mode.
  const CamFollowerParameters p = thesis_basic_parameters();
  const SpringChain c = make_spring_chain(p.spring);
  const double w = 1e-3 * spring_chain_closed_form_modes(p.spring)[0];
  // Tridiagonal 3 x 3: mass i between spring i (towards the ground) and i + 1.
  double diag[3], rhs[3] = {0.0, 0.0, c.stiffness_N_per_m[3]};
  for (int i = 0; i < 3; ++i) diag[i] = c.stiffness_N_per_m[i] + c.stiffness_N_per_m[i + 1] - w * w * c.mass_kg[i];
  // Thomas algorithm; off-diagonals -K_{i+1}.
  double up[3];
  for (int i = 0; i < 3; ++i) {
    const double off = i > 0 ? -c.stiffness_N_per_m[i] : 0.0;
    if (i > 0) {
      diag[i] -= off * up[i - 1];
      rhs[i] -= off * rhs[i - 1];
    }
    up[i] = -c.stiffness_N_per_m[i + 1] / diag[i];
    rhs[i] /= diag[i];
  }
  double y[3];
  y[2] = rhs[2];
  for (int i = 1; i >= 0; --i) y[i] = rhs[i] - up[i] * y[i + 1];
  const double force = c.stiffness_N_per_m[3] * (1.0 - y[2]);
  const double low_frequency_mass = (p.spring.stiffness_N_per_m - force) / (w * w);
  // The w^4 term is 1e-6 of the w^2 term at 1e-3 of the first mode; the
  // subtraction K_rs - F loses about 1e-10 relative of K_rs over w^2 m.
  constexpr double kDynamicStiffnessRel = 1e-3;
  CHECK(spring_moving_mass_kg(p.spring) == Approx(low_frequency_mass).epsilon(kDynamicStiffnessRel));
  CHECK(spring_moving_mass_kg(p.spring) == Approx(0.20764 * p.spring.mass_kg).epsilon(1e-4));  // hand sum, 5 digits

  // Without surge: the lumped share, which the dynamics add to M_f.
  CamFollowerParameters q = p;
  q.spring.surge = false;
  q.spring.irs0_lumped_mass_fraction = 0.5;
  CHECK(spring_moving_mass_kg(q.spring) == 0.5 * q.spring.mass_kg);

  // The rigid cycle's contact force uses that mass: on a flat-faced reading
  // (no friction, no offset) F_v = F_p + K_rs s + m_e a.
  for (bool surge : {true, false}) {
    Case k = with({"analysis=kinematic", "follower.friction_coefficient=0"});
    k.model.spring.surge = surge;
    k.model.spring.irs0_lumped_mass_fraction = 0.5;
    const SimulationResult r = simulate_case(k);
    const double m_e = k.model.follower.roller_mass_kg + k.model.follower.mass_kg + spring_moving_mass_kg(k.model.spring);
    constexpr double kSumAtol = 1e-9;  // N: rounding of three terms near 1000 N
    for (const SystemSample& s : r.cycle) {
      const double demand = r.derived.preload_N + k.model.spring.stiffness_N_per_m * s.lift_m + m_e * s.follower_accel_m_per_s2;
      REQUIRE(std::abs(s.vertical_force_N - std::max(0.0, demand)) <= kSumAtol);
    }
  }
}

namespace {
double mean_upper_dwell_force(const SimulationResult& r, const CamProgram& p) {
  double sum = 0.0;
  int n = 0;
  for (const SystemSample& s : r.cycle) {
    if (p.is_upper_dwell(s.segment)) sum += s.contact_force_N, ++n;
  }
  return sum / n;
}
}  // namespace

TEST_CASE("a work load is in the initial equilibrium", "[system][work_load]") {
  for (bool surge : {true, false}) {
    CamFollowerParameters p = thesis_basic_parameters();
    p.spring.surge = surge;
    p.follower.work_load_N = 100.0;
    const CamFollowerSystem sys(p);
    const std::vector<double> x = sys.initial_state();
    std::vector<double> dx(sys.size());
    sys.rhs(0.0, x, dx);
    // Forces of order 1e3 N balance to rounding (1e-13 N) over masses of
    // 0.01-5 kg: accelerations below 1e-9 m/s^2.
    constexpr double kRestAccel = 1e-9;
    for (std::size_t i = 1; i < sys.degrees_of_freedom(); ++i) {
      CHECK(std::abs(dx[sys.degrees_of_freedom() + i]) <= kRestAccel);
    }
    CHECK(x[3] < 0.0);  // the load pushes the follower towards the cam
  }
}

TEST_CASE("a work-load table of 100 N everywhere is the constant 100 N load", "[system][work_load]") {
  Case constant = with({"follower.work_load_N=100"});
  Case table;
  table.model.follower.work_load_table_deg = {0.0, 90.0, 270.0};
  table.model.follower.work_load_table_N = {100.0, 100.0, 100.0};
  const SimulationResult a = simulate_case(constant), b = simulate_case(table);
  constexpr double kRoundingN = 1e-9;  // N: the same sums, another order
  CHECK(std::abs(*a.criteria.contact_force_rise_max_N - *b.criteria.contact_force_rise_max_N) <= kRoundingN);
  CHECK(std::abs(*a.criteria.contact_force_upper_dwell_max_N - *b.criteria.contact_force_upper_dwell_max_N) <= kRoundingN);
  CHECK(std::abs(*a.criteria.contact_force_return_min_N - *b.criteria.contact_force_return_min_N) <= kRoundingN);
  CHECK(std::abs(*a.criteria.cam_torque_rise_max_N_m - *b.criteria.cam_torque_rise_max_N_m) <= kRoundingN);
}

TEST_CASE("a load on the upper dwell alone raises the force there and little else", "[system][work_load]") {
  const Case base;
  Case loaded;
  loaded.model.program.segments[2].work_load_N = 50.0;  // the upper dwell, 150-210 deg
  const SimulationResult a = simulate_case(base), b = simulate_case(loaded);
  const CamProgram program(base.model.program);
  // On the dwell the follower rests on the cam: the contact carries the
  // load (less the share the spring takes back through the follower's
  // compliance, K_rs / K_eq = 3e-4); the step on and off rings about that.
  constexpr double kDwellMeanN = 1.0;  // ringing of a 50 N step averaged over 60 deg
  CHECK(std::abs(mean_upper_dwell_force(b, program) - mean_upper_dwell_force(a, program) - 50.0) <= kDwellMeanN);
  // The rise is over before the load comes: its maximum changes only by
  // what is left of the previous cycle's ringing after the lower dwell
  // (0.006 N observed).
  constexpr double kCarryOverN = 0.05;
  CHECK(std::abs(*b.criteria.contact_force_rise_max_N - *a.criteria.contact_force_rise_max_N) <= kCarryOverN);
  // The return starts with the ringing of the load's removal.
  constexpr double kReturnRel = 0.05;  // of the 50 N step
  CHECK(std::abs(*b.criteria.contact_force_return_max_N - *a.criteria.contact_force_return_max_N) <= kReturnRel * 50.0 * 2);
}

TEST_CASE("a slow cam's contact force follows the work-load table quasi-statically", "[system][work_load]") {
  Case c = with({"speed_rpm=30", "solver.method=rk45", "cycles=1", "spring.surge=false"});
  c.model.follower.work_load_table_deg = {0.0, 100.0, 200.0, 300.0};
  c.model.follower.work_load_table_N = {0.0, 200.0, -100.0, 50.0};
  const SimulationResult dynamic = simulate_case(c);
  Case rigid = c;
  rigid.analysis = "kinematic";
  const SimulationResult quasi = simulate_case(rigid);
  REQUIRE(dynamic.cycle.size() == quasi.cycle.size());
  // At 30 rpm the inertia terms are 4e-4 of 1500 rpm's and the rigid force
  // (preload, spring, load, inertia, friction) is the contact force, but for
  // the ringing the table's kinks and the friction reversals start (0.71 N
  // observed, 0.1 % of the force).
  constexpr double kQuasiStaticN = 1.0;
  double worst = 0.0;
  for (std::size_t k = 0; k < quasi.cycle.size(); ++k) {
    worst = std::max(worst, std::abs(dynamic.cycle[k].vertical_force_N - quasi.cycle[k].vertical_force_N));
  }
  CHECK(worst <= kQuasiStaticN);
}
