// Cam programs: D-R-D-R-D, D-R-R-D and R-R-R, continuity at segment ends,
// scaling of the derivatives, and rejection of programs that do not cover
// 0-360 degrees or do not close.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>
#include <numbers>

#include "reference/cam_program.h"
#include "reference/input_error.h"
#include "reference/parameters.h"

using namespace coscad;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// Lift at a segment end from either side: equal to rounding of the motion
// law's evaluation at u = 0 or 1 (1e-13 of the unit lift, times h).
constexpr double kJoinAtol = 1e-14;
// Upper bound of |ds| for these programs [m/rad] (Table 6.1: 4.17 m/s at
// 157 rad/s is 0.027 m/rad), times the 2e-12 rad between the two sides.
constexpr double kGapAtol = 0.05 * 2e-12;

ProgramSpec spec(std::vector<SegmentSpec> segments, std::string motion = "cycloidal") {
  ProgramSpec p;
  p.motion = std::move(motion);
  p.lift_m = 0.0254;
  p.segments = std::move(segments);
  return p;
}
}  // namespace

TEST_CASE("the thesis's D-R-D-R-D program", "[program]") {
  const CamProgram p(default_program());
  REQUIRE(p.segments().size() == 5);
  CHECK(p.at(15 * kDeg).s == 0.0);
  CHECK(p.at(180 * kDeg).s == 0.0254);
  CHECK(std::abs(p.at(90 * kDeg).s - 0.0127) <= kJoinAtol);  // cycloidal midpoint
  CHECK(p.is_upper_dwell(2));
  CHECK_FALSE(p.is_upper_dwell(0));
  // ds = h f'(u)/beta: cycloidal peak f' = 2 at the middle of the rise.
  CHECK(p.at(90 * kDeg).ds == Approx(0.0254 * 2.0 / (120 * kDeg)).epsilon(1e-14));
  // Returns mirror rises: s(270) on the return is h/2, ds negative.
  CHECK(p.at(270 * kDeg).ds < 0.0);
  // Periodic: 360 deg is 0 deg, negative angles wrap.
  CHECK(p.at(2 * std::numbers::pi + 90 * kDeg).s == p.at(90 * kDeg).s);
  CHECK(p.at(-1e-9).s == 0.0);
}

TEST_CASE("segment ends join continuously for every program shape", "[program]") {
  const std::vector<ProgramSpec> programs = {
      default_program(),
      // D-R-R-D: no upper dwell.
      spec({{SegmentKind::dwell, 60, "", 0}, {SegmentKind::rise, 180, "", 0},
            {SegmentKind::return_, 300, "", 0}, {SegmentKind::dwell, 360, "", 0}}),
      // R-R-R: rise, then two returns of half the lift with different motions.
      spec({{SegmentKind::rise, 120, "", 0}, {SegmentKind::return_, 240, "modified_sine", 0.0127},
            {SegmentKind::return_, 360, "polynomial_345", 0.0127}}),
  };
  for (const ProgramSpec& ps : programs) {
    const CamProgram p(ps);
    for (const Segment& s : p.segments()) {
      const double before = p.at(s.end_rad - 1e-12).s;
      const double after = p.at(s.end_rad + 1e-12).s;
      INFO("segment ending at " << s.end_rad / kDeg << " deg");
      CHECK(std::abs(before - after) <= kJoinAtol + kGapAtol);
    }
  }
}

TEST_CASE("D-R-R-D has no upper dwell and R-R-R reaches its levels", "[program]") {
  const CamProgram drrd(spec({{SegmentKind::dwell, 60, "", 0}, {SegmentKind::rise, 180, "", 0},
                              {SegmentKind::return_, 300, "", 0}, {SegmentKind::dwell, 360, "", 0}}));
  for (std::size_t i = 0; i < drrd.segments().size(); ++i) CHECK_FALSE(drrd.is_upper_dwell(i));
  CHECK(drrd.max_level_m() == 0.0254);
  const CamProgram rrr(spec({{SegmentKind::rise, 120, "", 0}, {SegmentKind::return_, 240, "", 0.0127},
                             {SegmentKind::return_, 360, "", 0.0127}}));
  CHECK(rrr.at(240 * kDeg).s == Approx(0.0127).margin(kJoinAtol));
}

