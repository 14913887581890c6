// The numbers a designer reads (docs/model.md sections 11.3, 12, 12.2, 12.3
// and 13.3): SVAJ against the cycloidal law's closed forms, the Hertz
// contact stress sample by sample against its closed form, the spring
// margin against the equations of motion and the rigid follower's jump
// speed, the whole-cycle force extremes, the trace CSV's new columns and
// the allowable-stress warning.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "engine/case_file.h"
#include "engine/case_keys.h"
#include "engine/run.h"
#include "engine/trace_csv.h"
#include "reference/input_error.h"
#include "reference/rigid_kinematics.h"
#include "reference/theoretical_characteristics.h"

using namespace coscad;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

Case with(std::initializer_list<const char*> settings) {
  Case c;
  for (const char* s : settings) apply_assignment(c, s);
  return c;
}

// The basic data's program (docs/model.md section 3): dwell 0-30, cycloidal
// rise 30-150, dwell 150-210, cycloidal return 210-330, dwell 330-360 deg,
// h = 0.0254 m. The cycloidal law s = h (u - sin(2 pi u) / (2 pi)) and its
// derivatives in theta, typed from the law (not from the code).
struct Lift {
  double s, ds, d2s, d3s;
};
constexpr double kH = 0.0254;
constexpr double kBeta = 120.0 * kDeg;
Lift cycloidal_program(double theta) {
  const double deg = std::fmod(theta / kDeg + 360.0, 360.0);
  auto stroke = [](double u, double sign, double level) {
    const double c = 2.0 * kPi;
    return Lift{level + sign * kH * (u - std::sin(c * u) / c), sign * kH / kBeta * (1.0 - std::cos(c * u)),
                sign * kH / (kBeta * kBeta) * c * std::sin(c * u),
                sign * kH / (kBeta * kBeta * kBeta) * c * c * std::cos(c * u)};
  };
  if (deg < 30.0) return {0.0, 0.0, 0.0, 0.0};
  if (deg < 150.0) return stroke((deg - 30.0) / 120.0, 1.0, 0.0);
  if (deg < 210.0) return {kH, 0.0, 0.0, 0.0};
  if (deg < 330.0) return stroke((deg - 210.0) / 120.0, -1.0, kH);
  return {0.0, 0.0, 0.0, 0.0};
}

// Hertz line contact, p = 2 F / (pi b l) with the half-width
// b = sqrt(4 F R 2 eta / (pi l)) (a textbook form of the one the code uses),
// R of the roller and the cam profile, whose radius is that of the pitch
// curve r = R0 + s in polar form (radial follower, e = 0) less R_r.
double hertz_by_half_width(double force_N, double lift_s, double ds, double d2s) {
  constexpr double kR0 = 0.0381 + 0.009525, kRr = 0.009525, kL = 0.00635, kEta = 4.40e-12;
  const double r = kR0 + lift_s;
  const double rho = std::pow(r * r + ds * ds, 1.5) / (r * r + 2.0 * ds * ds - r * d2s);
  const double rc = rho - kRr;
  const double big_r = 1.0 / (1.0 / kRr + 1.0 / rc);
  const double b = std::sqrt(4.0 * force_N * big_r * 2.0 * kEta / (kPi * kL));
  return 2.0 * force_N / (kPi * b * kL);
}

double wrapped_deg(double theta) { return wrap_angle(theta) / kDeg; }

}  // namespace

