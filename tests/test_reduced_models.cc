// The reduced models (model.kind one_mass, two_mass; docs/model.md section
// 18): the full model converges to each as the links they make rigid
// stiffen, the one-mass residual vibration after a rise is the closed form
// of a single-degree-of-freedom oscillator, and the stiff limit of the full
// model stops before integrating.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "engine/case_keys.h"
#include "engine/run.h"
#include "reference/cam_program.h"
#include "reference/input_error.h"
#include "validation/closed_forms.h"

using namespace coscad;

namespace {

Case with(std::vector<std::string> settings) {
  Case c;
  for (const std::string& s : settings) apply_assignment(c, s);
  return c;
}

struct Difference {
  double force;      // max |F_c full - F_c reduced| / max F_c reduced
  double accel;      // max |a full - a reduced| / max |a reduced|
  double lift_off;   // |first lift-off angle full - reduced| [deg] (0 without flights)
  double duration;   // |first flight duration full - reduced| [deg]
};

Difference difference(const SimulationResult& full, const SimulationResult& reduced) {
  REQUIRE(full.cycle.size() == reduced.cycle.size());
  double df = 0.0, da = 0.0, fmax = 0.0, amax = 0.0;
  for (std::size_t k = 0; k < full.cycle.size(); ++k) {
    const SystemSample &f = full.cycle[k], &r = reduced.cycle[k];
    df = std::max(df, std::abs(f.contact_force_N - r.contact_force_N));
    da = std::max(da, std::abs(f.follower_accel_m_per_s2 - r.follower_accel_m_per_s2));
    fmax = std::max(fmax, r.contact_force_N);
    amax = std::max(amax, std::abs(r.follower_accel_m_per_s2));
  }
  Difference d{df / fmax, da / amax, 0.0, 0.0};
  REQUIRE(full.flights.empty() == reduced.flights.empty());
  if (!reduced.flights.empty()) {
    d.lift_off = std::abs(full.flights[0].lift_off_cam_angle_deg - reduced.flights[0].lift_off_cam_angle_deg);
    d.duration = std::abs(full.flights[0].duration_deg - reduced.flights[0].duration_deg);
  }
  return d;
}

// The full model with the links a reduced model makes rigid `factor` times
// stiffer than the thesis's (K_vs, K_sf, and K_f for one_mass), surge off.
Case stiffened_full(const std::vector<std::string>& common, const std::string& kind, double factor) {
  std::vector<std::string> s = common;
  s.push_back("spring.surge=false");
  s.push_back("camshaft.transverse_stiffness_N_per_m=" + format_number(2.6e9 * factor));
  s.push_back("camshaft.torsional_stiffness_N_m_per_rad=" + format_number(2.26e4 * factor));
  if (kind == "one_mass") s.push_back("follower.stiffness_N_per_m=" + format_number(1.751e8 * factor));
  return with(s);
}

}  // namespace

