// Kinematics and geometry: pressure angle, curvature (4.10) against an
// independent finite-difference curvature of the pitch curve, profile
// points (A.3-A.5) against the profile radius (A.7), and cam mass and
// inertia (A.6) against closed forms and an exact polygon integration.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "reference/cam_program.h"
#include "reference/kinematics.h"
#include "reference/parameters.h"

using namespace coscad;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

CamParameters cam_with_offset(double e) {
  CamParameters c;
  c.offset_m = e;
  return c;
}

// Pitch point in the cam frame (A.1).
std::array<double, 2> pitch_point(const CamGeometry& g, const CamProgram& p, double theta) {
  const double y = g.y0_m + p.at(theta).s;
  return {y * std::sin(theta) + g.offset_m * std::cos(theta),
          y * std::cos(theta) - g.offset_m * std::sin(theta)};
}
}  // namespace

TEST_CASE("pressure angle is atan((ds - e)/(y0 + s))", "[kinematics]") {
  constexpr double kIdentityAtol = 1e-15;  // one atan2 against one atan
  const CamProgram p(default_program());
  const CamGeometry g = make_cam_geometry(CamParameters{});
  const LiftValues l = p.at(90 * kDeg);
  CHECK(std::abs(pressure_angle(g, l) - std::atan(l.ds / (g.y0_m + l.s))) <= kIdentityAtol);
  CHECK(pressure_angle(g, p.at(10 * kDeg)) == 0.0);  // dwell
}

TEST_CASE("curvature radius (4.10) matches the curvature of the sampled pitch curve", "[kinematics]") {
  // Second-order finite differences at h = 1e-4 rad: relative error
  // ~h^2 (curvature variation) ~ 1e-7; 1e-5 leaves margin.
  constexpr double kCurvatureRtol = 1e-5;
  constexpr double h = 1e-4;
  for (double e : {0.0, 0.01}) {
    const CamProgram p(default_program());
    const CamGeometry g = make_cam_geometry(cam_with_offset(e));
    for (double deg : {45.0, 70.0, 90.0, 120.0, 140.0, 240.0, 300.0}) {
      INFO("e = " << e << ", theta = " << deg);
      const double t = deg * kDeg;
      const auto a = pitch_point(g, p, t - h), b = pitch_point(g, p, t), c = pitch_point(g, p, t + h);
      const double dx = (c[0] - a[0]) / (2 * h), dy = (c[1] - a[1]) / (2 * h);
      const double ddx = (c[0] - 2 * b[0] + a[0]) / (h * h), ddy = (c[1] - 2 * b[1] + a[1]) / (h * h);
      // The pitch point runs clockwise as theta grows: curvature sign flipped.
      const double rho_fd = std::pow(dx * dx + dy * dy, 1.5) / -(dx * ddy - dy * ddx);
      CHECK(pitch_curvature_radius(g, p.at(t)) == Approx(rho_fd).epsilon(kCurvatureRtol));
    }
  }
}

TEST_CASE("on the base circle the profile radius and its curvature are R_b", "[kinematics]") {
  constexpr double kCircleAtol = 1e-15;  // sqrt of sums of squares of mm values
  for (double e : {0.0, 0.01, -0.02}) {
    const CamProgram p(default_program());
    const CamGeometry g = make_cam_geometry(cam_with_offset(e));
    const LiftValues dwell = p.at(10 * kDeg);
    CHECK(std::abs(profile_radius(g, dwell) - g.base_radius_m) <= kCircleAtol);
    CHECK(std::abs(profile_curvature_radius(g, dwell) - g.base_radius_m) <= kCircleAtol);
    const ProfilePoint q = profile_point(g, 10 * kDeg, dwell);
    CHECK(std::abs(std::hypot(q.x, q.y) - g.base_radius_m) <= kCircleAtol);
  }
}

TEST_CASE("profile points (A.3-A.5) lie at the profile radius (A.7) on the flanks", "[kinematics]") {
  constexpr double kRadiusAtol = 1e-15;  // two routes to the same distance
  const CamProgram p(default_program());
  for (double e : {0.0, 0.008}) {
    const CamGeometry g = make_cam_geometry(cam_with_offset(e));
    for (double deg = 31.0; deg < 330.0; deg += 7.0) {
      const LiftValues l = p.at(deg * kDeg);
      const ProfilePoint q = profile_point(g, deg * kDeg, l);
      CHECK(std::abs(std::hypot(q.x, q.y) - profile_radius(g, l)) <= kRadiusAtol);
    }
  }
}

TEST_CASE("cam mass and inertia: a plain disk and the thesis's cycloidal cam", "[kinematics]") {
  // Trapezoid rule on a periodic integrand is exact for a constant.
  constexpr double kDiskRtol = 1e-12;
  CamParameters cam;
  ProgramSpec disk;
  disk.segments = {{SegmentKind::dwell, 360.0, "", 0.0}};
  const CamProgram circle(disk);
  const CamMassProperties m = cam_mass_properties(cam, circle);
  const double rb = 0.5 * cam.base_circle_diameter_m;
  const double rho_l = cam.density_kg_per_m3 * cam.thickness_m;
  CHECK(m.mass_kg == Approx(rho_l * std::numbers::pi * rb * rb).epsilon(kDiskRtol));
  CHECK(m.inertia_kg_m2 == Approx(rho_l * std::numbers::pi * std::pow(rb, 4) / 2).epsilon(kDiskRtol));

  // Section 5.4: 0.42365 kg and 0.000664 kg m^2 for the cycloidal cam; the
  // density is not given, steel (7850 kg/m^3) reproduces them to 1-2 %
  // (docs/model.md section 4.4).
  constexpr double kThesisCamRtol = 0.02;
  const CamProgram cyc(default_program());
  const CamMassProperties c = cam_mass_properties(cam, cyc);
  CHECK(c.mass_kg == Approx(0.42365).epsilon(kThesisCamRtol));
  CHECK(c.inertia_kg_m2 == Approx(0.000664).epsilon(kThesisCamRtol));

  // Exact area of the profile polygon (shoelace over A.3-A.5 points): the
  // polar formula (A.6) integrates over the pitch angle, not the profile's
  // polar angle, and differs by about 1.5 % (docs/model.md section 4.4); 3 % bounds it.
  constexpr double kPolarVsExactRtol = 0.03;
  const CamGeometry g = make_cam_geometry(cam);
  double area = 0.0;
  const int n = 36000;
  ProfilePoint prev = profile_point(g, 0.0, cyc.at(0.0));
  for (int k = 1; k <= n; ++k) {
    const double t = 2.0 * std::numbers::pi * k / n;
    const ProfilePoint q = profile_point(g, t, cyc.at(t));
    area += 0.5 * (prev.x * q.y - q.x * prev.y);
    prev = q;
  }
  CHECK(std::abs(area) * rho_l == Approx(c.mass_kg).epsilon(kPolarVsExactRtol));
}

TEST_CASE("an offset that does not fit is rejected with its range", "[kinematics][input]") {
  REQUIRE_THROWS_WITH(make_cam_geometry(cam_with_offset(0.05)),
                      "cam.offset_m: expected |e| < R_b + R_r = 0.047625 m, got 0.05");
}
