// The inspection-like lift error (reference/inspection_like_error.h,
// docs/model.md section 9.6): its covariance is the one asked for, it is
// periodic and reproducible, bad parameters are refused; and the estimate
// of its parameters from Table 6.12's numbers
// (validation/inspection_estimate.h): known parameters are recovered within
// their interval from synthetic tables drawn at them, and the estimate that
// data/validation/joint/inspection.toml stores is the one the thesis's
// numbers give.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "engine/case_keys.h"
#include "engine/lift_error_csv.h"
#include "engine/run.h"
#include "engine/setup.h"
#include "input_error_message.h"
#include "reference/criteria.h"
#include "reference/inspection_like_error.h"
#include "validation/inspection_estimate.h"
#include "validation/inspection_family.h"

using namespace coscad;

namespace {

// Sample covariance at lag `lag` (knot intervals) over many draws and every knot.
double lag_covariance(const InspectionLikeSpec& base, int draws, int lag) {
  double sum = 0.0;
  long count = 0;
  for (int d = 0; d < draws; ++d) {
    InspectionLikeSpec s = base;
    s.seed = 1000 + static_cast<std::uint64_t>(d);
    const DiscreteLiftError e = inspection_like_lift_error(s);
    const int n = static_cast<int>(e.error_m.size()) - 1;
    for (int k = 0; k < n; ++k) sum += e.error_m[k] * e.error_m[(k + lag) % n], ++count;
  }
  return sum / static_cast<double>(count);
}

const InspectionFamilySpec& family() {
  static const InspectionFamilySpec f =
      read_inspection_family(std::filesystem::path(COSCAD_DATA_DIR) / "validation/joint/inspection.toml");
  return f;
}

// The family's estimation grid simulated once for the tests below.
const GridSimulation& grid() {
  static const GridSimulation g = simulate_grid(inspection_family_case(family()), family().grid);
  return g;
}

}  // namespace

TEST_CASE("the inspection-like error has the covariance A^2 rho of its kernel", "[inspection_like]") {
  // 400 draws x 360 knots, correlated over a few knots: about 400 x 360 / 4
  // independent products, standard error of a covariance about
  // A^2 sqrt(2 / 36000) = 0.0075 A^2; 5 standard errors.
  constexpr int kDraws = 400;
  constexpr double kAtol = 0.04;
  for (ErrorCorrelation kind : {ErrorCorrelation::exponential, ErrorCorrelation::squared_exponential}) {
    InspectionLikeSpec s;
    s.amplitude_m = 2e-6;
    s.correlation_deg = 2.0;
    s.correlation = kind;
    for (int lag : {0, 1, 2, 4}) {
      const double c = lag_covariance(s, kDraws, lag) / (s.amplitude_m * s.amplitude_m);
      INFO("kind " << static_cast<int>(kind) << ", lag " << lag);
      CHECK(std::abs(c - error_correlation(kind, lag, s.correlation_deg)) <= kAtol);
    }
  }
}

TEST_CASE("the inspection-like error is periodic, reproducible and refuses bad parameters", "[inspection_like]") {
  InspectionLikeSpec s;
  s.seed = 7;
  const DiscreteLiftError a = inspection_like_lift_error(s), b = inspection_like_lift_error(s);
  REQUIRE(a.error_m.size() == 361);
  CHECK(a.error_m == b.error_m);
  CHECK(a.error_m.front() == a.error_m.back());
  CHECK(a.angle_rad.back() == Approx(2.0 * 3.141592653589793).epsilon(1e-15));
  s.seed = 8;
  CHECK(inspection_like_lift_error(s).error_m != a.error_m);
  InspectionLikeSpec bad;
  bad.amplitude_m = 0.0;
  CHECK(test::message_of([&] { inspection_like_lift_error(bad); }) ==
        "lift_error.amplitude_m: expected a standard deviation > 0 m, got 0.000000");
  bad = InspectionLikeSpec{};
  bad.interval_deg = 7.0;
  CHECK(test::message_of([&] { inspection_like_lift_error(bad); }).find("divides 360") != std::string::npos);
}

