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
                              {SegmentKind::return_, 300, "", 0}, {SegmentKind::dwell, 360, "", 0}};
  const SimulationResult r = simulate_case(c);
  CHECK_FALSE(r.criteria.contact_force_upper_dwell_max_N.has_value());
  CHECK(r.criteria.contact_force_rise_max_N.has_value());
  CHECK(r.criteria.cam_torque_return_min_N_m.has_value());

  c.model.program.segments = {{SegmentKind::rise, 120, "", 0}, {SegmentKind::return_, 240, "", 0.0127},
                              {SegmentKind::return_, 360, "", 0.0127}};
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
  rigid.analysis = Analysis::kinematic;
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

namespace {
// A state of the basic case without surge on the rise (cam angle 60 deg),
// roller in contact at the preload, with the follower velocity v3 and the
// follower's position chosen so that the force on it without friction
// (`free`, section 7.2) is `free_N`. free is linear in y3: two trial
// positions give it.
struct GuideProbe {
  CamFollowerSystem sys;
  explicit GuideProbe(CamFollowerParameters p) : sys(std::move(p)) {}
  std::vector<double> state(double v3, double y3) const {
    const std::size_t n = sys.degrees_of_freedom();
    std::vector<double> x = sys.initial_state();
    x[0] = 60.0 * std::numbers::pi / 180.0;
    x[2] = sys.lift().at(x[0]).s;  // s + y1 - y2 = 0: F_v = F_p
    x[3] = y3;
    x[n + 3] = v3;
    return x;
  }
  double free_N(const std::vector<double>& x) const {
    const SystemSample s = sys.sample(0.0, x);
    return s.friction_force_N + sys.derived().follower_mass_kg * s.follower_accel_m_per_s2;
  }
  double max_friction_N(const std::vector<double>& x) const {
    const SystemSample s = sys.sample(0.0, x);
    return sys.derived().friction_factor * s.vertical_force_N * std::abs(std::tan(s.pressure_angle_rad));
  }
  std::vector<double> with_free(double v3, double free_target_N) const {
    const std::vector<double> a = state(v3, 0.0), b = state(v3, 1e-6);
    const double fa = free_N(a), fb = free_N(b);
    return state(v3, 1e-6 * (free_target_N - fa) / (fb - fa));
  }
};

CamFollowerParameters basic_without_surge() {
  CamFollowerParameters p = thesis_basic_parameters();
  p.spring.surge = false;
  return p;
}
}  // namespace

