// CVODE behind the system interface: accuracy against a closed form for
// BDF and Adams, output on a grid via CVodeGetDky, event location on the
// analytic lift-off case shared with the RK45 tests, and bad settings and
// failures reported with the setting, time and state.
#include <catch2/catch.hpp>

#include "tests/tolerance_limit_checks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <numbers>
#include <vector>

#include "engine/case_keys.h"
#include "engine/run.h"
#include "reference/cam_follower_system.h"
#include "solvers/cvode_integrator.h"
#include "solvers/rk45_integrator.h"
#include "validation/liftoff_platform.h"

using namespace coscad;

namespace {

constexpr double kPi = std::numbers::pi;

struct Oscillator {
  std::size_t size() const { return 2; }
  void rhs(double, std::span<const double> x, std::span<double> dx) const {
    dx[0] = x[1];
    dx[1] = -x[0];
  }
};

struct NoEventsHere {
  std::size_t count() const { return 0; }
  void values(double, std::span<const double>, std::span<double>) const {}
};

double oscillator_error(CvodeMethod method, double rtol) {
  CvodeOptions o;
  o.method = method;
  o.rtol = rtol;
  o.atol = rtol * 1e-3;
  std::vector<double> x{1.0, 0.0};
  const std::vector<double> grid = uniform_grid(0.0, 4.0 * kPi / 100.0, 100);
  const double t_end = grid.back();  // two periods, to the grid's rounding
  double worst = 0.0;
  CvodeIntegrator(o).integrate(
      Oscillator{}, x, 0.0, t_end, grid,
      [&](double t, std::span<const double> xt) { worst = std::max(worst, std::abs(xt[0] - std::cos(t))); },
      NoEventsHere{}, [](double, std::span<double>, std::size_t, int) {});
  return worst;
}

}  // namespace

TEST_CASE("CVODE BDF and Adams reach the closed form and tighten with the tolerance", "[cvode]") {
  // Global error of a multistep code is a modest multiple of rtol over two
  // periods; 1e3 rtol bounds it for both methods at these tolerances.
  constexpr double kGlobalErrorPerRtol = 1e3;
  for (CvodeMethod m : {CvodeMethod::bdf, CvodeMethod::adams}) {
    const double loose = oscillator_error(m, 1e-5);
    const double tight = oscillator_error(m, 1e-9);
    INFO("method " << static_cast<int>(m) << ": error " << loose << " at 1e-5, " << tight << " at 1e-9");
    CHECK(loose <= kGlobalErrorPerRtol * 1e-5);
    CHECK(tight <= kGlobalErrorPerRtol * 1e-9);
    CHECK(tight < loose / 100.0);  // four decades of tolerance buy at least two of error
  }
}

TEST_CASE("CVODE locates the lift-off of a mass on a vibrating platform within 1e-9 s", "[cvode][events]") {
  // The same analytic case as tests/test_rk45.cc (validation/liftoff_platform.h):
  // N = m (g - W^2 z) with z = A sin(W t) falls through zero at
  // t* = asin(g / (A W^2)) / W.
  constexpr double kEventTimeTol = 1e-9;  // 1e-4 of the thesis's RK4 step (1.1e-5 s)
  const double t_sep = liftoff::separation_time_s();
  bool contact = true;
  const auto force = make_event_functions(1, [&](double, std::span<const double> x, std::span<double> g) {
    g[0] = liftoff::contact_force_per_mass(contact, x);
  });
  CvodeOptions o;
  o.rtol = 1e-11;  // tight, so the event error is the root finder's
  o.atol = 1e-14;
  std::vector<double> x = liftoff::initial_state();
  std::vector<double> times;
  std::vector<int> directions;
  const std::vector<double> grid = uniform_grid(0.0, 1e-3, 20);
  const CvodeStats stats = CvodeIntegrator(o).integrate(
      liftoff::Platform{&contact}, x, 0.0, 0.02, grid, [](double, std::span<const double>) {}, force,
      [&](double t, std::span<double>, std::size_t, int direction) {
        times.push_back(t);
        directions.push_back(direction);
        contact = false;
      });
  REQUIRE(times.size() == 1);
  CHECK(directions[0] == -1);
  CHECK(stats.events_located == 1);
  CHECK(stats.restarts == 1);
  INFO("located " << times[0] << " s, analytic " << t_sep << " s");
  CHECK(std::abs(times[0] - t_sep) <= kEventTimeTol);
}

