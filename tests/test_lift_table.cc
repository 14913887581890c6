// Lift tables as programs: the periodic smoothing spline, the CAD-like valve
// cam of data/cases, and the thesis laws tabulated and rounded.
#include <catch2/catch.hpp>

#include "tests/valve_cam_truth.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "engine/case_file.h"
#include "engine/case_keys.h"
#include "engine/lift_table_file.h"
#include "engine/run.h"
#include "reference/cam_program.h"
#include "reference/input_error.h"
#include "reference/lift_table.h"
#include "reference/parameters.h"
#include "reference/smoothing_spline.h"

using namespace coscad;

namespace {
constexpr double kPi = std::numbers::pi;

// A law's program tabulated every step_deg and rounded to q metres.
LiftTable tabulate(const CamProgram& program, double step_deg, double q) {
  LiftTable t;
  t.source = "tabulated";
  const int n = static_cast<int>(std::lround(360.0 / step_deg));
  for (int k = 0; k < n; ++k) {
    const double deg = k * step_deg;
    t.angle_deg.push_back(deg);
    t.lift_m.push_back(std::round(program.at(deg * kPi / 180.0).s / q) * q);
    t.line.push_back(k + 2);
  }
  t.detected_rounding_m = q;
  return t;
}

double max_abs_accel(const LiftProfile& p) {
  double m = 0.0;
  for (int k = 0; k < 36000; ++k) m = std::max(m, std::abs(p.at(2.0 * kPi * k / 36000).d2s));
  return m;
}
}  // namespace

TEST_CASE("the periodic smoothing spline interpolates at SM = 0 and is C2 across the wrap", "[spline][table]") {
  std::vector<double> x, y, dy;
  for (int i = 0; i < 24; ++i) {
    x.push_back(2.0 * kPi * i / 24 + 0.01 * (i % 3));
    y.push_back(std::sin(x.back()) + 0.3 * std::cos(3 * x.back()));
    dy.push_back(0.1);
  }
  const SmoothingSpline s = SmoothingSpline::fit_periodic(x, y, dy, 0.0, 2.0 * kPi);
  constexpr double kInterpolationAtol = 1e-12;  // rounding of an O(1) solve
  for (std::size_t i = 0; i < x.size(); ++i) CHECK(std::abs(s.at(x[i]).s - y[i]) <= kInterpolationAtol);
  const double e = 1e-9;  // either side of the wrap
  const SplineValue before = s.at(2.0 * kPi - e), after = s.at(e);
  constexpr double kContinuityAtol = 1e-6;  // the e-wide step times the derivatives' slopes
  CHECK(std::abs(before.s - after.s) <= kContinuityAtol);
  CHECK(std::abs(before.ds - after.ds) <= kContinuityAtol);
  CHECK(std::abs(before.d2s - after.d2s) <= kContinuityAtol);
  // With SM the constraint is met, to the iteration's accuracy.
  const SmoothingSpline t = SmoothingSpline::fit_periodic(x, y, dy, 10.0, 2.0 * kPi);
  CHECK(t.constraint_sum() == Approx(10.0).epsilon(1e-6));
  CHECK(std::abs(t.at(2.0 * kPi - e).d2s - t.at(e).d2s) <= kContinuityAtol);
}

TEST_CASE("the CAD-like valve cam runs as a table and keeps its acceleration peak", "[table]") {
  const CamProgram exact(test::valve_cam_truth());
  Case c;
  apply_assignment(c, "program.motion=table");
  apply_assignment(c, std::string("program.table_file=") + COSCAD_DATA_DIR + "/cases/valve_cam_0p5deg.csv");
  apply_assignment(c, "analysis=kinematic");
  const SimulationResult r = simulate_case(c);
  REQUIRE(r.table_fits.size() == 1);
  CHECK(r.table_fits[0].rounding_m == Approx(1e-6));  // three decimals in mm
  CHECK(r.table_fits[0].smoothing == 720.0);          // default: the number of points
  double peak = 0.0;
  for (const SystemSample& s : r.cycle) peak = std::max(peak, std::abs(s.follower_accel_m_per_s2));
  const double w = r.derived.omega_rad_per_s;
  const double true_peak = max_abs_accel(exact) * w * w;
  constexpr double kPeakRel = 0.03;  // the issue's requirement for a default-smoothed CAD table
  CHECK(std::abs(peak - true_peak) <= kPeakRel * true_peak);
  // The fit stays within the rounding of the table.
  CHECK(r.table_fits[0].max_deviation_m <= 1e-6);
}

