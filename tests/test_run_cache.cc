// What the validation and the Monte Carlo make once and share: the
// once-per-key cache (validation/run_cache.h) makes each value once however
// many threads ask, the shared simulate runs are counted, and the
// realisations of a simulated error share one SimulatedLiftErrorPlan whose
// draws and machined lifts are simulate_lift_error's and
// simulated_machined_lift's to the bit.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "engine/case_keys.h"
#include "engine/parallel.h"
#include "engine/setup.h"
#include "reference/lift_error.h"
#include "reference/smoothing_spline.h"
#include "validation/run_cache.h"

using namespace coscad;

TEST_CASE("the once-per-key cache makes each value once for any number of threads", "[run_cache]") {
  OnceCache<std::vector<int>> cache;
  std::atomic<int> made{0};
  constexpr std::size_t kRequests = 64;  // 8 keys asked 8 times each, from 4 threads
  std::vector<const std::vector<int>*> seen(kRequests);
  parallel_for(kRequests, 4, [&](std::size_t i) {
    const int key = static_cast<int>(i % 8);
    seen[i] = &cache.get(std::to_string(key), [&] {
      ++made;
      return std::vector<int>(100, key);
    });
  });
  CHECK(made == 8);
  CHECK(cache.made() == 8);
  CHECK(cache.requests() == kRequests);
  for (std::size_t i = 0; i < kRequests; ++i) {
    CHECK(seen[i] == seen[i % 8]);  // one value per key, never moved
    CHECK(seen[i]->front() == static_cast<int>(i % 8));
  }
}

TEST_CASE("a value whose making throws is made again by the next request", "[run_cache]") {
  OnceCache<int> cache;
  int tries = 0;
  CHECK_THROWS(cache.get("k", [&]() -> int {
    ++tries;
    throw std::runtime_error("first try fails");
  }));
  CHECK(cache.get("k", [&] { return ++tries; }) == 2);
  CHECK(cache.made() == 1);
}

TEST_CASE("a simulate run several checks read is integrated once per process", "[run_cache]") {
  Case c;
  apply_assignment(c, "cycles=1");
  apply_assignment(c, "speed_rpm=1234");  // a case no other test of this process runs
  const SharedRunCounts before = shared_run_counts();
  const SharedSimulation& a = shared_simulation(c);
  const SharedSimulation& b = shared_simulation(c);
  const SharedRunCounts after = shared_run_counts();
  CHECK(&a == &b);
  CHECK(after.simulations_made - before.simulations_made == 1);
  CHECK(after.simulations_requested - before.simulations_requested == 2);
  CHECK(a.json.at("criteria").is_object());
}

TEST_CASE("realisations share one error plan, which draws and machines as the free functions do, to the bit",
          "[run_cache][lift_error]") {
  for (const char* reference : {"program", "cycloidal"}) {
    Case c;
    apply_assignment(c, "lift_error.mode=simulated");
    apply_assignment(c, std::string("lift_error.reference_motion=") + reference);
    const Setup base = resolve(c);
    REQUIRE(base.error_plan);
    const CamGeometry g = make_cam_geometry(c.model.cam);
    for (std::uint64_t seed : {1u, 2u, 977u}) {
      const Setup s = with_lift_error_seed(base, seed);
      CHECK(s.error_plan == base.error_plan);  // built once by resolve, not per realisation
      LiftErrorSpec spec = c.lift_error.spec;
      spec.seed = seed;
      const DiscreteLiftError direct = simulate_lift_error(*base.error_shape, g, spec);
      const DiscreteLiftError planned = base.error_plan->draw(seed, spec.generator);
      CHECK(planned.angle_rad == direct.angle_rad);
      CHECK(planned.error_m == direct.error_m);
      CHECK(planned.sd_m == direct.sd_m);
      const MachinedLift m = simulated_machined_lift(base.program, base.error_shape, direct, spec.smoothing);
      const MachinedLift p = base.error_plan->machine(planned, spec.smoothing);
      CHECK(p.max_rate_of_deviation_mm_per_deg == m.max_rate_of_deviation_mm_per_deg);
      for (double theta = 0.0; theta < 6.3; theta += 0.0137) {
        const LiftValues x = m.lift->at(theta), y = p.lift->at(theta);
        CHECK(x.s == y.s);
        CHECK(x.ds == y.ds);
        CHECK(x.d2s == y.d2s);
      }
    }
  }
}

TEST_CASE("the spline's interval from the mean spacing is the searched one, on any knots", "[run_cache][spline]") {
  // Unequal knots (the guess is off by many intervals) and equal ones: the
  // value at every point is the piece's polynomial on the interval
  // upper_bound finds.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.01, 1.0);
  for (bool equal : {false, true}) {
    std::vector<double> x{0.0}, y, dy;
    for (int i = 1; i < 40; ++i) x.push_back(x.back() + (equal ? 0.25 : u(rng) * u(rng)));
    for (double xi : x) y.push_back(std::sin(3.0 * xi) + 0.1 * u(rng)), dy.push_back(0.05);
    const SmoothingSpline s = SmoothingSpline::fit(x, y, dy, 10.0);
    const auto k = s.knots();
    const auto a = s.a(), b = s.b(), c = s.c(), d = s.d();
    for (double t = 0.0; t <= x.back() + 0.5; t += 0.00731) {
      const std::size_t i = static_cast<std::size_t>(std::upper_bound(k.begin(), k.end(), t) - k.begin()) - 1;
      const double h = t - k[i];
      CHECK(s.at(t).s == a[i] + h * (b[i] + h * (c[i] + h * d[i])));
    }
    for (double t : x) CHECK(s.at(t).s == a[static_cast<std::size_t>(std::find(k.begin(), k.end(), t) - k.begin())]);
  }
}
