// Manufacturing lift error (thesis 4.5, 5.3, A.2): the random sources, the
// simulated realisation (mean shape, 3-sigma truncation, dwell SD, period),
// the machined lift, the max rate of deviation, inspection statistics
// (4.21, 4.22), and the trends of Table 6.18.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "engine/case_keys.h"
#include "engine/montecarlo.h"
#include "engine/run.h"
#include "reference/lift_error.h"
#include "reference/parameters.h"

using namespace coscad;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

TEST_CASE("both normal generators have zero mean and unit variance", "[lift_error][random]") {
  // 200000 draws: standard error of the mean 0.0022, of the variance
  // sqrt(2/n) = 0.0032; 5 standard errors.
  constexpr int kDraws = 200000;
  constexpr double kMeanAtol = 0.011;
  constexpr double kVarianceAtol = 0.016;
  for (NormalGenerator g : {NormalGenerator::mt19937_64, NormalGenerator::twelve_uniform}) {
    NormalSource n(42, g);
    double sum = 0.0, sq = 0.0, largest = 0.0;
    for (int i = 0; i < kDraws; ++i) {
      const double y = n.standard();
      sum += y;
      sq += y * y;
      largest = std::max(largest, std::abs(y));
    }
    CHECK(std::abs(sum / kDraws) <= kMeanAtol);
    CHECK(std::abs(sq / kDraws - 1.0) <= kVarianceAtol);
    if (g == NormalGenerator::twelve_uniform) CHECK(largest <= 6.0);  // (A.9) is bounded by +-6
  }
}

TEST_CASE("the same seed gives the same realisation and another seed another", "[lift_error][random]") {
  const CamProgram p(default_program());
  const CamGeometry g = make_cam_geometry(CamParameters{});
  LiftErrorSpec spec;
  const DiscreteLiftError a = simulate_lift_error(p, g, spec);
  const DiscreteLiftError b = simulate_lift_error(p, g, spec);
  CHECK(a.error_m == b.error_m);
  spec.seed = 2;
  CHECK(simulate_lift_error(p, g, spec).error_m != a.error_m);
  CHECK(realisation_seed(1, 0) != realisation_seed(1, 1));
  CHECK(realisation_seed(1, 0) != realisation_seed(2, 0));
}

TEST_CASE("a simulated realisation: mean follows the pressure angle and waviness is within 3 sigma", "[lift_error]") {
  const CamProgram p(default_program());
  const CamGeometry g = make_cam_geometry(CamParameters{});
  LiftErrorSpec spec;
  spec.seed = 7;
  const DiscreteLiftError e = simulate_lift_error(p, g, spec);
  REQUIRE(e.angle_rad.size() == 181);  // 0..360 at 2 degrees
  CHECK(e.error_m.back() == e.error_m.front());  // periodic
  // Mean error: tol phi/phi_max, so its largest value is the tolerance at
  // the maximum pressure angle (cycloidal: mid-rise, 90 degrees); the
  // waviness there is within 3 sigma.
  const std::size_t mid_rise = 45;  // 90 deg
  CHECK(std::abs(e.error_m[mid_rise] - spec.size_tolerance_m) <= 3.0 * spec.waviness_sd_m + 1e-12);
  const std::size_t mid_return = 135;  // 270 deg: signed, negative on the return
  CHECK(std::abs(e.error_m[mid_return] + spec.size_tolerance_m) <= 3.0 * spec.waviness_sd_m + 1e-12);
  for (std::size_t k = 0; k < e.angle_rad.size(); ++k) {
    const bool dwell = p.segments()[p.segment_index(e.angle_rad[k])].kind == SegmentKind::dwell;
    const double mean = spec.size_tolerance_m * pressure_angle(g, p.at(e.angle_rad[k])) /
                        (22.2702 * kDeg);  // cycloidal phi_max (Table 6.1: 22.3)
    const double sigma = dwell ? spec.waviness_sd_dwell_m : spec.waviness_sd_m;
    CHECK(e.sd_m[k] == sigma);
    // 3 sigma truncation, plus the rounding of phi_max above (1e-5 relative).
    CHECK(std::abs(e.error_m[k] - mean) <= 3.0 * sigma + 1e-5 * spec.size_tolerance_m);
  }
}