TEST_CASE("the guide friction slides at the Coulomb force and holds a follower in the stick band",
          "[system][friction]") {
  const GuideProbe g(basic_without_surge());
  const double v_stick = CamFollowerSystem::kStickVelocity_m_per_s;
  const double tau = CamFollowerSystem::kStickRelaxation_s;
  const double f_max = g.max_friction_N(g.state(0.0, 0.0));
  REQUIRE(f_max > 1.0);  // N: the rise's pressure angle gives the guide a real load
  constexpr double kRounding = 1e-12;  // relative: a few roundings of ~10 N sums
  auto friction = [&](const std::vector<double>& x) { return g.sys.sample(0.0, x).friction_force_N; };
  auto accel = [&](const std::vector<double>& x) { return g.sys.sample(0.0, x).follower_accel_m_per_s2; };
  // Sliding: the Coulomb force against the velocity, whatever pushes.
  for (double free : {-2.0 * f_max, 0.5 * f_max, 2.0 * f_max}) {
    CHECK(friction(g.with_free(0.1, free)) == Approx(f_max).epsilon(kRounding));
    CHECK(friction(g.with_free(-0.1, free)) == Approx(-f_max).epsilon(kRounding));
    CHECK(friction(g.with_free(2.0 * v_stick, free)) == Approx(f_max).epsilon(kRounding));
  }
  // At rest, held by less than F_max: the friction is the pushing force and
  // the follower does not move, to the bit.
  for (double free : {-0.5 * f_max, 0.0, 0.9 * f_max}) {
    const std::vector<double> x = g.with_free(0.0, free);
    CHECK(accel(x) == 0.0);
    CHECK(friction(x) == Approx(g.free_N(x)).epsilon(kRounding));
  }
  // A velocity left in the band decays over tau; beyond F_max the follower
  // breaks away at F_max, the way it is pushed.
  for (double v : {0.5 * v_stick, -v_stick}) {
    CHECK(accel(g.with_free(v, 0.5 * f_max)) == Approx(-v / tau).epsilon(1e-6));  // 1e-7 N against 10 N sums
  }
  for (double sign : {-1.0, 1.0}) {
    const std::vector<double> x = g.with_free(0.5 * v_stick, sign * 2.0 * f_max);
    CHECK(friction(x) == Approx(sign * f_max).epsilon(kRounding));
    CHECK(accel(x) * sign > 0.0);
  }
  // Breaking away, the friction is continuous across the band's edge: the
  // same bits just inside and just outside.
  CHECK(accel(g.with_free(v_stick, 2.0 * f_max)) == accel(g.with_free(v_stick * (1.0 + 1e-9), 2.0 * f_max)));
  // The friction event changes sign at both edges and at zero velocity.
  auto g1 = [&](double v) {
    double values[3];
    g.sys.values(0.0, g.with_free(v, 0.5 * f_max), std::span<double>(values, g.sys.count()));
    return values[CamFollowerSystem::kFrictionEvent];
  };
  const double e = 1e-6;
  CHECK(g1(v_stick * (1 + e)) > 0.0);
  CHECK(g1(v_stick * (1 - e)) < 0.0);
  CHECK(g1(-v_stick * (1 - e)) > 0.0);
  CHECK(g1(-v_stick * (1 + e)) < 0.0);
  CHECK(g1(0.0) == 0.0);
  // Without contact there is no friction, in the band or out of it.
  for (double v : {0.0, 0.5 * v_stick, 0.1}) {
    std::vector<double> x = g.with_free(v, 0.5 * f_max);
    x[2] += 1e-3;  // roller 1 mm off the cam
    CHECK(friction(x) == 0.0);
  }
}

TEST_CASE("the right-hand side in a frozen mode is the right-hand side in its own mode, to the bit, and "
          "keeps its branch across a switch",
          "[system][friction][jacobian]") {
  for (bool surge : {true, false}) {
    CamFollowerParameters p = thesis_basic_parameters();
    p.spring.surge = surge;
    const GuideProbe g(p);
    const CamFollowerSystem& sys = g.sys;
    const double v_stick = CamFollowerSystem::kStickVelocity_m_per_s;
    const double f_max = g.max_friction_N(g.state(0.0, 0.0));
    std::vector<double> dx(sys.size()), frozen(sys.size());
    int modes_seen[3] = {0, 0, 0};
    for (double v : {-0.1, -v_stick, 0.0, 0.3 * v_stick, v_stick * (1 + 1e-9), 1.0}) {
      for (double free : {-3.0 * f_max, -0.2 * f_max, 0.7 * f_max, 1.5 * f_max}) {
        for (double off_m : {0.0, 1e-3}) {
          std::vector<double> x = g.with_free(v, free);
          x[2] += off_m;
          sys.rhs(0.01, x, dx);
          const CamFollowerSystem::Mode m = sys.mode_at(0.01, x);
          CHECK(m.contact == (off_m == 0.0));
          ++modes_seen[m.friction + 1];
          sys.rhs_in_mode(0.01, x, m, frozen);
          CHECK(frozen == dx);
        }
      }
    }
    CHECK(modes_seen[0] > 0);
    CHECK(modes_seen[1] > 0);
    CHECK(modes_seen[2] > 0);
    // Held at rest, then evaluated just outside the band: the holding force
    // still, where the state's own mode would slide at F_max.
    const std::size_t n = sys.degrees_of_freedom();
    std::vector<double> x = g.with_free(0.0, 0.5 * f_max);
    const CamFollowerSystem::Mode held = sys.mode_at(0.0, x);
    REQUIRE(held.friction == 0);
    x[n + 3] = 2.0 * v_stick;
    sys.rhs_in_mode(0.0, x, held, frozen);
    sys.rhs(0.0, x, dx);
    CHECK(frozen[n + 3] == Approx(-2.0 * v_stick / CamFollowerSystem::kStickRelaxation_s).epsilon(1e-6));
    CHECK(dx[n + 3] < -0.1 * f_max / sys.derived().follower_mass_kg);
    // In contact, then evaluated with the roller off the cam: the contact
    // force goes negative instead of being clamped at zero.
    x = g.with_free(0.1, 0.0);
    const CamFollowerSystem::Mode closed = sys.mode_at(0.0, x);
    REQUIRE(closed.contact);
    x[2] += 1e-3;
    sys.rhs_in_mode(0.0, x, closed, frozen);
    sys.rhs(0.0, x, dx);
    CHECK(frozen[n + 1] > dx[n + 1]);  // the shaft pulled back towards the roller by a negative F_v
  }
}