TEST_CASE("theory's SVAJ per segment is the cycloidal law's closed form", "[designer]") {
  const CamFollowerSystem sys(thesis_basic_parameters());
  const double w = sys.derived().omega_rad_per_s;
  const std::vector<SegmentExtrema> e = segment_extrema(sys);
  REQUIRE(e.size() == 5);
  // Closed forms of the cycloidal rise: v max 2 h w / beta at mid-stroke;
  // a = +-2 pi h w^2 / beta^2 at u = 1/4, 3/4; j = +-4 pi^2 h w^3 / beta^3
  // at u = 0 (and 1) and u = 1/2. The grid hits those u exactly.
  const double v = 2.0 * kH * w / kBeta;
  const double a = 2.0 * kPi * kH * w * w / (kBeta * kBeta);
  const double j = 4.0 * kPi * kPi * kH * w * w * w / (kBeta * kBeta * kBeta);
  constexpr double kRoundingRtol = 1e-12;  // a few ulp of the law and its scaling
  constexpr double kAngleAtol = 1e-9;      // deg: angles are rounded to 1e-9 deg
  const SegmentExtrema& rise = e[1];
  CHECK(rise.kind == SegmentKind::rise);
  CHECK(rise.start_deg == 30.0);
  CHECK(rise.end_deg == 150.0);
  CHECK(rise.lift_m.max.value == Approx(kH).epsilon(kRoundingRtol));
  CHECK(rise.lift_m.max.cam_angle_deg == Approx(150.0).margin(kAngleAtol));
  CHECK(rise.velocity_m_per_s.max.value == Approx(v).epsilon(kRoundingRtol));
  CHECK(rise.velocity_m_per_s.max.cam_angle_deg == Approx(90.0).margin(kAngleAtol));
  CHECK(rise.acceleration_m_per_s2.max.value == Approx(a).epsilon(kRoundingRtol));
  CHECK(rise.acceleration_m_per_s2.max.cam_angle_deg == Approx(60.0).margin(kAngleAtol));
  CHECK(rise.acceleration_m_per_s2.min.value == Approx(-a).epsilon(kRoundingRtol));
  CHECK(rise.acceleration_m_per_s2.min.cam_angle_deg == Approx(120.0).margin(kAngleAtol));
  CHECK(rise.jerk_m_per_s3.max.value == Approx(j).epsilon(kRoundingRtol));
  CHECK(rise.jerk_m_per_s3.max.cam_angle_deg == Approx(30.0).margin(kAngleAtol));
  CHECK(rise.jerk_m_per_s3.min.value == Approx(-j).epsilon(kRoundingRtol));
  CHECK(rise.jerk_m_per_s3.min.cam_angle_deg == Approx(90.0).margin(kAngleAtol));
  // The return mirrors it: its velocity is negative, the jerk's minimum at
  // its start (the one-sided value, not the dwell's 0).
  const SegmentExtrema& ret = e[3];
  CHECK(ret.kind == SegmentKind::return_);
  CHECK(ret.velocity_m_per_s.min.value == Approx(-v).epsilon(kRoundingRtol));
  CHECK(ret.velocity_m_per_s.max.value == 0.0);
  CHECK(ret.jerk_m_per_s3.min.value == Approx(-j).epsilon(kRoundingRtol));
  CHECK(ret.jerk_m_per_s3.min.cam_angle_deg == Approx(210.0).margin(kAngleAtol));
  // A dwell holds its level with every derivative zero.
  CHECK(e[2].lift_m.min.value == Approx(kH).epsilon(kRoundingRtol));
  CHECK(e[2].jerk_m_per_s3.max.value == 0.0);
  // Table 6.1's style maximum of |jerk| over the cycle.
  CHECK(theoretical_maxima(sys).jerk_m_per_s3 == Approx(j).epsilon(kRoundingRtol));
}

TEST_CASE("contact stress is the Hertz line-contact closed form, sample by sample", "[designer]") {
  // docs/model.md section 12.2: p = sqrt(F_c / (2 eta pi l R)); here against
  // 2 F / (pi b l) with the curvature of the cycloidal pitch curve in polar
  // form, at each sample's machined lift (the ideal program: no lift error).
  constexpr double kFormRtol = 1e-9;  // two forms of one expression, the curvature typed independently
  for (const char* method : {"solver.method=rk4", "solver.method=rk45"}) {
    INFO(method);
    const SimulationResult r = simulate_case(with({method}));
    REQUIRE(r.cycle.size() == 3600);
    for (const SystemSample& s : r.cycle) {
      const Lift l = cycloidal_program(s.cam_angle_rad);
      const double want = hertz_by_half_width(s.contact_force_N, l.s, l.ds, l.d2s);
      INFO("cam angle " << wrapped_deg(s.cam_angle_rad) << " deg");
      REQUIRE(s.contact_stress_Pa == Approx(want).epsilon(kFormRtol));
    }
    // The criterion is the largest sample, with its angle.
    const auto top = std::max_element(r.cycle.begin(), r.cycle.end(), [](const auto& a, const auto& b) {
      return a.contact_stress_Pa < b.contact_stress_Pa;
    });
    REQUIRE(r.criteria.contact_stress_max_Pa);
    CHECK(r.criteria.contact_stress_max_Pa->value == top->contact_stress_Pa);
    CHECK(r.criteria.contact_stress_max_Pa->cam_angle_deg == wrapped_deg(top->cam_angle_rad));
  }
  // Theory: at the preload on the base circle (R_c = R_b, F_c = F_p, e = 0).
  const CamFollowerSystem sys(thesis_basic_parameters());
  const RigidFollowerMargins m = rigid_follower_margins(sys);
  CHECK(m.contact_stress_preload_Pa ==
        Approx(hertz_by_half_width(sys.derived().preload_N, 0.0, 0.0, 0.0)).epsilon(kFormRtol));
}