TEST_CASE("the full model converges to each reduced model as its rigid links stiffen", "[reduced]") {
  // A soft contact (K_h about 2e6 N/m on the base circle) keeps the contact
  // mode well below the stiffened links, so the full model's difference is
  // the links' compliance, O(K_h / K): the errors fall by ten per decade of
  // stiffness. 2600 rpm separates on the rise (one flight), so the flight
  // converges too; 1500 rpm stays in contact.
  for (const char* rpm : {"1500", "2600"}) {
    for (const std::string kind : {"one_mass", "two_mass"}) {
      const std::vector<std::string> common{"cam.contact_eta_m2_per_N=1e-9", std::string("speed_rpm=") + rpm,
                                            "solver.method=dop853", "solver.rtol=1e-10", "solver.atol=1e-14", "cycles=2"};
      std::vector<std::string> r = common;
      r.push_back("model.kind=" + kind);
      const SimulationResult reduced = simulate_case(with(r));
      std::vector<Difference> d;
      for (double factor : {10.0, 100.0, 1000.0}) {
        d.push_back(difference(simulate_case(stiffened_full(common, kind, factor)), reduced));
        INFO(kind << " at " << rpm << " rpm, stiffness x" << factor << ": contact force " << d.back().force
                  << ", follower acceleration " << d.back().accel << ", lift-off " << d.back().lift_off
                  << " deg, flight duration " << d.back().duration << " deg");
        CHECK(true);
      }
      INFO(kind << " at " << rpm << " rpm");
      // First order in the compliance: each decade at least 7 times smaller.
      CHECK(d[1].force < d[0].force / 7.0);
      CHECK(d[2].force < d[1].force / 7.0);
      CHECK(d[2].force < 2e-4);
      CHECK(d[1].accel < d[0].accel / 2.0);
      CHECK(d[1].accel < 2e-3);
      if (std::string(rpm) == "2600") {
        CHECK(d[1].lift_off < d[0].lift_off / 7.0);
        CHECK(d[2].lift_off < d[1].lift_off / 5.0);
        CHECK(d[2].lift_off < 2e-4);
        CHECK(d[2].duration < d[0].duration);
      } else {
        CHECK(reduced.flights.empty());
      }
    }
  }
}

TEST_CASE("one_mass: the residual vibration after a cycloidal rise is the single-dof closed form", "[reduced]") {
  // No damping, no friction, in contact: m y'' = K_c (s - y) - K_rs y with
  // K_c = K_h cos^2(phi), so e = y - kappa s rings after the rise with
  // A = kappa h |sin(pi r)| / (pi r |r^2 - 1|), kappa = K_c / (K_c + K_rs),
  // wn^2 = (K_c + K_rs) / m, r = wn T / (2 pi) (validation/closed_forms.h).
  // K_c varies over the rise with cos^2(phi) and with the profile's
  // curvature (the log of 4.9): a 0.3 m base circle keeps phi under 6 deg,
  // and the closed form takes the upper dwell's K_c, hence the 3 % bound
  // (measured 1.6 %). A soft contact (eta 3.5e-9) puts the rise at r = 2.5
  // natural periods, where the residual is large and far from its zeros.
  const Case c = with({"model.kind=one_mass", "cam.contact_eta_m2_per_N=3.5e-9", "cam.base_circle_diameter_m=0.3", "speed_rpm=1000", "follower.friction_coefficient=0",
                       "spring.damping_ratio=0", "cycles=1", "solver.method=dop853", "solver.rtol=1e-10",
                       "solver.atol=1e-14", "solver.output_step_deg=0.05"});
  const SimulationResult r = simulate_case(c);
  REQUIRE(r.flights.empty());
  const double m = c.model.follower.roller_mass_kg + c.model.follower.mass_kg;
  const double k_rs = c.model.spring.stiffness_N_per_m;
  const double omega = r.derived.omega_rad_per_s;
  const double deg = 180.0 / 3.14159265358979323846;
  // The upper dwell, 150-210 deg: the amplitude sqrt((y''/wn^2)^2 + (y'/wn)^2).
  double amplitude = 0.0, k_c = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < r.cycle.size(); ++k) {
    const SystemSample& s = r.cycle[k];
    const double a = s.cam_angle_rad * deg;
    if (a < 155.0 || a > 205.0) continue;
    k_c = s.contact_stiffness_N_per_m;
    const double wn = std::sqrt((k_c + k_rs) / m);
    const double v = r.states[k * r.state_size + 7];  // y3' of the recorded state
    amplitude += std::hypot(s.follower_accel_m_per_s2 / (wn * wn), v / wn);
    ++n;
  }
  REQUIRE(n > 100);
  amplitude /= static_cast<double>(n);
  const double wn = std::sqrt((k_c + k_rs) / m);
  const double kappa = k_c / (k_c + k_rs);
  const double rise_s = 120.0 / deg / omega;
  const double ratio = wn * rise_s / (2.0 * 3.14159265358979323846);
  const double expected = kappa * c.model.program.lift_m * cycloidal_residual_amplitude(ratio);
  INFO("K_c " << k_c << " N/m, r = " << ratio << ", model " << amplitude << " m, closed form " << expected << " m");
  REQUIRE(ratio > 1.5);
  REQUIRE(ratio < 6.0);
  CHECK(std::abs(amplitude - expected) < 0.03 * expected);
}

