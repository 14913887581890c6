// The cam as a part (reference/cam_geometry.h): pressure angle per stroke,
// radii of curvature, undercut and the refusal of the dynamics, and the
// exported profile against closed forms.
#include <catch2/catch.hpp>

#include <cmath>
#include <algorithm>
#include <fstream>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "engine/case_file.h"
#include "engine/case_keys.h"
#include "engine/lift_table_file.h"
#include "engine/run.h"
#include "reference/cam_geometry.h"
#include "reference/motion/motion_law.h"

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

// The fast scan (a coarse scan, then every 0.01 degree point of the cells
// that could hold a better value) against the exhaustive one, to the bit.
namespace {

void require_same_report(const CamGeometryReport& fast, const CamGeometryReport& full) {
  auto same = [](const std::optional<AtAngle>& a, const std::optional<AtAngle>& b, const char* name) {
    INFO(name);
    REQUIRE(a.has_value() == b.has_value());
    if (a) {
      CHECK(a->value == b->value);
      CHECK(a->cam_angle_deg == b->cam_angle_deg);
    }
  };
  same(fast.rise_pressure_max_deg, full.rise_pressure_max_deg, "rise_pressure_max_deg");
  same(fast.return_pressure_min_deg, full.return_pressure_min_deg, "return_pressure_min_deg");
  CHECK(fast.base_circle_pressure_deg == full.base_circle_pressure_deg);
  same(fast.pitch_convex_min_m, full.pitch_convex_min_m, "pitch_convex_min_m");
  same(fast.surface_convex_min_m, full.surface_convex_min_m, "surface_convex_min_m");
  same(fast.surface_concave_min_m, full.surface_concave_min_m, "surface_concave_min_m");
  CHECK(fast.undercut == full.undercut);
  REQUIRE(fast.surface_doubles_back_deg.has_value() == full.surface_doubles_back_deg.has_value());
  if (fast.surface_doubles_back_deg) CHECK(*fast.surface_doubles_back_deg == *full.surface_doubles_back_deg);
}

// What the comparisons met: so that a loop that stopped covering undercut,
// doubled-back, concave or machined cams fails.
struct Coverage {
  std::size_t cams = 0, machined = 0, undercut = 0, doubles_back_only = 0, concave = 0;
  std::size_t most_points = 0;
};

// The case's cut lift (machined if it has a lift error), both scans, compared.
void compare_scans(const Case& given, Coverage& coverage) {
  const Setup setup = resolve(given);
  const CamProgram& program = *setup.program;
  const CamGeometry g = make_cam_geometry(given.model.cam);
  const Excitation& excitation = setup.excitation;
  const LiftProfile& lift = excitation.lift ? *excitation.lift : program;
  const CamGeometryReport fast = analyse_cam_geometry(g, lift, program);
  const CamGeometryReport full = analyse_cam_geometry_exhaustive(g, lift, program);
  require_same_report(fast, full);
  CHECK(full.points_evaluated == 36000);
  ++coverage.cams;
  if (excitation.lift) ++coverage.machined;
  if (full.undercut) ++coverage.undercut;
  if (full.surface_doubles_back_deg && !full.undercut) ++coverage.doubles_back_only;
  if (full.surface_concave_min_m) ++coverage.concave;
  coverage.most_points = std::max(coverage.most_points, fast.points_evaluated);
}

std::vector<SegmentSpec> program_shape(int shape) {
  switch (shape) {
    case 1:  // D-R-R-D
      return {{SegmentKind::dwell, 60, "", 0}, {SegmentKind::rise, 180, "", 0},
              {SegmentKind::return_, 300, "", 0}, {SegmentKind::dwell, 360, "", 0}};
    case 2:  // R-R-R
      return {{SegmentKind::rise, 120, "", 0}, {SegmentKind::return_, 240, "modified_sine", 0.0127},
              {SegmentKind::return_, 360, "polynomial_345", 0.0127}};
    default:  // D-R-D-R-D, the thesis's
      return {{SegmentKind::dwell, 30, "", 0}, {SegmentKind::rise, 150, "", 0}, {SegmentKind::dwell, 210, "", 0},
              {SegmentKind::return_, 330, "", 0}, {SegmentKind::dwell, 360, "", 0}};
  }
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

TEST_CASE("the fast scan finds the exhaustive scan's points: thesis laws, offsets, undercut cams", "[geometry]") {
  Coverage coverage;
  std::vector<std::string> motions;
  for (std::string_view m : thesis_motion_names()) motions.emplace_back(m);
  for (const std::string& motion : motions) {
    for (const char* base : {"0.0762", "0.02", "0.01", "0.001"}) {
      for (const char* offset : {"0", "0.005", "-0.005", "0.012", "-0.012"}) {
        if (std::string(base) == "0.001" && std::string(offset) != "0") continue;  // |e| < R0
        INFO(motion << ", base circle " << base << ", offset " << offset);
        compare_scans(with({"program.motion=" + motion, std::string("cam.base_circle_diameter_m=") + base,
                            std::string("cam.offset_m=") + offset}),
                      coverage);
      }
    }
  }
  INFO("fast cam");
  compare_scans(fast_cam(), coverage);
  CHECK(coverage.undercut > 0);
  CHECK(coverage.doubles_back_only > 0);
  CHECK(coverage.concave > 0);
  CHECK(coverage.most_points < 3600);  // a tenth of the exhaustive scan at most
}

TEST_CASE("the fast scan finds the exhaustive scan's points: programs, tables, machined lifts", "[geometry]") {
  Coverage coverage;
  for (int shape : {1, 2}) {
    for (const char* motion : {"cycloidal", "parabolic", "simple_harmonic", "modified_trapezoidal"}) {
      Case c = with({std::string("program.motion=") + motion});
      c.model.program.segments = program_shape(shape);
      INFO("shape " << shape << ", " << motion);
      compare_scans(c, coverage);
      c.lift_error.mode = LiftErrorMode::simulated;
      compare_scans(c, coverage);
    }
  }
  // A user polynomial (4-5-6-7) on the thesis program.
  compare_scans(with({"program.motion=user_polynomial", "program.polynomial_coefficients=0,0,0,0,35,-84,70,-20"}),
                coverage);
  for (const char* file : {"thesis_basic.toml", "mixed_program.toml", "inspection_1200rpm.toml"}) {
    Case c;
    load_case_file(c, std::string(COSCAD_DATA_DIR) + "/cases/" + file);
    INFO(file);
    compare_scans(c, coverage);
    if (c.lift_error.mode == LiftErrorMode::none) {
      c.lift_error.mode = LiftErrorMode::simulated;
      compare_scans(c, coverage);
    } else {
      // Realisations drawn from the inspection data's statistics, on the
      // case's cam and on a small base circle.
      c.lift_error.mode = LiftErrorMode::inspection_sampled;
      for (int seed = 1; seed <= 3; ++seed) {
        for (const char* base : {"0.0762", "0.015"}) {
          Case sampled = c;
          apply_assignment(sampled, "lift_error.seed=" + std::to_string(seed));
          apply_assignment(sampled, std::string("cam.base_circle_diameter_m=") + base);
          INFO("inspection_sampled, seed " << seed << ", base circle " << base);
          compare_scans(sampled, coverage);
        }
      }
    }
  }
  // The whole-cam valve table, ideal and machined, with a small base circle.
  for (const char* base : {"0.0762", "0.03"}) {
    Case c = with({std::string("program.table_file=") + COSCAD_DATA_DIR + "/cases/valve_cam_0p5deg.csv",
                   "program.motion=table", std::string("cam.base_circle_diameter_m=") + base});
    INFO("valve cam, base circle " << base);
    compare_scans(c, coverage);
    c.lift_error.mode = LiftErrorMode::simulated;
    compare_scans(c, coverage);
  }
  // Machined lifts: seeds, intervals, smoothing; the basic cam and an
  // undercut one.
  for (const char* base : {"0.0762", "0.02"}) {
    for (const char* interval : {"0.5", "1", "2", "5"}) {
      for (const char* sm : {"5", "35", "1000"}) {
        for (int seed = 1; seed <= 3; ++seed) {
          INFO("base " << base << ", interval " << interval << ", SM " << sm << ", seed " << seed);
          compare_scans(with({std::string("cam.base_circle_diameter_m=") + base, "lift_error.mode=simulated",
                              std::string("lift_error.interval_deg=") + interval,
                              std::string("lift_error.smoothing=") + sm, "lift_error.seed=" + std::to_string(seed)}),
                        coverage);
        }
      }
    }
  }
  CHECK(coverage.machined > 70);
  CHECK(coverage.undercut > 0);
  CHECK(coverage.concave > 0);
}

TEST_CASE("the fast scan finds the exhaustive scan's points: random cams", "[geometry]") {
  Coverage coverage;
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::string> motions;
  for (std::string_view m : thesis_motion_names()) motions.emplace_back(m);
  const char* intervals[] = {"0.5", "0.6", "1", "1.2", "1.5", "2", "5", "10"};
  const char* smoothing[] = {"2", "35", "100", "1000"};
  for (int i = 0; i < 160; ++i) {
    const double roller_d = 0.006 + 0.024 * unit(rng);
    // Base circles from a few mm (undercut, doubled back) to large.
    const double base_d = 0.002 + 0.09 * unit(rng) * unit(rng);
    const double r0 = 0.5 * (roller_d + base_d);
    const double offset = (unit(rng) - 0.5) * 1.2 * r0;
    const std::string motion = motions[static_cast<std::size_t>(rng() % motions.size())];
    const double lift = 0.005 + 0.03 * unit(rng);
    Case c = with({"program.motion=" + motion, "cam.base_circle_diameter_m=" + number(base_d),
                   "cam.roller_diameter_m=" + number(roller_d), "cam.offset_m=" + number(offset),
                   "program.lift_m=" + number(lift)});
    const int shape = static_cast<int>(rng() % 4);
    if (shape < 3) {
      c.model.program.segments = program_shape(shape);
      for (SegmentSpec& s : c.model.program.segments) {
        if (s.lift_m != 0.0) s.lift_m = 0.5 * lift;  // R-R-R: two returns of half the lift
      }
    } else {
      // D-R-D-R-D with random ends on a quarter degree: strokes from a few
      // degrees to most of the cam.
      double weights[5], total = 0.0;
      for (double& w : weights) total += (w = 0.05 + unit(rng));
      double end = 0.0;
      const SegmentKind kinds[5] = {SegmentKind::dwell, SegmentKind::rise, SegmentKind::dwell, SegmentKind::return_,
                                    SegmentKind::dwell};
      c.model.program.segments.clear();
      for (int q = 0; q < 5; ++q) {
        end += 360.0 * weights[q] / total;
        c.model.program.segments.push_back({kinds[q], q == 4 ? 360.0 : std::round(end * 4.0) / 4.0, "", 0});
      }
    }
    if (rng() % 3 != 0) {
      apply_assignment(c, "lift_error.mode=simulated");
      apply_assignment(c, "lift_error.seed=" + std::to_string(rng() % 100000));
      apply_assignment(c, std::string("lift_error.interval_deg=") + intervals[rng() % 8]);
      apply_assignment(c, std::string("lift_error.smoothing=") + smoothing[rng() % 4]);
    }
    INFO("random cam " << i << ": " << motion << ", base " << base_d << ", roller " << roller_d << ", offset "
                       << offset << ", lift error " << to_string(c.lift_error.mode));
    compare_scans(c, coverage);
  }
  CHECK(coverage.machined > 80);
  CHECK(coverage.undercut > 5);
  CHECK(coverage.concave > 5);
}

TEST_CASE("the fast scan finds the exhaustive scan's points: machined cams an earlier scan missed", "[geometry]") {
  Coverage coverage;
  // rho crosses R_r next to a knot on a coarse sample: the smallest R_c > 0
  // lies in a cell no first-difference bound reaches.
  INFO("undercut, interval 1, SM 2");
  compare_scans(with({"program.motion=polynomial_345", "cam.base_circle_diameter_m=0.0023777378297809137",
                      "cam.roller_diameter_m=0.019956763930353852", "cam.offset_m=0.0018418399942248596",
                      "program.lift_m=0.017743898169861157", "lift_error.mode=simulated", "lift_error.seed=81465",
                      "lift_error.interval_deg=1", "lift_error.smoothing=2"}),
                coverage);
  // A near-straight flank: concave stretches of a few hundredths of a degree
  // between convex samples; the smallest concave |rho| sits in one.
  INFO("near-straight flank, interval 1.2, SM 35");
  compare_scans(with({"program.motion=simple_harmonic", "cam.base_circle_diameter_m=0.0030430619145033165",
                      "cam.roller_diameter_m=0.02912657716713455", "cam.offset_m=-0.0060201198675122192",
                      "program.lift_m=0.0062290147816523242", "lift_error.mode=simulated", "lift_error.seed=90358",
                      "lift_error.interval_deg=1.2", "lift_error.smoothing=35"}),
                coverage);
  CHECK(coverage.concave == 2);
}

TEST_CASE("the fast scan of the basic cam evaluates the lift at few points", "[geometry]") {
  // The ideal program: 360 coarse points (1 degree), then about 40 at 0.1
  // degree and 40 at 0.01 degree per candidate (the two strokes' pressure
  // angle and radius extrema, the segment ends): 742 when written.
  Case c;
  const CamProgram program(c.model.program);
  const CamGeometry g = make_cam_geometry(c.model.cam);
  const CamGeometryReport fast = analyse_cam_geometry(g, program, program);
  require_same_report(fast, analyse_cam_geometry_exhaustive(g, program, program));
  CHECK(fast.points_evaluated <= 800);
  // One machined lift: 720 coarse points (0.5 degree, the spline's knots
  // every 2 degrees), then 0.05 and 0.01 degree: 1095 when written.
  apply_assignment(c, "lift_error.mode=simulated");
  const Setup setup = resolve(c);
  const Excitation& excitation = setup.excitation;
  const CamGeometryReport machined = analyse_cam_geometry(g, *excitation.lift, program);
  require_same_report(machined, analyse_cam_geometry_exhaustive(g, *excitation.lift, program));
  CHECK(machined.points_evaluated <= 1200);
  // Another grid (0.02 degree): the same scheme on it.
  const CamGeometryReport coarser = analyse_cam_geometry(g, program, program, 0.02);
  require_same_report(coarser, analyse_cam_geometry_exhaustive(g, program, program, 0.02));
  CHECK(coarser.points_evaluated < 18000 / 10);
}