TEST_CASE("theory and simulate give the theoretical velocity and jerk of the sample's angle", "[designer]") {
  const SimulationResult r = simulate_case(with({}));
  const double w = r.derived.omega_rad_per_s;
  constexpr double kRoundingRtol = 1e-9;  // the law at theta_c typed independently, scaled by w^k
  constexpr double kVelocityAtol = 1e-12;  // m/s: rounding near a zero of the velocity
  constexpr double kJerkAtol = 1e-6;       // m/s^3: rounding near a zero of the jerk (peak 4.2e5)
  for (const SystemSample& s : r.cycle) {
    const Lift l = cycloidal_program(s.cam_angle_rad);
    INFO("cam angle " << wrapped_deg(s.cam_angle_rad) << " deg");
    REQUIRE(s.theoretical_velocity_m_per_s == Approx(l.ds * w).epsilon(kRoundingRtol).margin(kVelocityAtol));
    REQUIRE(s.theoretical_jerk_m_per_s3 == Approx(l.d3s * w * w * w).epsilon(kRoundingRtol).margin(kJerkAtol));
  }
}

TEST_CASE("whole-cycle contact force extremes bound the sign-split criteria", "[designer]") {
  // docs/model.md section 12: max and min F_c over every sample, with the
  // cam angle of that sample, beside the criteria split by sign of a_th.
  for (const char* file : {"", "mixed_program.toml"}) {
    INFO(file);
    Case c;
    if (*file) load_case_file(c, std::string(COSCAD_DATA_DIR) + "/cases/" + file);
    const SimulationResult r = simulate_case(c);
    double hi = -1e300, lo = 1e300, hi_deg = 0.0, lo_deg = 0.0;
    for (const SystemSample& s : r.cycle) {
      if (s.contact_force_N > hi) hi = s.contact_force_N, hi_deg = wrapped_deg(s.cam_angle_rad);
      if (s.contact_force_N < lo) lo = s.contact_force_N, lo_deg = wrapped_deg(s.cam_angle_rad);
    }
    const Criteria& k = r.criteria;
    REQUIRE(k.contact_force_max_N);
    REQUIRE(k.contact_force_min_N);
    CHECK(k.contact_force_max_N->value == hi);
    CHECK(k.contact_force_max_N->cam_angle_deg == hi_deg);
    CHECK(k.contact_force_min_N->value == lo);
    CHECK(k.contact_force_min_N->cam_angle_deg == lo_deg);
    for (const std::optional<double>& split :
         {k.contact_force_rise_max_N, k.contact_force_rise_min_N, k.contact_force_upper_dwell_max_N,
          k.contact_force_return_max_N, k.contact_force_return_min_N}) {
      if (!split) continue;
      CHECK(*split <= hi);
      CHECK(*split >= lo);
    }
  }
}