TEST_CASE("the estimate recovers known parameters from synthetic tables and the stored one is the thesis's", "[inspection_like][estimate]") {
  // Truth: an interior grid point; five synthetic "thesis" tables, each one
  // realisation at the truth from seeds the grid does not use. A 95 %
  // interval may miss once in twenty: all five inside is what these fixed
  // seeds give, and at most one miss is what the method promises.
  const InspectionLikeModel truth{ErrorCorrelation::squared_exponential, family().grid.amplitude_m[3],
                                  family().grid.correlation_deg[3]};
  constexpr std::size_t kTables = 5;
  constexpr std::uint64_t kSyntheticSeed = 900001;
  const auto runs = inspection_like_runs(inspection_family_case(family()), truth, kTables, kSyntheticSeed);
  int inside = 0;
  for (std::size_t t = 0; t < kTables; ++t) {
    const InspectionEstimate e = estimate_parameters(grid(), acceleration_table(runs, t));
    std::printf("synthetic table %zu (A %.3g m, l %.3g deg): A = %s, l = %s\n", t, truth.amplitude_m,
                truth.correlation_deg, format_interval(e.amplitude_m, "m").c_str(),
                format_interval(e.correlation_deg, "deg").c_str());
    const bool ok = e.amplitude_m.contains(truth.amplitude_m) && e.correlation_deg.contains(truth.correlation_deg);
    inside += ok ? 1 : 0;
    // An interval that fills the grid would contain anything.
    CHECK_FALSE((e.amplitude_m.low_at_edge && e.amplitude_m.high_at_edge));
    CHECK_FALSE((e.correlation_deg.low_at_edge && e.correlation_deg.high_at_edge));
  }
  CHECK(inside >= static_cast<int>(kTables) - 1);

  // The same grid (one simulation serves both: about 20 s of CPU) gives
  // the estimate the family stores.
  const InspectionEstimate e = estimate_parameters(grid(), thesis_acceleration_table(COSCAD_DATA_DIR));
  std::printf("thesis: A = %s, l = %s\n", format_interval(e.amplitude_m, "m").c_str(),
              format_interval(e.correlation_deg, "deg").c_str());
  std::printf("thesis, as stored: amplitude_m = [%.4g, %.4g, %.4g], correlation_deg = [%.4g, %.4g, %.4g]\n",
              e.amplitude_m.estimate, e.amplitude_m.low, e.amplitude_m.high, e.correlation_deg.estimate,
              e.correlation_deg.low, e.correlation_deg.high);
  // The family stores them to 3 significant digits: half a unit of the third.
  constexpr double kStoredRtol = 5e-3;
  const auto same = [&](double stored, double computed) { return std::abs(stored - computed) <= kStoredRtol * std::abs(computed); };
  CHECK(same(family().amplitude_m.estimate, e.amplitude_m.estimate));
  CHECK(same(family().amplitude_m.low, e.amplitude_m.low));
  CHECK(same(family().amplitude_m.high, e.amplitude_m.high));
  CHECK(same(family().correlation_deg.estimate, e.correlation_deg.estimate));
  CHECK(same(family().correlation_deg.low, e.correlation_deg.low));
  CHECK(same(family().correlation_deg.high, e.correlation_deg.high));
  CHECK_FALSE(e.amplitude_m.low_at_edge);
  CHECK_FALSE(e.amplitude_m.high_at_edge);
  CHECK_FALSE(e.correlation_deg.low_at_edge);
  CHECK_FALSE(e.correlation_deg.high_at_edge);
}

TEST_CASE("an inspection-like run is the inspection run of its own lift-error table", "[inspection_like]") {
  // Two paths to the same machined cam: mode inspection_like, and the table
  // `coscad lift-error` writes of it (17 digits) read back as mode
  // inspection; SM = 0 interpolates, so the knots' delta y does not enter.
  Case c;
  apply_assignment(c, "speed_rpm=1200");
  apply_assignment(c, "lift_error.mode=inspection_like");
  apply_assignment(c, "lift_error.seed=5");
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "coscad_test_inspection_like.csv";
  {
    std::FILE* f = std::fopen(file.string().c_str(), "w");
    REQUIRE(f);
    const std::string text = lift_error_csv(c, lift_error_realisations(resolve(c), 1));
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  Case read = c;
  apply_assignment(read, "lift_error.mode=inspection");
  apply_assignment(read, "lift_error.file=" + file.string());
  const Criteria a = simulate_case(c).criteria, b = simulate_case(read).criteria;
  // Errors printed to 17 digits are the doubles themselves; the angles,
  // read in degrees, become radians by another rounding than 2 pi k / n,
  // a few ulps that the run carries to about 1e-11 relative.
  constexpr double kRtol = 1e-9;
  REQUIRE(a.max_rate_of_deviation_mm_per_deg);
  REQUIRE(b.max_rate_of_deviation_mm_per_deg);
  REQUIRE(a.contact_force_rise_max_N);
  REQUIRE(b.contact_force_rise_max_N);
  CHECK(a.rms_deviation_m_per_s2 == Approx(b.rms_deviation_m_per_s2).epsilon(kRtol));
  CHECK(*a.max_rate_of_deviation_mm_per_deg == Approx(*b.max_rate_of_deviation_mm_per_deg).epsilon(kRtol));
  CHECK(*a.contact_force_rise_max_N == Approx(*b.contact_force_rise_max_N).epsilon(kRtol));
  std::filesystem::remove(file);
}