TEST_CASE("the machined lift: SM = 0 interpolates the discrete lift and the rate is of machined minus ideal", "[lift_error]") {
  auto p = std::make_shared<const CamProgram>(default_program());
  const CamGeometry g = make_cam_geometry(CamParameters{});
  LiftErrorSpec spec;
  const DiscreteLiftError e = simulate_lift_error(*p, g, spec);
  const MachinedLift m = simulated_machined_lift(p, p, e, 0.0);
  // Interpolation at the knots to rounding of lifts of 0.0254 m.
  constexpr double kKnotAtol = 1e-15;
  for (std::size_t k = 0; k < e.angle_rad.size(); k += 17) {
    CHECK(std::abs(m.lift->at(e.angle_rad[k]).s - (p->at(e.angle_rad[k]).s + e.error_m[k])) <= kKnotAtol);
  }
  // The rate of deviation is at least the largest chord slope of the
  // discrete error (machined minus ideal passes through every knot's error,
  // so by the mean value theorem its slope reaches every chord's).
  double chord = 0.0;
  for (std::size_t k = 0; k + 1 < e.angle_rad.size(); ++k) {
    chord = std::max(chord, std::abs(e.error_m[k + 1] - e.error_m[k]) / (e.angle_rad[k + 1] - e.angle_rad[k]));
  }
  CHECK(m.max_rate_of_deviation_mm_per_deg >= chord * 1000.0 * kDeg);
  // It is the reference cam's: another motion with the same reference gives
  // the same rate, and with itself as reference a different one.
  ProgramSpec other = default_program();
  other.motion = "modified_sine";
  const auto q = std::make_shared<const CamProgram>(other);
  CHECK(simulated_machined_lift(q, p, e, 35.0).max_rate_of_deviation_mm_per_deg ==
        simulated_machined_lift(p, p, e, 35.0).max_rate_of_deviation_mm_per_deg);
  CHECK(simulated_machined_lift(q, q, e, 35.0).max_rate_of_deviation_mm_per_deg !=
        simulated_machined_lift(p, p, e, 35.0).max_rate_of_deviation_mm_per_deg);
}

TEST_CASE("the rate of deviation at large SM includes the smoothing of the lift itself", "[lift_error]") {
  // With no error at all, SM = 100 still pulls the spline off the cycloid
  // (the constraint lets each knot move by about one sd), so machined minus
  // ideal has a slope; SM = 0 interpolates the cycloid, whose 2 degree
  // interpolation slope error is orders of magnitude smaller.
  auto p = std::make_shared<const CamProgram>(default_program());
  const CamGeometry g = make_cam_geometry(CamParameters{});
  LiftErrorSpec spec;
  DiscreteLiftError e = simulate_lift_error(*p, g, spec);
  std::fill(e.error_m.begin(), e.error_m.end(), 0.0);
  const double smoothed = simulated_machined_lift(p, p, e, 100.0).max_rate_of_deviation_mm_per_deg;
  const double interpolated = simulated_machined_lift(p, p, e, 0.0).max_rate_of_deviation_mm_per_deg;
  CHECK(smoothed > 1e-4);  // mm/deg: a visible fraction of Table 6.18's 0.000546
  CHECK(interpolated < 1e-2 * smoothed);
}

TEST_CASE("max_abs_slope_difference finds the largest slope of spline minus lift", "[lift_error]") {
  // Against a dense scan at 1e-5 of the knot spacing: the scan can only
  // fall short of the true maximum, by about (spacing)^2 |f''| / 8.
  constexpr double kDenseAtol = 1e-12;  // m/rad, relative to slopes near 1e-5
  auto p = std::make_shared<const CamProgram>(default_program());
  const CamGeometry g = make_cam_geometry(CamParameters{});
  LiftErrorSpec spec;
  const DiscreteLiftError e = simulate_lift_error(*p, g, spec);
  std::vector<double> lift(e.error_m.size());
  for (std::size_t k = 0; k < lift.size(); ++k) lift[k] = p->at(e.angle_rad[k]).s + e.error_m[k];
  const SmoothingSpline s = SmoothingSpline::fit(e.angle_rad, lift, e.sd_m, 35.0);
  double dense = 0.0;
  const int n = 360 * 2000;
  for (int i = 0; i <= n; ++i) {
    const double t = 2.0 * std::numbers::pi * i / n;
    dense = std::max(dense, std::abs(s.at(t).ds - p->at(t).ds));
  }
  const double found = max_abs_slope_difference(s, *p);
  CHECK(found >= dense - 1e-16);
  CHECK(found == Approx(dense).margin(kDenseAtol));
}

TEST_CASE("max_abs_slope finds the largest slope inside a piece", "[lift_error]") {
  // S = sin-like data; the exact maximum of a cubic piece's slope can lie
  // between knots; compare with dense sampling (error ~ (h/1e4)^2 S''').
  constexpr double kDenseAtol = 1e-6;
  std::vector<double> x, y, dy;
  for (int k = 0; k <= 12; ++k) {
    x.push_back(k * 0.5);
    y.push_back(std::sin(k * 0.5));
    dy.push_back(1.0);
  }
  const SmoothingSpline s = SmoothingSpline::fit(x, y, dy, 0.0);
  double dense = 0.0;
  for (int i = 0; i <= 60000; ++i) dense = std::max(dense, std::abs(s.at(i * 1e-4).ds));
  CHECK(max_abs_slope(s) == Approx(dense).margin(kDenseAtol));
  CHECK(max_abs_slope(s) >= dense);
}