TEST_CASE("the reduced models refuse the keys of the parts they leave out", "[reduced]") {
  CHECK_THROWS_WITH(simulate_case(with({"model.kind=one_mass", "camshaft.transverse_stiffness_N_per_m=1e12"})),
                    Catch::Contains("camshaft.transverse_stiffness_N_per_m") && Catch::Contains("model.kind = one_mass") &&
                        Catch::Contains("got 1e+12"));
  CHECK_THROWS_WITH(simulate_case(with({"model.kind=one_mass", "follower.damping_ratio=0.2"})),
                    Catch::Contains("follower.damping_ratio"));
  CHECK_THROWS_WITH(simulate_case(with({"model.kind=two_mass", "spring.surge=false"})),
                    Catch::Contains("spring.surge") && Catch::Contains("massless"));
  // two_mass reads K_f and zeta_f: no refusal.
  CHECK_NOTHROW(check_case(with({"model.kind=two_mass", "follower.damping_ratio=0.2", "cycles=1"})));
}

TEST_CASE("every solver runs the reduced models and they agree", "[reduced]") {
  for (const std::string kind : {"one_mass", "two_mass"}) {
    std::vector<double> fmax;
    for (const char* method : {"rk4", "rk45", "dop853", "cvode"}) {
      const SimulationResult r =
          simulate_case(with({"model.kind=" + kind, std::string("solver.method=") + method}));
      REQUIRE(r.state_size == 8);
      REQUIRE(r.criteria.contact_force_max_N);
      fmax.push_back(r.criteria.contact_force_max_N->value);
      CHECK(r.criteria.speed_variation_pct == 0.0);
      // A run that starts at rest (dx/dt = 0) must still step through the
      // cycles: CVODE once took three steps over the whole run.
      CHECK(r.stats.steps > 1000);
    }
    INFO(kind << ": rk4 " << fmax[0] << ", rk45 " << fmax[1] << ", dop853 " << fmax[2] << ", cvode " << fmax[3]);
    for (double f : fmax) CHECK(std::abs(f - fmax[2]) < 2e-3 * fmax[2]);
  }
}

TEST_CASE("the stiff limit stops at once, naming the undamped mode and what to set", "[reduced]") {
  const Case c = with({"camshaft.transverse_damping_N_s_per_m=0", "camshaft.torsional_damping_N_m_s_per_rad=0",
                       "camshaft.bearing_damping_N_m_s_per_rad=0", "follower.damping_ratio=0", "spring.damping_ratio=0",
                       "camshaft.transverse_stiffness_N_per_m=1e13", "camshaft.torsional_stiffness_N_m_per_rad=1e10",
                       "follower.stiffness_N_per_m=1e13", "follower.roller_mass_kg=1e-6", "solver.method=dop853"});
  for (const char* method : {"dop853", "rk45"}) {
    Case m = c;
    apply_assignment(m, std::string("solver.method=") + method);
    const auto start = std::chrono::steady_clock::now();
    CHECK_THROWS_WITH(simulate_case(m), Catch::Contains("roller's mode") && Catch::Contains("undamped") &&
                                            Catch::Contains("follower.damping_ratio") &&
                                            Catch::Contains("solver.method = cvode"));
    // Before integrating: no step is taken (a latency bound, not a benchmark).
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 2.0);
  }
  // With the roller's damping back the same case runs.
  Case damped = c;
  apply_assignment(damped, "follower.damping_ratio=0.1");
  apply_assignment(damped, "follower.roller_mass_kg=0.02276");
  apply_assignment(damped, "cycles=1");
  CHECK_NOTHROW(simulate_case(damped));
}