TEST_CASE("the spring margin's forces satisfy the equations of motion", "[designer]") {
  // docs/model.md section 12.3: S = F_p + the spring's force on the
  // follower, from the state (the chain's last spring with surge, K_rs and
  // C_rs without); Q = -(M_r y2'' + M_f y3'' + F_w) from the accelerations;
  // the roller's and the follower's equations give S - Q = F_v - F_cb.
  // Rounding: terms of ~1e3 N, products of accelerations by masses.
  constexpr double kBalanceAtol = 1e-8;  // N
  for (bool surge : {true, false}) {
    for (const char* speed : {"speed_rpm=1500", "speed_rpm=2600"}) {
      INFO("surge " << surge << ", " << speed);
      const SimulationResult r =
          simulate_case(with({speed, surge ? "spring.surge=true" : "spring.surge=false", "follower.work_load_N=20"}));
      const std::size_t n = r.state_size, dof = n / 2;
      const SpringChain& chain = r.derived.chain;
      const double krs = r.resolved.model.spring.stiffness_N_per_m;
      bool flew = false;
      for (std::size_t k = 0; k < r.cycle.size(); ++k) {
        const SystemSample& s = r.cycle[k];
        const double* x = r.states.data() + k * n;
        const double spring = surge ? chain.stiffness_N_per_m[3] * (x[3] - x[4]) +
                                          chain.damping_N_s_per_m[3] * (x[dof + 3] - x[dof + 4])
                                    : krs * x[3] + chain.total_damping_N_s_per_m * x[dof + 3];
        INFO("cam angle " << wrapped_deg(s.cam_angle_rad) << " deg");
        REQUIRE(s.spring_force_N == Approx(r.derived.preload_N + spring).margin(kBalanceAtol));
        REQUIRE(s.spring_force_N - s.spring_required_force_N ==
                Approx(s.vertical_force_N - s.friction_force_N).margin(kBalanceAtol));
        // In a flight (F_v = 0) the spring holds the follower exactly:
        // margin 1; in contact and sliding, F_v (1 - C_cb |tan phi| sgn) > 0
        // puts it above 1.
        if (s.vertical_force_N == 0.0) {
          flew = true;
          REQUIRE(s.spring_margin());
          REQUIRE(*s.spring_margin() == Approx(1.0).margin(kBalanceAtol / s.spring_required_force_N));
        } else if (const std::optional<double> m = s.spring_margin()) {
          REQUIRE(*m > 1.0 - kBalanceAtol / s.spring_required_force_N);
        }
      }
      // 2600 rpm jumps with and without surge; 1500 does not.
      CHECK(flew == (std::string(speed) == "speed_rpm=2600"));
      REQUIRE(r.criteria.spring_margin_min);
      // A flight's margin is 1 to the balance's rounding over Q (~1e2 N).
      constexpr double kFlightMarginAtol = 1e-9;
      if (flew) CHECK(r.criteria.spring_margin_min->value == Approx(1.0).margin(kFlightMarginAtol));
      else CHECK(r.criteria.spring_margin_min->value > 1.0);
    }
  }
}

TEST_CASE("the rigid follower's spring margin falls as 1/w^2 and is 1 at the rigid jump speed", "[designer]") {
  // docs/model.md section 12.3: without a work load, Q = -m_e s'' w^2, so
  // the smallest S/Q over the cycle is w_j^2 / w^2, w_j the speed at which a
  // rigid follower would first leave the cam:
  //   w_j^2 = min over s'' < 0 of (F_p + K_rs s) / (-m_e s''),
  // evaluated here on theory's 0.01 degree grid with the law typed above
  // and m_e = M_r + M_f + 0.20764 M_rs (docs/model.md section 10, to 5 figures).
  const CamFollowerParameters p = thesis_basic_parameters();
  const double fp = CamFollowerSystem(p).derived().preload_N;
  const double m_e = p.follower.roller_mass_kg + p.follower.mass_kg + 0.20764 * p.spring.mass_kg;
  double wj2 = 1e300, at_deg = 0.0;
  for (int k = 0; k < 36000; ++k) {
    const Lift l = cycloidal_program(k * 0.01 * kDeg);
    if (!(l.d2s < 0.0)) continue;
    const double x = (fp + p.spring.stiffness_N_per_m * l.s) / (-m_e * l.d2s);
    if (x < wj2) wj2 = x, at_deg = k * 0.01;
  }
  constexpr double kMassRtol = 2e-5;  // m_e's share of M_rs quoted to 5 figures
  constexpr double kGridAngleAtol = 1e-9;  // deg: both take the same 0.01 degree grid point
  for (double rpm : {1500.0, 3000.0, 4500.0}) {
    CamFollowerParameters q = p;
    q.speed_rpm = rpm;
    const CamFollowerSystem sys(q);
    const double w = sys.derived().omega_rad_per_s;
    const RigidFollowerMargins m = rigid_follower_margins(sys);
    REQUIRE(m.spring_margin_min);
    INFO(rpm << " rpm");
    CHECK(m.spring_margin_min->value == Approx(wj2 / (w * w)).epsilon(kMassRtol));
    CHECK(m.spring_margin_min->cam_angle_deg == Approx(at_deg).margin(kGridAngleAtol));
  }
  // The kinematic analysis jumps exactly where the margin is below 1.
  const SimulationResult fast = simulate_case(with({"analysis=kinematic", "speed_rpm=4500"}));
  std::size_t below = 0;
  for (const SystemSample& s : fast.cycle) {
    const std::optional<double> m = s.spring_margin();
    INFO("cam angle " << wrapped_deg(s.cam_angle_rad) << " deg");
    CHECK((m && *m < 1.0) == (s.vertical_force_N == 0.0));
    below += m && *m < 1.0;
  }
  CHECK(below > 0);
}