TEST_CASE("the continuous-acceleration laws tabulated and rounded reproduce their criteria", "[table]") {
  // Given segments: each rise and return is fitted rest to rest, the dwells
  // held at their level (docs/lift-tables.md, "Segment ends").
  constexpr double kForceRel = 0.01;  // contact forces and torques: the issue's 1 %
  // The RMS deviation is the follower's residual vibration over the cycle.
  // It moves by 2-13 % (one standard deviation) between equally valid
  // tables of one law (the same curve on a rounding grid shifted by a
  // fraction of a micrometre; the next test), so no fit can hold it to 5 %.
  // Observed on these tables: 0.95-1.13 times the closed form's.
  constexpr double kRmsRel = 0.15;
  for (const char* law : {"cycloidal", "modified_trapezoidal", "polynomial_345", "polynomial_4567", "modified_sine"}) {
    Case closed;
    apply_assignment(closed, std::string("program.motion=") + law);
    const SimulationResult a = simulate_case(closed);
    for (double step : {0.5, 1.0}) {
      Case table = closed;
      table.model.program.table = std::make_shared<const LiftTable>(tabulate(CamProgram(closed.model.program), step, 1e-6));
      table.model.program.motion = "table";
      table.program_segments_given = true;
      const SimulationResult b = simulate_case(table);
      INFO(law << " tabulated every " << step << " deg");
      auto same = [](std::optional<double> x, std::optional<double> y, double rel) {
        REQUIRE(x.has_value() == y.has_value());
        if (!x) return true;
        return std::abs(*x - *y) <= rel * std::abs(*x);
      };
      // One fit per stretch of motion, the two dwells held.
      CHECK(b.table_fits.size() == 2);
      CHECK(same(a.criteria.contact_force_rise_max_N, b.criteria.contact_force_rise_max_N, kForceRel));
      CHECK(same(a.criteria.cam_torque_rise_max_N_m, b.criteria.cam_torque_rise_max_N_m, kForceRel));
      CHECK(same(a.criteria.cam_torque_return_min_N_m, b.criteria.cam_torque_return_min_N_m, kForceRel));
      if (std::string(law) == "polynomial_4567") {
        // 4-5-6-7 starts with zero jerk: for the first 6 deg of each stroke
        // its lift is under half a micrometre and its acceleration under
        // 1e-3 of the peak, so the table reads the dwell level there and
        // the sign of the fitted acceleration is the rounding's. The rise
        // minimum (taken where the acceleration is negative) and the return
        // extremes (where it is positive) then take in dwell-level forces
        // (rise min 364.6 -> 264.8 N); the residual vibration of this
        // jerk-free law is 2.4 m/s^2 RMS, below the rounding's own (8 m/s^2).
        // Measured, not asserted: docs/lift-tables.md. The dwell maximum:
        constexpr double kUpperDwell4567Rel = 0.02;  // observed 1.0-1.3 % over equally valid tables
        CHECK(same(a.criteria.contact_force_upper_dwell_max_N, b.criteria.contact_force_upper_dwell_max_N,
                   kUpperDwell4567Rel));
        continue;
      }
      CHECK(same(a.criteria.contact_force_rise_min_N, b.criteria.contact_force_rise_min_N, kForceRel));
      CHECK(same(a.criteria.contact_force_upper_dwell_max_N, b.criteria.contact_force_upper_dwell_max_N, kForceRel));
      CHECK(same(a.criteria.contact_force_return_max_N, b.criteria.contact_force_return_max_N, kForceRel));
      CHECK(same(a.criteria.contact_force_return_min_N, b.criteria.contact_force_return_min_N, kForceRel));
      CHECK(same(a.criteria.rms_deviation_m_per_s2, b.criteria.rms_deviation_m_per_s2, kRmsRel));
    }
  }
}