TEST_CASE("CVODE reports on the exact grid and counts its work", "[cvode]") {
  std::vector<double> x{1.0, 0.0};
  std::vector<double> seen;
  const std::vector<double> grid = uniform_grid(0.0, 0.1, 30);
  const CvodeStats stats = CvodeIntegrator().integrate(
      Oscillator{}, x, 0.0, 3.0, grid, [&](double t, std::span<const double>) { seen.push_back(t); },
      NoEventsHere{}, [](double, std::span<double>, std::size_t, int) {});
  CHECK(seen == grid);
  CHECK(stats.steps > 0);
  CHECK(stats.rhs_evaluations >= stats.steps);
}

TEST_CASE("bad CVODE settings and failures name the setting and the time and state", "[cvode][input]") {
  CvodeOptions o;
  o.rtol = 0.0;
  REQUIRE_THROWS_WITH(CvodeIntegrator(o), "CvodeIntegrator: rtol must be finite and > 0, got 0");
  o.rtol = 1e-6;
  o.atol = -1.0;
  REQUIRE_THROWS_WITH(CvodeIntegrator(o), "CvodeIntegrator: atol must be finite and > 0, got -1");
  // x' = x^2 from x = 1 blows up at t = 1: CVODE fails before t = 2.
  struct BlowUp {
    std::size_t size() const { return 1; }
    void rhs(double, std::span<const double> x, std::span<double> dx) const { dx[0] = x[0] * x[0]; }
  };
  std::vector<double> x{1.0};
  const std::vector<double> grid{0.0};
  REQUIRE_THROWS_WITH(CvodeIntegrator().integrate(BlowUp{}, x, 0.0, 2.0, grid, [](double, std::span<const double>) {},
                                                  NoEventsHere{}, [](double, std::span<double>, std::size_t, int) {}),
                      Catch::StartsWith("CVODE CVode failed at t = ") && Catch::Contains("last good state ["));
}

namespace {

// The error weights CVODE would use at y (rtol 1e-8, atol 1e-12, the
// defaults of solver.rtol and solver.atol).
std::vector<double> error_weights(std::span<const double> y) {
  std::vector<double> w(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) w[i] = 1.0 / (1e-8 * std::abs(y[i]) + 1e-12);
  return w;
}

struct Jacobians {
  std::vector<double> frozen, plain;
};

Jacobians both_jacobians(const CamFollowerSystem& sys, std::span<const double> y, double h) {
  const std::size_t n = sys.size();
  std::vector<double> fy(n);
  sys.rhs(0.0, y, fy);
  const std::vector<double> ewt = error_weights(y);
  const CamFollowerSystem::Mode mode = sys.mode_at(0.0, y);
  const RhsFunction frozen = [&](double t, std::span<const double> u, std::span<double> du) {
    sys.rhs_in_mode(t, u, mode, du);
    return 0;
  };
  const RhsFunction plain = [&](double t, std::span<const double> u, std::span<double> du) {
    sys.rhs(t, u, du);
    return 0;
  };
  Jacobians j{std::vector<double>(n * n), std::vector<double>(n * n)};
  CHECK(difference_quotient_jacobian(frozen, 0.0, y, fy, ewt, h, j.frozen) == n);
  CHECK(difference_quotient_jacobian(plain, 0.0, y, fy, ewt, h, j.plain) == n);
  return j;
}

// Central differences of the mode-frozen right-hand side (smooth in each
// mode) with increments of cbrt(eps) of each component's scale: truncation
// and rounding errors both about eps^(2/3) = 4e-11 of the column's size.
std::vector<double> central_jacobian(const CamFollowerSystem& sys, std::span<const double> y,
                                     std::span<const double> scale) {
  const std::size_t n = sys.size();
  const CamFollowerSystem::Mode mode = sys.mode_at(0.0, y);
  std::vector<double> j(n * n), up(y.begin(), y.end()), down(y.begin(), y.end()), fu(n), fd(n);
  for (std::size_t c = 0; c < n; ++c) {
    const double d = std::cbrt(std::numeric_limits<double>::epsilon()) * scale[c];
    up[c] = y[c] + d;
    down[c] = y[c] - d;
    sys.rhs_in_mode(0.0, up, mode, fu);
    sys.rhs_in_mode(0.0, down, mode, fd);
    up[c] = down[c] = y[c];
    for (std::size_t i = 0; i < n; ++i) j[c * n + i] = (fu[i] - fd[i]) / (2.0 * d);
  }
  return j;
}

// The mode-frozen forward quotient with increments 1.5e-8 (sqrt(eps)) of
// each component's scale: error weights 1 / (1e-8 scale_j) and the h that
// makes min_inc 1.5, so inc_j = max(1.5e-8 |y_j|, 1.5e-8 scale_j).
std::vector<double> scaled_forward_jacobian(const CamFollowerSystem& sys, std::span<const double> y,
                                            std::span<const double> scale) {
  const std::size_t n = sys.size();
  std::vector<double> fy(n), ewt(n), j(n * n);
  sys.rhs(0.0, y, fy);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ewt[i] = 1.0 / (1e-8 * scale[i]);
    sum += (fy[i] * ewt[i]) * (fy[i] * ewt[i]);
  }
  const double fnorm = std::sqrt(sum / static_cast<double>(n));
  const double h = 1.5 / (1000.0 * std::numeric_limits<double>::epsilon() * static_cast<double>(n) * fnorm);
  const CamFollowerSystem::Mode mode = sys.mode_at(0.0, y);
  difference_quotient_jacobian(
      [&](double t, std::span<const double> u, std::span<double> du) {
        sys.rhs_in_mode(t, u, mode, du);
        return 0;
      },
      0.0, y, fy, ewt, h, j);
  return j;
}

