// CVODE behind the system interface: accuracy against a closed form for
// BDF and Adams, output on a grid via CVodeGetDky, event location on the
// analytic lift-off case shared with the RK45 tests, and bad settings and
// failures reported with the setting, time and state.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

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