TEST_CASE("equally valid tables of one law spread the RMS deviation by more than 5 %", "[table]") {
  // Modified trapezoidal every 1 deg, on rounding grids shifted by a
  // fixed-seed fraction of the micrometre: every row is within half a
  // rounding of the true lift, so each is as valid a table as the unshifted
  // one. A deterministic fit maps each to its own RMS deviation; where they
  // spread by more than 5 % of the closed form's value, no default can hold
  // all of them within 5 % (measured: 0.936-1.053 times it over these 7).
  Case closed;
  apply_assignment(closed, "program.motion=modified_trapezoidal");
  const CamProgram exact(closed.model.program);
  const double reference = simulate_case(closed).criteria.rms_deviation_m_per_s2;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> shift(-0.5e-6, 0.5e-6);
  double lo = 1e300, hi = 0.0;
  for (int draw = 0; draw < 7; ++draw) {
    const double d = draw == 0 ? 0.0 : shift(rng);
    LiftTable t = tabulate(exact, 1.0, 1e-6);
    for (std::size_t k = 0; k < t.angle_deg.size(); ++k) {
      t.lift_m[k] = std::round((exact.at(t.angle_deg[k] * kPi / 180.0).s + d) / 1e-6) * 1e-6 - d;
    }
    Case table = closed;
    table.model.program.table = std::make_shared<const LiftTable>(t);
    table.model.program.motion = "table";
    table.program_segments_given = true;
    const double rms = simulate_case(table).criteria.rms_deviation_m_per_s2;
    lo = std::min(lo, rms / reference);
    hi = std::max(hi, rms / reference);
  }
  WARN("modified trapezoidal, 1 deg, 7 grids: RMS deviation " << lo << "-" << hi << " times the closed form's");
  constexpr double kIssueRmsRel = 0.05;  // the issue's tolerance on the RMS deviation
  CHECK(hi - lo > kIssueRmsRel);
}

TEST_CASE("a mixed program of a law, a per-segment polynomial and a table runs", "[table][program]") {
  Case c;
  load_case_file(c, COSCAD_DATA_DIR "/cases/mixed_program.toml");
  const TheoryResult t = theory_case(c);
  REQUIRE(t.table_fits.size() == 1);
  CHECK(t.table_fits[0].start_deg == 250.0);
  // Rest to rest at both ends of the polynomial and the table: no warnings.
  CHECK(t.program_warnings.empty());
  const SimulationResult r = simulate_case(c);
  CHECK_FALSE(*r.criteria.jump_rise);
  CHECK_FALSE(*r.criteria.jump_return);
  // The table return's theoretical acceleration is its law's (4-5-6-7,
  // 12.7 mm over 90 deg): C_a h / beta^2 w^2 with C_a = 7.5132.
  const double w = r.derived.omega_rad_per_s;
  const double beta = std::numbers::pi / 2.0;
  const double expected = 7.5132 * 0.0127 / (beta * beta) * w * w;
  double peak = 0.0;
  for (const SystemSample& s : r.cycle) {
    if (s.cam_angle_rad > 250.5 * kPi / 180.0) peak = std::max(peak, std::abs(s.theoretical_accel_m_per_s2));
  }
  constexpr double kPeakRel = 0.03;  // as for the valve cam: a 1 um table's default fit
  CHECK(std::abs(peak - expected) <= kPeakRel * expected);
}

TEST_CASE("a per-segment polynomial that does not start at rest is warned about", "[table][program]") {
  Case c;
  // Segment 2 (the rise) as s = u: a velocity step at both of its ends.
  apply_assignment(c, "program.segment.2.motion=user_polynomial");
  apply_assignment(c, "program.segment.2.polynomial_coefficients=[0, 1]");
  const TheoryResult t = theory_case(c);
  REQUIRE(t.program_warnings.size() == 2);
  CHECK(t.program_warnings[0].find("velocity jumps by") != std::string::npos);
  CHECK(t.program_warnings[0].find("at 30 deg") != std::string::npos);
  // The comma form is the same array.
  Case d;
  apply_assignment(d, "program.segment.2.motion=user_polynomial");
  apply_assignment(d, "program.segment.2.polynomial_coefficients=0,0,0,10,-15,6");
  CHECK(theory_case(d).program_warnings.empty());
  CHECK(d.model.program.segments[1].polynomial_coefficients == std::vector<double>{0, 0, 0, 10, -15, 6});
}

TEST_CASE("a whole-cam table finds its dwells, rises and returns", "[table][program]") {
  Case c;
  apply_assignment(c, "program.motion=table");
  apply_assignment(c, std::string("program.table_file=") + COSCAD_DATA_DIR + "/cases/valve_cam_0p5deg.csv");
  const Setup setup = resolve(c);
  const CamProgram& p = *setup.program;
  // Base circle 0-60 and 300-360 (the ramps are motion), rise to the nose at
  // 180, return.
  REQUIRE(p.segments().size() == 4);
  CHECK(p.segments()[0].kind == SegmentKind::dwell);
  CHECK(p.segments()[1].kind == SegmentKind::rise);
  CHECK(p.segments()[2].kind == SegmentKind::return_);
  CHECK(p.segments()[3].kind == SegmentKind::dwell);
  // The dwell ends where the ramp has risen by three roundings (3 um): the
  // cycloidal ramp reaches that 2.9 deg after 60.
  constexpr double kBoundaryDeg = 4.0;
  CHECK(std::abs(p.segments()[1].start_rad * 180.0 / kPi - 60.0) <= kBoundaryDeg);
  CHECK(std::abs(p.segments()[2].start_rad * 180.0 / kPi - 180.0) <= 1.0);  // the nose, on a 0.5 deg row
  CHECK(std::abs(p.segments()[3].start_rad * 180.0 / kPi - 300.0) <= kBoundaryDeg);
}