TEST_CASE("programs that do not cover 0-360 degrees or do not close are rejected", "[program][input]") {
  REQUIRE_THROWS_WITH(CamProgram(spec({{SegmentKind::dwell, 30, "", 0}, {SegmentKind::rise, 150, "", 0},
                                        {SegmentKind::return_, 330, "", 0}})),
                      "program.segment: expected segments covering 0-360 deg (last end_deg = 360), "
                      "got last end_deg = 330");
  REQUIRE_THROWS_WITH(CamProgram(spec({{SegmentKind::dwell, 30, "", 0}, {SegmentKind::rise, 20, "", 0},
                                        {SegmentKind::return_, 360, "", 0}})),
                      "program.segment[2].end_deg: expected an angle in (30, 360] deg (after the "
                      "previous end), got 20");
  REQUIRE_THROWS_WITH(CamProgram(spec({{SegmentKind::rise, 180, "", 0}, {SegmentKind::dwell, 360, "", 0}})),
                      "program.segment: expected a closed program (total rise = total return), got "
                      "final lift 0.0254 m");
  REQUIRE_THROWS_WITH(CamProgram(spec({{SegmentKind::return_, 180, "", 0}, {SegmentKind::rise, 360, "", 0}})),
                      Catch::Contains("program.segment[1]: expected a lift that stays at or above the base "
                                      "circle (s >= 0 m), got s = -0.0254 m at its end"));
  REQUIRE_THROWS_WITH(CamProgram(spec({{SegmentKind::rise, 180, "", 0}, {SegmentKind::return_, 360, "", 0}}, "cubic")),
                      Catch::Contains("program.segment[1].motion: expected one of") &&
                          Catch::Contains("got 'cubic'"));
}

TEST_CASE("wrap_angle's shortcut for later turns gives the general reduction's bits", "[program]") {
  // The inline shortcut (a product with 1/(2 pi) and a truncation) must pick
  // the same turn as the general case's floor(theta / 2 pi): compared bit for
  // bit over many turns, at and next to every multiple of 2 pi, and on a
  // fine sweep of the cam angles a few-cycle simulation visits.
  constexpr double two_pi = 2.0 * std::numbers::pi;
  auto same = [](double theta) {
    const double a = wrap_angle(theta), b = wrap_angle_general(theta);
    INFO("theta = " << theta);
    CHECK(std::memcmp(&a, &b, sizeof a) == 0);
  };
  for (int turn = 0; turn <= 1000; ++turn) {
    const double m = two_pi * turn;
    same(m);
    double below = m, above = m;
    for (int ulp = 0; ulp < 64; ++ulp) {
      below = std::nextafter(below, 0.0);
      above = std::nextafter(above, 1e300);
      same(below);
      same(above);
    }
    same(m * (1.0 + 1e-6));
    same(m * (1.0 - 1e-6));
  }
  for (int k = 0; k < 200000; ++k) same(1e-4 * k);  // 0-20 rad: three cam cycles
  same(1e6 * two_pi);
  same(1e6 * two_pi + 1.0);
  same(-1.0);
  same(-two_pi);
}

TEST_CASE("acceleration steps are listed only where a law's acceleration jumps", "[program]") {
  // The thesis program at 30, 150, 210, 330 deg. Cycloidal, the polynomials,
  // modified trapezoidal and modified sine start and end at zero acceleration;
  // simple harmonic jumps at the four dwell joins; parabolic there and at
  // mid-rise and mid-return.
  constexpr double kAngleAtol = 1e-12;  // rad: degrees converted once
  const auto steps_deg = [](const char* motion) {
    ProgramSpec p = default_program();
    p.motion = motion;
    std::vector<double> deg;
    for (double a : CamProgram(p).acceleration_discontinuities()) deg.push_back(a / kDeg);
    std::sort(deg.begin(), deg.end());
    return deg;
  };
  for (const char* smooth : {"cycloidal", "modified_trapezoidal", "polynomial_345", "polynomial_4567", "modified_sine"}) {
    INFO(smooth);
    CHECK(steps_deg(smooth).empty());
  }
  const auto check = [&](const char* motion, std::vector<double> expected) {
    const std::vector<double> got = steps_deg(motion);
    INFO(motion);
    REQUIRE(got.size() == expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) CHECK(got[i] == Approx(expected[i]).margin(kAngleAtol / kDeg));
  };
  check("simple_harmonic", {30.0, 150.0, 210.0, 330.0});
  check("parabolic", {30.0, 90.0, 150.0, 210.0, 270.0, 330.0});
}