TEST_CASE("inspection statistics follow (4.21) and (4.22)", "[lift_error]") {
  constexpr double kArithmeticAtol = 1e-18;  // sums of three values near 1e-6
  const std::vector<double> angle{0.0, 1.0, 2.0};
  const std::vector<std::vector<double>> x{{1e-6, 2e-6, 3e-6}, {3e-6, 2e-6, 1e-6}, {2e-6, 2e-6, 2e-6}};
  const InspectionStatistics s = inspection_statistics(angle, x);
  CHECK(std::abs(s.mean_m[0] - 2e-6) <= kArithmeticAtol);
  CHECK(std::abs(s.variance_m2[0] - 1e-12) <= kArithmeticAtol);  // ((1)^2 + (1)^2 + 0)/(3 - 1) um^2
  CHECK(s.variance_m2[1] == 0.0);
  // A draw from zero variance is the mean.
  const DiscreteLiftError d = draw_realisation(s, 5, NormalGenerator::mt19937_64, 1e-6);
  CHECK(d.error_m[1] == s.mean_m[1]);
  REQUIRE_THROWS_WITH(inspection_statistics(angle, {x[0]}),
                      Catch::Contains("at least 2 measured realisations") && Catch::Contains("got 1"));
}

TEST_CASE("Table 6.18's trends: RMS deviation falls as SM rises and size tolerance matters little", "[lift_error][slow]") {
  // Medians over 40 realisations: the Table 6.18 rows differ by factors of
  // 1.5-3 in RMS, far beyond the ~10 % sampling error of a 40-sample median.
  auto median_rms = [](std::initializer_list<const char*> settings) {
    Case c;
    apply_assignment(c, "lift_error.mode=simulated");
    for (const char* s : settings) apply_assignment(c, s);
    MonteCarloOptions o;
    o.samples = 40;
    o.seed = 11;
    std::vector<double> v = criterion_values(montecarlo_samples(c, o), "rms_deviation_m_per_s2");
    std::sort(v.begin(), v.end());
    return percentile_sorted(v, 50.0);
  };
  const double sm0 = median_rms({"lift_error.smoothing=0"});
  const double sm20 = median_rms({"lift_error.smoothing=20"});
  const double sm50 = median_rms({"lift_error.smoothing=50"});
  const double sm100 = median_rms({"lift_error.smoothing=100"});
  CHECK(sm0 > sm20);
  CHECK(sm20 > sm50);
  CHECK(sm50 > sm100);
  // Tenfold size tolerance at SM = 35: the median RMS changes by under 10 %
  // (the thesis, Table 6.18: 75.42 to 76.12). Same seeds, so the waviness is
  // the same in both.
  const double tol1 = median_rms({"lift_error.size_tolerance_m=0.127e-4"});
  const double tol10 = median_rms({"lift_error.size_tolerance_m=0.127e-3"});
  CHECK(std::abs(tol10 - tol1) / tol1 < 0.10);
}

TEST_CASE("Monte Carlo results depend on the seed only and not on the thread count", "[lift_error][montecarlo]") {
  Case c;
  apply_assignment(c, "lift_error.mode=simulated");
  MonteCarloOptions o;
  o.samples = 6;
  o.seed = 3;
  o.threads = 1;
  const auto one = montecarlo_samples(c, o);
  o.threads = 2;
  const auto two = montecarlo_samples(c, o);
  o.threads = 4;
  const auto four = montecarlo_samples(c, o);
  CHECK(one == two);
  CHECK(one == four);
}

TEST_CASE("percentiles are Hyndman-Fan type 7", "[montecarlo]") {
  const std::vector<double> v{1.0, 2.0, 3.0, 4.0, 5.0};
  CHECK(percentile_sorted(v, 0.0) == 1.0);
  CHECK(percentile_sorted(v, 50.0) == 3.0);
  CHECK(percentile_sorted(v, 100.0) == 5.0);
  CHECK(percentile_sorted(v, 2.5) == Approx(1.1));  // h = 4 * 0.025 = 0.1
  CHECK(percentile_sorted(v, 97.5) == Approx(4.9));
}

TEST_CASE("the kinematic analysis of a perfect cam follows the ideal motion exactly", "[kinematic]") {
  Case c;
  apply_assignment(c, "analysis=kinematic");
  const SimulationResult r = simulate_case(c);
  CHECK(r.criteria.rms_deviation_m_per_s2 == 0.0);
  CHECK(r.criteria.speed_variation_pct == 0.0);
  // Upper dwell: the rigid follower needs F_p + K_rs h.
  constexpr double kStaticAtol = 1e-9;  // N: sums of three terms near 800 N
  CHECK(std::abs(*r.criteria.contact_force_upper_dwell_max_N - (r.derived.preload_N + 2.1e4 * 0.0254)) <= kStaticAtol);
}
