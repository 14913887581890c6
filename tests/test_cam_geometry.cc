// The cam as a part (reference/cam_geometry.h): pressure angle per stroke,
// radii of curvature, undercut and the refusal of the dynamics, and the
// exported profile against closed forms.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "engine/case_keys.h"
#include "engine/run.h"
#include "reference/cam_geometry.h"

using namespace coscad;

namespace {
Case with(std::initializer_list<std::string> settings) {
  Case c;
  for (const std::string& s : settings) apply_assignment(c, s);
  return c;
}

// The fast cam: cycloidal rise 30-60 deg, dwell to 90, return
// 90-120, base circle 20 mm, the basic lift and roller.
Case fast_cam() {
  return with({"cam.base_circle_diameter_m=0.02", "program.segment.1.end_deg=30", "program.segment.2.end_deg=60",
               "program.segment.3.end_deg=90", "program.segment.4.end_deg=120", "program.segment.5.end_deg=360"});
}

std::string refusal(const Case& c) {
  try {
    simulate_case(c);
  } catch (const UndercutError& e) {
    return e.what();
  }
  return "";
}

// Same grid, same formula evaluated in another order: rounding only.
constexpr double kRoundingDeg = 1e-9;
}  // namespace

TEST_CASE("the seven thesis cams are cuttable and within the thesis's pressure angles", "[geometry]") {
  std::ifstream in(std::string(COSCAD_DATA_DIR) + "/thesis/table_6_1.csv");
  REQUIRE(in);
  std::size_t laws = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("row,", 0) == 0) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string v; std::getline(ss, v, ',');) f.push_back(v);
    const double thesis_pressure_deg = std::stod(f[5]);
    const TheoryResult r = theory_case(with({"program.motion=" + f[2]}));
    const CamGeometryReport& g = r.geometry.report;
    INFO(f[2]);
    CHECK_FALSE(g.refused());
    REQUIRE(g.rise_pressure_max_deg);
    REQUIRE(g.return_pressure_min_deg);
    // The program-wide maximum is the larger of the two strokes'.
    CHECK(std::abs(std::max(g.rise_pressure_max_deg->value, -g.return_pressure_min_deg->value) -
                   r.maxima.pressure_angle_deg) < kRoundingDeg);
    if (thesis_pressure_deg < 30.0) {
      CHECK(r.geometry.warnings.empty());
      CHECK(g.rise_pressure_max_deg->value < 30.0);
    }
    ++laws;
  }
  CHECK(laws == 7);
}

TEST_CASE("an offset follower shifts the stroke pressure angles as the closed form says", "[geometry]") {
  for (double e : {0.005, -0.005}) {
    const TheoryResult r = theory_case(with({"cam.offset_m=" + std::to_string(e)}));
    const CamGeometryReport& g = r.geometry.report;
    // tan(phi) = (s' - e) / (sqrt(R0^2 - e^2) + s) with the cycloid
    // s = h (u - sin(2 pi u) / (2 pi)) over the rise 30-150 deg and the
    // return 210-330 deg, on the same 0.01 degree grid.
    const double h = 0.0254, beta = 120.0 * std::numbers::pi / 180.0, r0 = 0.0381 + 0.009525;
    const double y0 = std::sqrt(r0 * r0 - e * e);
    double rise = -90.0, ret = 90.0;
    for (int k = 0; k < 36000; ++k) {
      const double a = k * 0.01;
      const bool on_rise = a >= 30.0 && a < 150.0, on_return = a >= 210.0 && a < 330.0;
      if (!on_rise && !on_return) continue;
      const double u = (a - (on_rise ? 30.0 : 210.0)) / 120.0;
      const double f = u - std::sin(2.0 * std::numbers::pi * u) / (2.0 * std::numbers::pi);
      const double df = (1.0 - std::cos(2.0 * std::numbers::pi * u)) / beta;
      const double s = on_rise ? h * f : h * (1.0 - f), ds = on_rise ? h * df : -h * df;
      const double phi = std::atan((ds - e) / (y0 + s)) * 180.0 / std::numbers::pi;
      if (on_rise) rise = std::max(rise, phi);
      else ret = std::min(ret, phi);
    }
    INFO("e = " << e);
    CHECK(std::abs(g.rise_pressure_max_deg->value - rise) < kRoundingDeg);
    CHECK(std::abs(g.return_pressure_min_deg->value - ret) < kRoundingDeg);
    CHECK(std::abs(g.base_circle_pressure_deg + std::asin(e / r0) * 180.0 / std::numbers::pi) < kRoundingDeg);
    // A positive offset lowers the rise and steepens the return.
    CHECK((e > 0 ? rise < -ret : rise > -ret));
  }
}