// Largest |a - b| in each column over that column's largest |b|.
double worst_column_error(const std::vector<double>& a, const std::vector<double>& b, std::size_t n) {
  double worst = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    double size = 0.0, diff = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      size = std::max(size, std::abs(b[c * n + i]));
      diff = std::max(diff, std::abs(a[c * n + i] - b[c * n + i]));
    }
    if (size > 0.0) worst = std::max(worst, diff / size);
  }
  return worst;
}

}  // namespace

TEST_CASE("the mode-frozen Jacobian is the difference quotient where the model is smooth and crosses no "
          "switch where it is not",
          "[cvode][jacobian]") {
  const CamFollowerSystem sys(thesis_basic_parameters());
  const std::size_t n = sys.size(), dof = sys.degrees_of_freedom();
  const double h = 1e-6;  // s: CVODE's steps on the basic case are of this order
  // States of one RK45 cycle, every 10 deg, that are smooth: in contact with
  // margin and sliding well away from the stick band.
  std::vector<std::vector<double>> states;
  std::vector<double> x = sys.initial_state();
  const double t_cycle = 2.0 * std::numbers::pi / sys.derived().omega_rad_per_s;
  Rk45Integrator().integrate(
      sys, x, 0.0, t_cycle, uniform_grid(0.0, t_cycle / 36.0, 36),
      [&](double, std::span<const double> u) {
        double g[3];
        sys.values(0.0, u, std::span<double>(g, sys.count()));
        if (g[CamFollowerSystem::kContactEvent] > 10.0 && std::abs(u[dof + 3]) > 1e-3) states.emplace_back(u.begin(), u.end());
      },
      sys, [](double, std::span<double>, std::size_t, int) {});
  REQUIRE(states.size() >= 8);  // the rise and the return
  // Scales for the central differences: 1 rad and 100 rad/s for the cam,
  // 1e-5 m and 0.1 m/s for the translations, or the value where larger.
  // The velocity columns are damping terms (about 1e2 1/s) inside sums of
  // forces a million times larger (contact and spring forces over masses):
  // those sums' rounding over an increment of 1.5e-8 of the velocity is
  // about 1e-5 of such a column (the position columns agree to 1e-7).
  constexpr double kCentralAgreement = 1e-4;
  for (const std::vector<double>& y : states) {
    const Jacobians j = both_jacobians(sys, y, h);
    CHECK(j.frozen == j.plain);  // no switch within the increments: CVODE's quotient, to the bit
    // The same quotient with increments scaled to each component (CVODE's
    // own are as small as 1e-17 m for components near zero, where rounding
    // dominates) against central differences.
    std::vector<double> scale(n);
    for (std::size_t i = 0; i < n; ++i) {
      scale[i] = std::max(std::abs(y[i]), i == 0 ? 1.0 : i == dof ? 100.0 : i < dof ? 1e-5 : 0.1);
    }
    const double err = worst_column_error(scaled_forward_jacobian(sys, y, scale), central_jacobian(sys, y, scale), n);
    INFO("cam angle " << y[0] * 180.0 / std::numbers::pi << " deg: worst column error " << err);
    CHECK(err <= kCentralAgreement);
  }
  // At the edge of the contact (unclamped force 1e-9 N), the roller's
  // increment opens the contact: the plain quotient sees the clamp, the
  // frozen one the closed contact's stiffness.
  std::vector<double> y = states.front();
  double g[3];
  sys.values(0.0, y, std::span<double>(g, sys.count()));
  const double k_contact = (g[CamFollowerSystem::kContactEvent] - sys.derived().preload_N) /
                           (sys.lift().at(y[0]).s + y[1] - y[2]);  // K_h cos^2(phi)
  y[2] += (g[CamFollowerSystem::kContactEvent] - 1e-9) / k_contact;
  sys.values(0.0, y, std::span<double>(g, sys.count()));
  REQUIRE(g[CamFollowerSystem::kContactEvent] > 0.0);
  REQUIRE(g[CamFollowerSystem::kContactEvent] < 1e-6);
  const Jacobians edge = both_jacobians(sys, y, h);
  const double shaft_per_roller = -k_contact / sys.derived().total_mass_kg;  // d(y1'')/d(y2)
  CHECK(edge.frozen[2 * n + dof + 1] == Approx(-shaft_per_roller).epsilon(1e-4));
  CHECK(std::abs(edge.plain[2 * n + dof + 1]) < 1e-3 * std::abs(shaft_per_roller));
}