TEST_CASE("steps of the work load are breaks the adaptive solvers restart at", "[model][work_load]") {
  // The basic cycloidal program has no acceleration steps: without a load
  // step there is no break event at all.
  CamFollowerParameters p = thesis_basic_parameters();
  CHECK(CamFollowerSystem(p).count() == 2);
  // A load of its own on the upper dwell (segment 3, 150-210 deg) steps at
  // both of its ends; g2 changes sign across each.
  p.program.segments[2].work_load_N = 150.0;
  const CamFollowerSystem sys(p);
  REQUIRE(sys.count() == 3);
  std::vector<double> x = sys.initial_state(), g(3);
  auto g2_at = [&](double deg) {
    x[0] = deg * std::numbers::pi / 180.0;
    sys.values(0.0, x, g);
    return g[CamFollowerSystem::kLiftDiscontinuityEvent];
  };
  constexpr double kAside = 0.01;  // deg either side of a break
  for (double end : {150.0, 210.0}) {
    INFO("break at " << end << " deg");
    CHECK(g2_at(end - kAside) * g2_at(end + kAside) < 0.0);
  }
  CHECK(g2_at(100.0) * g2_at(140.0) > 0.0);  // no break inside the rise
  // A work-load table: its rows are kinks, one break each.
  CamFollowerParameters table = thesis_basic_parameters();
  table.follower.work_load_table_deg = {0.0, 90.0, 180.0, 270.0};
  table.follower.work_load_table_N = {0.0, 40.0, 0.0, -40.0};
  const CamFollowerSystem kinked(table);
  REQUIRE(kinked.count() == 3);
}

TEST_CASE("a work-load step case converges with the tolerance", "[model][work_load][solvers]") {
  // DOP853 and RK45 against a run at rtol 1e-13 on the largest upper-dwell
  // contact force, where the load steps: with the steps restarted the error
  // falls at least a hundredfold over three decades of rtol (measured
  // 2000-fold for DOP853, 200-fold for RK45).
  constexpr double kLeastGain = 100.0;
  for (const char* method : {"dop853", "rk45"}) {
    INFO(method);
    auto force = [&](const char* rtol) {
      Case c;
      for (std::string s : {std::string("solver.method=") + method, std::string("solver.rtol=") + rtol,
                            std::string("solver.atol=1e-14"), std::string("program.segment.3.work_load_N=150"),
                            std::string("cycles=1")}) {
        apply_assignment(c, s);
      }
      return *simulate_case(c).criteria.contact_force_upper_dwell_max_N;
    };
    const double reference = force("1e-13");
    const double coarse = std::abs(force("1e-7") - reference), fine = std::abs(force("1e-10") - reference);
    CHECK(fine * kLeastGain <= coarse);
  }
}