TEST_CASE("cams that cannot be cut are refused by the dynamics, a steep one warned", "[geometry]") {
  const std::string fast = refusal(fast_cam());
  CHECK_THAT(fast, Catch::Contains("undercut") && Catch::Contains("at cam angle 94.25 deg") &&
                       Catch::Contains("9.525 mm") && Catch::Contains("larger base circle") &&
                       Catch::Contains("smaller roller"));
  const TheoryResult t = theory_case(fast_cam());
  CHECK(t.geometry.report.undercut);
  // The 4.9 mm near 94 degrees.
  CHECK(std::abs(t.geometry.report.pitch_convex_min_m->value - 0.0049) < 0.00005);
  const std::string tiny = refusal(with({"cam.base_circle_diameter_m=0.001"}));
  CHECK_THAT(tiny, Catch::Contains("at cam angle") && Catch::Contains("larger base circle"));
  const SimulationResult steep = simulate_case(with({"cam.base_circle_diameter_m=0.02", "solver.output_step_deg=1"}));
  REQUIRE(steep.warnings.size() == 2);
  CHECK_THAT(steep.warnings[0], Catch::Contains("rise") && Catch::Contains("38.86 deg"));
  CHECK_THAT(steep.warnings[1], Catch::Contains("return") && Catch::Contains("-38.86 deg"));
}

TEST_CASE("a dwell-only cam is a circle of the base radius", "[geometry]") {
  const Case c = with({"program.segment.1.end_deg=360", "program.segment.1.kind=dwell"});
  Case only = c;
  only.model.program.segments.resize(1);
  const CamProgram program(only.model.program);
  const CamGeometry g = make_cam_geometry(only.model.cam);
  for (const ProfileRow& r : cam_profile(g, program, program, 1.0)) {
    CHECK(std::abs(std::hypot(r.surface_x_m, r.surface_y_m) - g.base_radius_m) < 1e-15);
    CHECK(std::abs(r.surface_radius_m - g.base_radius_m) < 1e-15);
  }
}

TEST_CASE("the basic cycloidal profile: area, cam mass and curvature of the points", "[geometry]") {
  const Case c;
  const CamProgram program(c.model.program);
  const CamGeometry g = make_cam_geometry(c.model.cam);
  const std::vector<ProfileRow> rows = cam_profile(g, program, program, 0.01);
  const std::size_t n = rows.size();
  double shoelace = 0.0, polar = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const ProfileRow& a = rows[i];
    const ProfileRow& b = rows[(i + 1) % n];
    shoelace += 0.5 * (a.surface_x_m * b.surface_y_m - b.surface_x_m * a.surface_y_m);
    // The polar integral (1/2) Int r^2 dpsi over the points' own polar angle.
    const double ra2 = a.surface_x_m * a.surface_x_m + a.surface_y_m * a.surface_y_m;
    const double rb2 = b.surface_x_m * b.surface_x_m + b.surface_y_m * b.surface_y_m;
    const double dpsi = std::remainder(std::atan2(b.surface_y_m, b.surface_x_m) - std::atan2(a.surface_y_m, a.surface_x_m),
                                       2.0 * std::numbers::pi);
    polar += 0.25 * (ra2 + rb2) * dpsi;
  }
  const double area = std::abs(shoelace);
  // Two second-order quadratures of one curve on a 0.01 degree grid.
  CHECK(std::abs(std::abs(polar) - area) / area < 1e-6);
  // The thesis's cam mass (section 5.4 prints M_c = 0.42365 kg for the
  // cycloidal cam, from A.6) within 1.5 %: the density is not given and
  // steel's reproduces it to about that (model notes).
  const TheoryResult t = theory_case(c);
  const double mass = area * c.model.cam.density_kg_per_m3 * c.model.cam.thickness_m;
  CHECK(std::abs(mass - 0.42365) / 0.42365 < 0.015);
  // A.6 integrates c(theta)^2 / 2 over the cam angle theta, not over the
  // surface point's own polar angle: it overstates the true area, here by
  // 1.6 % (the surface point leads or lags theta by up to the pressure
  // angle's offset of the contact). Bounded so that a change shows.
  const double a6_excess = t.derived.cam.mass_kg / mass - 1.0;
  CHECK(a6_excess > 0.0);
  CHECK(a6_excess < 0.02);
  // Radius of curvature of the surface against the circle through three
  // consecutive exported points (finite differences on a 0.01 degree grid:
  // relative error of order the chord angle squared).
  std::size_t compared = 0;
  for (std::size_t i = 1; i + 1 < n; i += 97) {
    const ProfileRow &p = rows[i - 1], &q = rows[i], &r = rows[i + 1];
    const double ax = q.surface_x_m - p.surface_x_m, ay = q.surface_y_m - p.surface_y_m;
    const double bx = r.surface_x_m - q.surface_x_m, by = r.surface_y_m - q.surface_y_m;
    const double cross = ax * by - ay * bx;
    if (std::abs(q.surface_radius_m) > 0.5) continue;  // nearly straight: no digits left in the cross product
    const double chord = std::hypot(ax + bx, ay + by);
    // The surface runs clockwise: a convex part turns right (cross < 0).
    const double fd = -std::hypot(ax, ay) * std::hypot(bx, by) * chord / (2.0 * cross);
    INFO("cam angle " << q.cam_angle_deg);
    CHECK(std::abs(fd - q.surface_radius_m) / std::abs(q.surface_radius_m) < 1e-3);
    ++compared;
  }
  CHECK(compared > 300);
}