TEST_CASE("with no switch to freeze, CVODE with the mode-frozen Jacobian follows its own", "[cvode][jacobian]") {
  // Friction off and the basic speed, where the contact never opens: the
  // frozen right-hand side is the right-hand side at every increment. The
  // runs are not identical to the bit: CVODE's quotient scales min_inc by
  // the step being attempted, which it does not publish; ours takes the step
  // CVodeGetCurrentStep reports, which differs after a failed attempt. So
  // the two runs differ as two runs at rtol 1e-8 may: about the same work
  // and the same accuracy against a tight reference.
  CamFollowerParameters p = thesis_basic_parameters();
  p.follower.friction_coefficient = 0.0;
  const CamFollowerSystem sys(p);
  const double t_end = 2.0 * std::numbers::pi / sys.derived().omega_rad_per_s;
  constexpr double kRtol = 1e-8, kAtol = 1e-12;
  auto run = [&](bool frozen) {
    CvodeOptions o;
    o.rtol = kRtol;
    o.atol = kAtol;
    o.frozen_mode_jacobian = frozen;
    std::vector<double> y = sys.initial_state(), out;
    const CvodeStats s = CvodeIntegrator(o).integrate(
        sys, y, 0.0, t_end, uniform_grid(0.0, t_end / 360.0, 360),
        [&](double, std::span<const double> u) { out.insert(out.end(), u.begin(), u.end()); }, sys,
        [](double, std::span<double>, std::size_t, int) {});
    return std::tuple(s, out);
  };
  const auto [own, own_out] = run(false);
  const auto [frozen, frozen_out] = run(true);
  CHECK_FALSE(own.frozen_mode_jacobian);
  CHECK(frozen.frozen_mode_jacobian);
  // Work within 5 % (measured: 0.6 % in steps, 3 % in Jacobians).
  CHECK(std::abs(static_cast<double>(frozen.steps) - static_cast<double>(own.steps)) <= 0.05 * static_cast<double>(own.steps));
  CHECK(std::abs(static_cast<double>(frozen.jacobian_evaluations) - static_cast<double>(own.jacobian_evaluations)) <=
        0.05 * static_cast<double>(own.jacobian_evaluations));
  // Accuracy: the largest error over the grid, in local tolerances (rtol
  // |x| + atol per component), against RK45 at rtol 1e-12. The Jacobian
  // only steers the Newton iteration, not the error control: the frozen
  // one's error within twice CVODE's own (measured: 8.2e3 and 8.0e3).
  Rk45Options ro;
  ro.rtol = 1e-12;
  ro.atol = 1e-16;
  std::vector<double> y = sys.initial_state(), reference;
  Rk45Integrator(ro).integrate(
      sys, y, 0.0, t_end, uniform_grid(0.0, t_end / 360.0, 360),
      [&](double, std::span<const double> u) { reference.insert(reference.end(), u.begin(), u.end()); }, sys,
      [](double, std::span<double>, std::size_t, int) {});
  REQUIRE(frozen_out.size() == reference.size());
  REQUIRE(own_out.size() == reference.size());
  auto error = [&](const std::vector<double>& out) {
    double worst = 0.0;
    for (std::size_t i = 0; i < reference.size(); ++i) {
      worst = std::max(worst, std::abs(out[i] - reference[i]) / (kRtol * std::abs(reference[i]) + kAtol));
    }
    return worst;
  };
  const double own_error = error(own_out), frozen_error = error(frozen_out);
  INFO("errors: CVODE's own Jacobian " << own_error << ", frozen " << frozen_error << " local tolerances");
  CHECK(frozen_error <= 2.0 * own_error);
}