TEST_CASE("bad lift and work-load tables are refused with their file and line", "[table][input]") {
  auto message = [](const std::string& text) {
    try {
      parse_lift_table_text(text, "t.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK(message("angle,lift\n0,0\n") ==
        "t.csv:1: expected a header line 'cam_angle_deg,lift_m' or 'cam_angle_deg,lift_mm', got 'angle,lift'");
  CHECK(message("cam_angle_deg,lift_m\n0,0\n1,0\n1,0\n") ==
        "t.csv:4: field 1: expected a cam angle above 1 deg (a duplicate of line 3), got 1");
  CHECK(message("cam_angle_deg,lift_m\n0,0\n2,0\n1,0\n") ==
        "t.csv:4: field 1: expected a cam angle above 2 deg (angles increasing), got 1");
  CHECK(message("cam_angle_deg,lift_m\n0,0\n10,0\n") ==
        "t.csv:3: field 1: expected a cam angle within 5 deg of the previous row's 0 deg, got 10");
  CHECK(message("cam_angle_deg,lift_m\n0,0\n1,nan\n") == "t.csv:3: field 2: expected a lift (finite), got nan");
  CHECK(message("cam_angle_deg,lift_m\n0,0\n1,9.5\n") ==
        "t.csv:3: field 2: expected a lift in m up to 1 (the header says lift_m; millimetres given?), got 9.5");
  // Program-level checks: too few rows, not closing, not covering.
  LiftTable t = parse_lift_table_text("cam_angle_deg,lift_mm\n0,0\n1,0\n2,0\n", "few.csv");
  CHECK_THROWS_WITH(TableCurve(t, true, 0, 360, std::nullopt, std::nullopt, std::nullopt),
                    "few.csv: expected at least 8 data lines of cam angle and lift, got 3");
  std::string open_cam = "cam_angle_deg,lift_mm\n";
  for (int k = 0; k <= 72; ++k) open_cam += std::to_string(5 * k) + "," + (k < 72 ? "0.000" : "1.000") + "\n";
  t = parse_lift_table_text(open_cam, "open.csv");
  CHECK_THROWS_WITH(TableCurve(t, true, 0, 360, std::nullopt, std::nullopt, std::nullopt),
                    Catch::Contains("open.csv:74: field 2: expected a whole-cam table that closes"));
  CHECK_THROWS_WITH(TableCurve(t, false, 30, 400, std::nullopt, std::nullopt, 0.0),
                    Catch::Contains("open.csv: expected a table covering its segment, 30-400 deg"));
  CHECK_THROWS_WITH(parse_work_load_text("cam_angle_deg,load\n0,1\n10,1\n", "w.csv"),
                    "w.csv:1: expected a header line 'cam_angle_deg,work_load_N', got 'cam_angle_deg,load'");
}

TEST_CASE("parabolic and simple harmonic tables round off their acceleration steps", "[table]") {
  // Their closed forms step in acceleration (dwell ends; parabolic also
  // mid-stroke); a smooth fit of a rounded table cannot step, so it rounds
  // each step over a few spacings and the criteria the steps drive differ
  // (docs/lift-tables.md gives the numbers).
  for (const char* law : {"parabolic", "simple_harmonic"}) {
    Case closed;
    apply_assignment(closed, std::string("program.motion=") + law);
    const CamProgram exact(closed.model.program);
    Case table = closed;
    table.model.program.table = std::make_shared<const LiftTable>(tabulate(exact, 0.5, 1e-6));
    table.model.program.motion = "table";
    table.program_segments_given = true;
    const CamProgram fitted(table.model.program);
    INFO(law);
    CHECK_FALSE(exact.acceleration_discontinuities().empty());
    CHECK(fitted.acceleration_discontinuities().empty());
    // Just after the first step (30 deg) the closed form is at its full
    // acceleration, the fit still on its way up.
    const double theta = 30.25 * kPi / 180.0;
    CHECK(fitted.at(theta).d2s < 0.9 * exact.at(theta).d2s);
    const SimulationResult a = simulate_case(closed), b = simulate_case(table);
    WARN(law << ": rise max " << *a.criteria.contact_force_rise_max_N << " -> " << *b.criteria.contact_force_rise_max_N
             << " N, upper dwell max " << *a.criteria.contact_force_upper_dwell_max_N << " -> "
             << *b.criteria.contact_force_upper_dwell_max_N << " N, return min " << *a.criteria.contact_force_return_min_N
             << " -> " << *b.criteria.contact_force_return_min_N << " N, torque rise max " << *a.criteria.cam_torque_rise_max_N_m
             << " -> " << *b.criteria.cam_torque_rise_max_N_m << " N m, RMS deviation " << a.criteria.rms_deviation_m_per_s2
             << " -> " << b.criteria.rms_deviation_m_per_s2 << " m/s^2");
  }
}


TEST_CASE("a whole-cam table program refuses a segment's own motion, travel or table", "[table][input]") {
  Case c;
  apply_assignment(c, "program.motion=table");
  apply_assignment(c, std::string("program.table_file=") + COSCAD_DATA_DIR + "/cases/valve_cam_0p5deg.csv");
  c.model.program.table =
      std::make_shared<const LiftTable>(read_lift_table_file(c.files.program_table, "program.table_file"));
  c.model.program.segments = {{SegmentKind::dwell, 60.0},
                              {SegmentKind::rise, 180.0, "cycloidal"},
                              {SegmentKind::return_, 300.0},
                              {SegmentKind::dwell, 360.0}};
  c.program_segments_given = true;
  CHECK_THROWS_WITH(CamProgram(c.model.program),
                    "program.segment[2].motion: expected no motion of its own (program.motion = table: every segment "
                    "reads the table), got 'cycloidal'");
  c.model.program.segments[1].motion.clear();
  c.model.program.segments[2].lift_m = 0.009;
  CHECK_THROWS_WITH(CamProgram(c.model.program),
                    "program.segment[3].lift_m: expected no travel of its own (program.motion = table: the table sets "
                    "it), got 0.009");
  c.model.program.segments[2].lift_m = 0.0;
  // Given segments whose dwell the table does not hold are refused too.
  c.model.program.segments[0].end_deg = 70.0;
  CHECK_THROWS_WITH(CamProgram(c.model.program), Catch::Contains("of the dwell program.segment[1] (0-70 deg)"));
  c.model.program.segments[0].end_deg = 60.0;
  const CamProgram p(c.model.program);
  CHECK(p.table_fits().size() == 1);  // one stretch, 60-300 deg
  CHECK(p.table_fits()[0].start_deg == 60.0);
  CHECK(p.table_fits()[0].end_deg == 300.0);
}

TEST_CASE("a lift error shaped by a law follows the segments found in a whole-cam table", "[table][lift_error]") {
  Case c;
  apply_assignment(c, "program.motion=table");
  apply_assignment(c, std::string("program.table_file=") + COSCAD_DATA_DIR + "/cases/valve_cam_0p5deg.csv");
  apply_assignment(c, "lift_error.mode=simulated");
  apply_assignment(c, "lift_error.reference_motion=cycloidal");
  const Setup setup = resolve(c);
  const CamProgram& found = *setup.program;
  REQUIRE(found.segments().size() == 4);
  // The same law on the found segments and travels, written out by hand.
  Case law = c;
  law.model.program.motion = "cycloidal";
  law.model.program.table.reset();
  law.model.program.segments = found.segment_specs();
  for (std::size_t i = 0; i < found.segments().size(); ++i) {
    law.model.program.segments[i].motion.clear();
    law.model.program.segments[i].lift_m = found.segments()[i].travel_m;
  }
  law.program_segments_given = true;
  law.lift_error.reference_motion = "program";
  const Excitation a = setup.excitation, b = resolve(law).excitation;
  REQUIRE(a.knots.error_m.size() == b.knots.error_m.size());
  // The shapes differ only by the closure fix of micrometres in one travel.
  constexpr double kSameAtol = 1e-9;  // m, against errors of order 1e-5 m
  double worst = 0.0;
  for (std::size_t k = 0; k < a.knots.error_m.size(); ++k) {
    worst = std::max(worst, std::abs(a.knots.error_m[k] - b.knots.error_m[k]));
  }
  CHECK(worst <= kSameAtol);
  // The spec's default segments (the old behaviour) shape it differently.
  Case fallback = law;
  fallback.model.program.segments = default_program().segments;
  const Excitation d = resolve(fallback).excitation;
  double apart = 0.0;
  for (std::size_t k = 0; k < a.knots.error_m.size(); ++k) {
    apart = std::max(apart, std::abs(a.knots.error_m[k] - d.knots.error_m[k]));
  }
  CHECK(apart > 100.0 * kSameAtol);
}
