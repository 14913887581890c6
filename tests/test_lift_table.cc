// Lift tables as programs: the periodic smoothing spline, the CAD-like valve
// cam of data/cases, and the thesis laws tabulated and rounded.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/case_file.h"
#include "engine/case_keys.h"
#include "engine/lift_table_file.h"
#include "engine/run.h"
#include "reference/cam_program.h"
#include "reference/input_error.h"
#include "reference/lift_table.h"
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
  // The true curve of scripts/make-valve-cam-table as a program of laws.
  ProgramSpec truth;
  truth.lift_m = 0.25e-3;
  truth.segments = {{SegmentKind::dwell, 60.0},
                    {SegmentKind::rise, 90.0, "cycloidal", 0.25e-3},
                    {SegmentKind::rise, 180.0, "polynomial_4567", 8.75e-3},
                    {SegmentKind::fall, 270.0, "polynomial_4567", 8.75e-3},
                    {SegmentKind::fall, 300.0, "cycloidal", 0.25e-3},
                    {SegmentKind::dwell, 360.0}};
  const CamProgram exact(truth);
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
  constexpr double kPeakRel = 0.03;  // the requirement for a default-smoothed CAD table
  CHECK(std::abs(peak - true_peak) <= kPeakRel * true_peak);
  // The fit stays within the rounding of the table.
  CHECK(r.table_fits[0].max_deviation_m <= 1e-6);
}

TEST_CASE("the continuous-acceleration laws tabulated and rounded reproduce their criteria", "[table]") {
  constexpr double kForceRel = 0.01;  // contact forces and torques during the motion: the 1 %
  // The upper-dwell maximum is residual vibration, excited by the laws'
  // harmonics near the follower's mode (about 2.5 deg at 1500 rpm), which a
  // table rounded to 1 um cannot carry (their lift is some 1e-10 m, the
  // rounding's share of one harmonic 1e-8 m): the fit drops them, and the
  // dwell rings less. Observed up to 1.6 % lower (modified sine).
  constexpr double kUpperDwellRel = 0.02;
  for (const char* law : {"cycloidal", "modified_trapezoidal", "polynomial_345", "polynomial_4567", "modified_sine"}) {
    for (double step : {0.5, 1.0}) {
      Case closed;
      apply_assignment(closed, std::string("program.motion=") + law);
      const SimulationResult a = simulate_case(closed);
      Case table = closed;
      table.model.program.table = std::make_shared<const LiftTable>(tabulate(CamProgram(closed.model.program), step, 1e-6));
      table.model.program.motion = "table";
      table.model.program.segments_given = true;
      const SimulationResult b = simulate_case(table);
      INFO(law << " tabulated every " << step << " deg");
      auto same = [](std::optional<double> x, std::optional<double> y, double rel) {
        REQUIRE(x.has_value() == y.has_value());
        if (!x) return true;
        return std::abs(*x - *y) <= rel * std::abs(*x);
      };
      CHECK(same(a.criteria.contact_force_rise_max_N, b.criteria.contact_force_rise_max_N, kForceRel));
      CHECK(same(a.criteria.contact_force_rise_min_N, b.criteria.contact_force_rise_min_N, kForceRel));
      CHECK(same(a.criteria.contact_force_upper_dwell_max_N, b.criteria.contact_force_upper_dwell_max_N, kUpperDwellRel));
      CHECK(same(a.criteria.contact_force_return_max_N, b.criteria.contact_force_return_max_N, kForceRel));
      CHECK(same(a.criteria.contact_force_return_min_N, b.criteria.contact_force_return_min_N, kForceRel));
      CHECK(same(a.criteria.cam_torque_rise_max_N_m, b.criteria.cam_torque_rise_max_N_m, kForceRel));
      CHECK(same(a.criteria.cam_torque_return_min_N_m, b.criteria.cam_torque_return_min_N_m, kForceRel));
      // The RMS deviation is that same ringing over the cycle: not
      // reproduced (0.4-1.6 times the closed form's; docs/lift-tables.md).
    }
  }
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
  load_case_tables(c);
  const CamProgram p(c.model.program);
  // Base circle 0-60 and 300-360 (the ramps are motion), rise to the nose at
  // 180, return.
  REQUIRE(p.segments().size() == 4);
  CHECK(p.segments()[0].kind == SegmentKind::dwell);
  CHECK(p.segments()[1].kind == SegmentKind::rise);
  CHECK(p.segments()[2].kind == SegmentKind::fall);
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
    table.model.program.segments_given = true;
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