TEST_CASE("the trace CSV appends the designer's columns, the margin empty where Q <= 0", "[designer]") {
  const SimulationResult r = simulate_case(with({}));
  const std::string csv = trace_csv(r);
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  const std::string tail =
      ",drive_angle_deg,theoretical_lift_m,theoretical_velocity_m_per_s,theoretical_jerk_m_per_s3,contact_stress_Pa,"
      "spring_force_N,spring_required_force_N,spring_margin";
  REQUIRE(header.size() > tail.size());
  CHECK(header.substr(header.size() - tail.size()) == tail);
  std::size_t k = 0, empty = 0;
  for (std::string line; std::getline(in, line); ++k) {
    REQUIRE(k < r.cycle.size());
    const std::string last = line.substr(line.rfind(',') + 1);
    const std::optional<double> m = r.cycle[k].spring_margin();
    CHECK(last.empty() == !m.has_value());
    if (m) CHECK(std::stod(last) == *m);
    empty += last.empty();
  }
  CHECK(k == r.cycle.size());
  CHECK(empty > 0);  // the rise's first half and the return's second: inertia presses the follower on
}

TEST_CASE("an allowable contact stress warns with the stress, its angle and the allowable", "[designer]") {
  const SimulationResult base = simulate_case(with({}));
  REQUIRE(base.criteria.contact_stress_max_Pa);
  const double top = base.criteria.contact_stress_max_Pa->value;
  auto stress_warnings = [](const std::vector<std::string>& w) {
    return std::count_if(w.begin(), w.end(),
                         [](const std::string& s) { return s.find("cam.contact_allowable_stress_Pa") != std::string::npos; });
  };
  CHECK(stress_warnings(base.warnings) == 0);
  Case low = with({"cam.contact_allowable_stress_Pa=5e8"});
  const SimulationResult over = simulate_case(low);
  REQUIRE(stress_warnings(over.warnings) == 1);
  char expected[96];
  std::snprintf(expected, sizeof expected, "contact stress %.4g Pa at cam angle %.2f deg exceeds", top,
                base.criteria.contact_stress_max_Pa->cam_angle_deg);
  CHECK(over.warnings.back().rfind(expected, 0) == 0);
  CHECK(over.warnings.back().find("= 5e+08 Pa") != std::string::npos);
  // The same stress as without the key: a warning, not a change of the model.
  CHECK(over.criteria.contact_stress_max_Pa->value == top);
  CHECK(stress_warnings(simulate_case(with({"cam.contact_allowable_stress_Pa=2e9"})).warnings) == 0);
  CHECK(stress_warnings(theory_case(low).geometry.warnings) == 1);
  // Bad input names the key, the range and unit, and the value.
  Case c;
  try {
    apply_assignment(c, "cam.contact_allowable_stress_Pa=-1");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == "--set: cam.contact_allowable_stress_Pa: expected a number in (0, 1e+12] Pa (a warning "
                                   "where the Hertz contact stress exceeds it), got -1");
  }
}