TEST_CASE("CVODE crosses a follower held in its guide without chatter, on every law and an offset follower",
          "[cvode][friction]") {
  // Where the friction holds the follower (the start of a rise whose
  // acceleration steps; the dwells of an offset follower) the stick band
  // keeps the right-hand side continuous. Without it CVODE took 13.7 and
  // 16.8 times the cycloidal steps on parabolic and simple harmonic motion
  // and failed on the offset follower. Work counts, not times: the same
  // inputs give the same counts.
  auto run = [](std::initializer_list<const char*> settings) {
    Case c;
    apply_assignment(c, "solver.method=cvode");
    for (const char* s : settings) apply_assignment(c, s);
    return simulate_case(c);
  };
  constexpr double kStepsOverCycloidal = 3.0;  // the target of the stick band (measured: 1.65 and 1.57)
  const SimulationResult cycloidal = run({"program.motion=cycloidal"});
  for (const char* law : {"program.motion=parabolic", "program.motion=simple_harmonic"}) {
    const SimulationResult r = run({law});
    INFO(law << ": " << r.stats.steps << " steps against cycloidal's " << cycloidal.stats.steps);
    CHECK(static_cast<double>(r.stats.steps) <= kStepsOverCycloidal * static_cast<double>(cycloidal.stats.steps));
  }
  // The offset follower with friction: CVODE and RK45 complete and agree
  // with RK4 on the contact forces within the solvers suite's 0.5 %.
  constexpr double kCrossSolverRtol = 0.005;
  const SimulationResult cvode = run({"cam.offset_m=0.005"});
  Case c;
  apply_assignment(c, "cam.offset_m=0.005");
  const SimulationResult rk4 = simulate_case(c);
  apply_assignment(c, "solver.method=rk45");
  const SimulationResult rk45 = simulate_case(c);
  CHECK(static_cast<double>(cvode.stats.steps) <= kStepsOverCycloidal * static_cast<double>(cycloidal.stats.steps));
  for (const SimulationResult* r : {&cvode, &rk45}) {
    for (auto m : {&Criteria::contact_force_rise_max_N, &Criteria::contact_force_rise_min_N,
                   &Criteria::contact_force_return_max_N, &Criteria::contact_force_return_min_N}) {
      REQUIRE((r->criteria.*m).has_value());
      CHECK((r->criteria.*m).value() == Approx((rk4.criteria.*m).value()).epsilon(kCrossSolverRtol));
    }
  }
}

TEST_CASE("CvodeOptions::kLimits are the tolerances CvodeIntegrator accepts: at each limit accepted, past it refused",
          "[cvode]") {
  constexpr ToleranceLimits limits = CvodeOptions::kLimits;
  CHECK(limits.min_rtol == std::numeric_limits<double>::denorm_min());  // "> 0"
  CHECK(limits.min_atol == std::numeric_limits<double>::denorm_min());
  testing::check_tolerance_limits<CvodeIntegrator, CvodeOptions>("CvodeIntegrator");
}
